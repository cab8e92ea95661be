// `crumble sweep SWEEP.toml`: runs the grid on the local cores, or, under mpirun,
// spreads it over the ranks with a work queue (rank 0 hands out points and also runs
// them; the others ask for the next point when idle).
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#ifdef CRUMBLE_HAVE_MPI
#include <mpi.h>
#endif

#include "app/commands.hpp"
#include "core/parameters.hpp"
#include "core/stop_request.hpp"
#include "protocol/sweep.hpp"

namespace crumble {

namespace fs = std::filesystem;

namespace {
std::string point_status(bool todo, int rc) {
  if (!todo) return "already done";
  if (rc == 0) return "done";
  if (rc > 128 && stop_requested()) return fmt::format("stopped by {} (checkpoint kept; the next sweep resumes it)", signal_name(rc - 128));
  return fmt::format("FAILED (exit {})", rc);
}

std::string self_exe() { return fs::canonical("/proc/self/exe").string(); }

void local_pool(const SweepPlan& plan, const std::string& exe) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int slots = plan.parallel > 0 ? plan.parallel : std::max(1, cores / plan.threads_per_run);
  std::vector<std::thread> workers;
  std::size_t next = 0;
  std::mutex m;
  for (int s = 0; s < slots; ++s)
    workers.emplace_back([&] {
      for (;;) {
        std::size_t k;
        {
          std::lock_guard<std::mutex> g(m);
          if (next >= plan.points.size() || stop_requested()) return;  // after a stop request: no new runs
          k = next++;
        }
        const auto& pt = plan.points[k];
        const bool todo = !run_arguments(plan, pt, exe).empty();
        const int rc = run_point(plan, pt, exe);
        std::lock_guard<std::mutex> g(m);
        fmt::print(stderr, "[sweep] {} {} ({}/{})\n", pt.name, point_status(todo, rc), k + 1, plan.points.size());
      }
    });
  for (auto& w : workers) w.join();
}

#ifdef CRUMBLE_HAVE_MPI
constexpr int tag_request = 1, tag_job = 2;

void mpi_queue(const SweepPlan& plan, const std::string& exe, int rank, int size) {
  const int n = static_cast<int>(plan.points.size());
  if (rank != 0) {
    for (;;) {
      int stopping = stop_requested() ? 1 : 0, job = -1;  // a stopping rank asks for nothing more
      MPI_Send(&stopping, 1, MPI_INT, 0, tag_request, MPI_COMM_WORLD);
      MPI_Recv(&job, 1, MPI_INT, 0, tag_job, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (job < 0) return;
      const bool todo = !run_arguments(plan, plan.points[job], exe).empty();
      const int rc = run_point(plan, plan.points[job], exe);
      fmt::print(stderr, "[sweep rank {}] {} {}\n", rank, plan.points[job].name, point_status(todo, rc));
    }
  }
  // Rank 0: serve requests while running points itself in a child process.
  int next = 0, stopped = 0;
  std::thread own;
  std::atomic<bool> own_busy{false};
  // After a stop request no new point is handed out (the ranks are told to stop).
  while (stopped < size - 1 || (next < n && !stop_requested()) || own_busy) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, tag_request, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      int stopping = 0;
      MPI_Recv(&stopping, 1, MPI_INT, st.MPI_SOURCE, tag_request, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      int job = next < n && !stopping && !stop_requested() ? next++ : -1;
      if (job < 0) ++stopped;
      MPI_Send(&job, 1, MPI_INT, st.MPI_SOURCE, tag_job, MPI_COMM_WORLD);
      continue;
    }
    if (!own_busy && next < n && !stop_requested()) {
      if (own.joinable()) own.join();
      const int job = next++;
      own_busy = true;
      own = std::thread([&, job] {
        const bool todo = !run_arguments(plan, plan.points[job], exe).empty();
        const int rc = run_point(plan, plan.points[job], exe);
        fmt::print(stderr, "[sweep rank 0] {} {}\n", plan.points[job].name, point_status(todo, rc));
        own_busy = false;
      });
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (own.joinable()) own.join();
}
#endif

// tools/figures.py: installed, PREFIX/share/crumble/tools beside PREFIX/bin/crumble; in
// a build tree (its CMakeCache.txt beside the binary), the source tree's.
fs::path figures_script() {
  const fs::path bin = fs::path(self_exe()).parent_path();
  const fs::path installed = bin.parent_path() / "share" / "crumble" / "tools" / "figures.py";
  if (fs::exists(installed) || !fs::exists(bin / "CMakeCache.txt")) return installed;
  return fs::path(CRUMBLE_SOURCE_DIR) / "tools" / "figures.py";
}

void make_figures(const std::string& out) {
  const fs::path script = figures_script();
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (!fs::exists(script)) {
    fmt::print(stderr, "[sweep] figures skipped: {} not found\n", script.string());
    return;
  }
  const std::string cmd = fmt::format("{} '{}' '{}'", py, script.string(), out);
  if (std::system(cmd.c_str()) != 0) fmt::print(stderr, "[sweep] figures failed; run: {}\n", cmd);
}
}  // namespace

int sweep_command(const std::string& file, const std::string& out, bool figures, bool tables_only) {
  install_stop_handlers();  // SIGTERM / SIGINT: passed on to the runs (run_point), no new runs
  int rank = 0, size = 1;
#ifdef CRUMBLE_HAVE_MPI
  const bool under_mpi = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE");
  if (under_mpi) {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
#endif
  SweepPlan plan;
  int rc = 0;
  try {
    plan = load_sweep(file, out);
  } catch (const ConfigError& e) {
    if (rank == 0) fmt::print(stderr, "error: {}\n", e.what());
    rc = 2;
  }
  if (rc == 0 && tables_only) {
    if (rank == 0) {
      fs::create_directories(plan.out);
      const auto pending = write_sweep_tables(plan, true);
      fmt::print(stderr, "[sweep] tables of {} of {} runs (the others pending): {}/sweep.csv, summary.csv, breakpoints.csv\n",
                 plan.points.size() - pending.size(), plan.points.size(), plan.out);
      if (figures && pending.size() < plan.points.size()) make_figures(plan.out);
    }
  } else if (rc == 0) {
    if (rank == 0) {
      fs::create_directories(plan.out);
      fmt::print(stderr, "[sweep] {} runs ({} chi x Delta x seeds) into {}/, {} rank(s), {} thread(s) per run\n",
                 plan.points.size(), plan.points.size(), plan.out, size, plan.threads_per_run);
    }
    const std::string exe = self_exe();
#ifdef CRUMBLE_HAVE_MPI
    if (size > 1) {
      MPI_Barrier(MPI_COMM_WORLD);
      mpi_queue(plan, exe, rank, size);
    } else {
      local_pool(plan, exe);
    }
#else
    local_pool(plan, exe);
#endif
    if (const int sig = stop_requested()) {
      // Tables and figures wait for a complete sweep; the same command finishes it.
      std::size_t done = 0;
      for (const auto& pt : plan.points) done += fs::exists(fs::path(plan.out) / pt.name / "summary.json");
      if (rank == 0)
        fmt::print(stderr, "[sweep] interrupted by {}: {} of {} runs done, the others keep their checkpoints; run the "
                           "same sweep command again to finish only what is missing\n",
                   signal_name(sig), done, plan.points.size());
      rc = 128 + sig;
    } else if (rank == 0) {
      const auto failed = write_sweep_tables(plan);
      fmt::print(stderr, "[sweep] tables: {0}/sweep.csv, {0}/breakpoints.csv\n", plan.out);
      if (figures) make_figures(plan.out);
      // A failed run (no summary): exit 1, and say where its console is; the same
      // command retries it.
      if (!failed.empty()) {
        fmt::print(stderr, "[sweep] {} of {} runs failed: {}; see {}/<run>.console.txt; the same command retries them\n",
                   failed.size(), plan.points.size(), fmt::join(failed, ", "), plan.out);
        rc = 1;
      }
    }
  }
#ifdef CRUMBLE_HAVE_MPI
  if (under_mpi) MPI_Finalize();
#endif
  return rc;
}

}  // namespace crumble
