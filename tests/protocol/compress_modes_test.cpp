#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "core/parameters.hpp"
#include "protocol/stages/compress_modes.hpp"

namespace crumble {
namespace {

// A new mode is one file and one registry line; the parameter table must list it too.
TEST(CompressModes, TheRegistryMatchesTheParameterTable) {
  const ParamSpec* spec = find_param("stage.compress.mode");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(registered_compress_modes(), spec->choices);
}

// Checkpoints store the position in the registry: the three modes of format 5 keep theirs.
TEST(CompressModes, IdsAreTheCheckpointFormatsOwn) {
  EXPECT_EQ(compress_mode_id("piston"), 0);
  EXPECT_EQ(compress_mode_id("affine"), 1);
  EXPECT_EQ(compress_mode_id("isotropic"), 2);
  for (std::uint8_t id = 0; id < 3; ++id) EXPECT_NE(make_compress_mode(id), nullptr);
}

TEST(CompressModes, AnUnknownNameOrIdIsAnErrorThatSaysWhy) {
  try {
    make_compress_mode(std::string("hydraulic"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'hydraulic'"), std::string::npos) << m;
    EXPECT_NE(m.find("piston, affine, isotropic"), std::string::npos) << m;
  }
  EXPECT_THROW(make_compress_mode(std::uint8_t{3}), std::runtime_error);
}

// The piston's state in a checkpoint is format 5's four values, whatever it was given.
TEST(CompressModes, APistonSavesTheFormatsFourValues) {
  auto m = make_compress_mode(std::string("piston"));
  BinaryWriter w;
  m->save(w);
  BinaryReader r(w.buf);
  for (const double v : {0.0, 0.0, -1.0, 0.0}) EXPECT_EQ(r.get<double>(), v);
  EXPECT_TRUE(r.at_end());
}

}  // namespace
}  // namespace crumble
