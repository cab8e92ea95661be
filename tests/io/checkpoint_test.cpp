// The checkpoint envelope: every single-bit flip and every truncation of a sealed file is
// refused with a message saying what is wrong; atomic writes that fail name the system's
// reason and leave no temporary file; the previous file is kept on request.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "io/checkpoint.hpp"
#include "support/shell.hpp"

namespace fs = std::filesystem;
using namespace crumble;

namespace {
std::vector<char> sample_content() {
  std::vector<char> c(200);
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = static_cast<char>(k * 37 + 11);
  return c;
}

std::string refusal(const std::vector<char>& f) {
  try {
    open_checkpoint(f, "ck.bin");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_ck", name); }
}  // namespace

TEST(Checkpoint, SealedContentComesBackExactly) {
  const auto c = sample_content();
  const auto f = seal_checkpoint(c);
  EXPECT_EQ(f.size(), checkpoint_header_size + c.size() + 8);
  EXPECT_EQ(std::string(f.data(), 8), "CRMBCKPT");
  EXPECT_EQ(open_checkpoint(f, "ck.bin"), c);
  EXPECT_TRUE(open_checkpoint(seal_checkpoint({}), "e").empty());
}

TEST(Checkpoint, EveryBitFlipIsRefused) {
  const auto f = seal_checkpoint(sample_content());
  for (std::size_t at = 0; at < f.size(); ++at)
    for (int bit = 0; bit < 8; ++bit) {
      auto g = f;
      g[at] = static_cast<char>(g[at] ^ (1 << bit));
      const auto why = refusal(g);
      ASSERT_FALSE(why.empty()) << "flip of bit " << bit << " at byte " << at << " accepted";
      EXPECT_EQ(why.rfind("ck.bin: ", 0), 0u) << why;
      if (at >= checkpoint_header_size) {
        EXPECT_NE(why.find("damaged: checksum mismatch"), std::string::npos) << why;
      }
      if (at < 8) {
        EXPECT_NE(why.find("not a crumble checkpoint"), std::string::npos) << why;
      }
    }
}

TEST(Checkpoint, EveryTruncationIsRefused) {
  const auto f = seal_checkpoint(sample_content());
  for (std::size_t n = 0; n < f.size(); ++n) {
    const std::vector<char> g(f.begin(), f.begin() + static_cast<long>(n));
    const auto why = refusal(g);
    ASSERT_FALSE(why.empty()) << "truncation to " << n << " bytes accepted";
    if (n == 0) EXPECT_NE(why.find("empty file"), std::string::npos) << why;
    else EXPECT_NE(why.find("truncated"), std::string::npos) << n << ": " << why;
  }
  auto longer = f;
  longer.push_back('x');
  EXPECT_NE(refusal(longer).find("the header announces 200 bytes of content, the file holds 201"), std::string::npos)
      << refusal(longer);
}

TEST(Checkpoint, ForeignOldAndNewerFilesAreNamedAsSuch) {
  const std::string png = "\x89PNG\r\n\x1a\nrest of a picture";
  EXPECT_NE(refusal({png.begin(), png.end()}).find("not a crumble checkpoint (foreign file"), std::string::npos);
  std::vector<char> v1 = {'C', 'R', 'M', 'B', 'C', 'K', 'P', '1', 0, 0, 0, 0};
  EXPECT_NE(refusal(v1).find("checkpoint format version 1"), std::string::npos) << refusal(v1);
  auto f = seal_checkpoint(sample_content());
  f[8] = 9;  // version 9, checksum no longer matching
  EXPECT_NE(refusal(f).find("version 9"), std::string::npos) << refusal(f);
  EXPECT_NE(refusal(f).find("damaged, or from a newer crumble"), std::string::npos) << refusal(f);
}

TEST(Checkpoint, ReadingAMissingFileNamesTheReason) {
  try {
    read_checkpoint("/nonexistent/ck.bin");
    FAIL() << "no error";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ck.bin: cannot be read: No such file or directory"),
              std::string::npos)
        << e.what();
  }
}

TEST(AtomicWrite, KeepsThePreviousFileOnRequest) {
  const auto d = scratch("prev");
  const std::string p = (d / "checkpoint.bin").string(), q = (d / "checkpoint.prev.bin").string();
  write_file_atomic(p, {'a'}, q);
  EXPECT_FALSE(fs::exists(q));
  write_file_atomic(p, {'b'}, q);
  write_file_atomic(p, {'c'}, q);
  EXPECT_EQ(crumble::test::slurp(p), "c");
  EXPECT_EQ(crumble::test::slurp(q), "b");
  for (const auto& e : fs::directory_iterator(d)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(AtomicWrite, AFailedWriteNamesTheReasonAndLeavesNoTemporary) {
  const auto d = scratch("fail");
  const std::string p = (d / "checkpoint.bin").string();
  write_file_atomic(p, std::vector<char>(10, 'o'));
  // A file size limit makes write() fail with EFBIG, as a full disk fails with ENOSPC.
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* prev = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string msg;
  try {
    write_file_atomic(p, std::vector<char>(100000, 'n'));
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, prev);
  EXPECT_NE(msg.find("cannot write '" + p + ".tmp': File too large"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  EXPECT_EQ(crumble::test::slurp(p), std::string(10, 'o'));  // the old file is untouched
  try {
    write_file_atomic((d / "no" / "such" / "dir.bin").string(), {'x'});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}
