// pair_style crumble against crumble's reference kernel (src/contact/reference_kernel.cpp):
// a 2D 24 x 24 adhesive packing with history, integrated by LAMMPS (fix nve/sphere) and,
// step for step, by the same velocity Verlet around the reference kernel; forces and
// torques agree to round-off on 1 and on 2 ranks. A sliding contact that crosses the
// boundary between two ranks keeps its spring; a run read back from write_restart
// continues with the same forces.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "contact/reference_kernel.hpp"
#include "lmp_session.hpp"

using namespace crumble;
using crumble::lmptest::Session;

namespace {
constexpr double a0 = 1.0e-4, rho = 2.48e3;

struct State {
  int n = 0;
  double lx = 0, ly = 0;
  std::vector<double> x, y, a, vx, vy, w;
};

// A square grid of spacing 1.98 a0 (overlaps of about 1% of a diameter), radii within
// +-3% of a0, random velocities (0.2 m/s) and spins (2000 rad/s); periodic in x and y.
State grid_state(int side) {
  State s;
  s.n = side * side;
  const double sp = 1.98 * a0;
  s.lx = s.ly = side * sp;
  std::uint64_t r = 12345;
  auto u = [&] {  // uniform in [-1, 1)
    r = r * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(r >> 11) / 4503599627370496.0 - 1.0;
  };
  for (int k = 0; k < s.n; ++k) {
    s.x.push_back((k % side + 0.5) * sp + 0.01 * a0 * u());
    s.y.push_back((k / side + 0.5) * sp + 0.01 * a0 * u());
    s.a.push_back(a0 * (1.0 + 0.03 * u()));
    s.vx.push_back(0.2 * u());
    s.vy.push_back(0.2 * u());
    s.w.push_back(2000.0 * u());
  }
  return s;
}

void write_data(const State& s, const std::string& path, double zhalf = 1e-4) {
  if (lmptest::rank() == 0) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fprintf(f, "crumble packing\n\n%d atoms\n1 atom types\n0 %.17g xlo xhi\n0 %.17g ylo yhi\n%g %g zlo zhi\n", s.n,
                 s.lx, s.ly, -zhalf, zhalf);
    std::fprintf(f, "\nAtoms # sphere\n\n");
    for (int k = 0; k < s.n; ++k)
      std::fprintf(f, "%d 1 %.17g %.17g %.17g %.17g 0\n", k + 1, 2 * s.a[k], rho, s.x[k], s.y[k]);
    std::fprintf(f, "\nVelocities\n\n");
    for (int k = 0; k < s.n; ++k) std::fprintf(f, "%d %.17g %.17g 0 0 0 %.17g\n", k + 1, s.vx[k], s.vy[k], s.w[k]);
    std::fclose(f);
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

ContactParams law(const std::string& branch, const std::string& cap) {
  ContactParams c;  // Table 1, chi 3, mu 0.1
  c.chi = 3.0;
  c.eta_n = 8.0e-5;
  c.eta_s = 5.0e-5;
  c.s = 0.41;
  c.mu = 0.1;
  c.branch = branch == "velocity" ? BranchRule::Velocity : BranchRule::Unloading;
  c.cap_mode = cap == "shifted"     ? FrictionCap::Shifted
               : cap == "repulsive" ? FrictionCap::Repulsive
                                    : FrictionCap::Magnitude;
  return c;
}

constexpr double kDt = 1.0e-8;

std::string setup_commands(const std::string& data, const std::string& branch, const std::string& cap, int dim = 2) {
  // Neighbour lists rebuilt and atoms sorted every step: the history must follow.
  return fmt::format(
      "units si\ndimension {}\natom_style sphere\natom_modify map array sort 1 0\nnewton off\ncomm_modify vel yes\n"
      "boundary p p p\nread_data {}\n"
      "pair_style crumble chi 3 eta_n 8e-5 eta_s 5e-5 s 0.41 mu 0.1 branch {} cap {}\npair_coeff * *\n"
      "neighbor 2e-5 bin\nneigh_modify every 1 delay 0 check no\ntimestep {:.17g}\n"
      "fix 1 all nve/sphere\n{}",
      dim, data, branch, cap, kDt, dim == 2 ? "fix 2 all enforce2d\n" : "");
}

// crumble's side: the state of a data file, LAMMPS's masses, and fix nve/sphere's
// velocity Verlet (half kick, drift, forces, half kick) around the reference kernel.
struct Replay {
  Particles p;
  Box box;
  ContactParams cp;
  ReferenceKernel ref;
  bool forget = false;  // drop the history every step (the control)

  Replay(const State& s, const std::vector<double>& mass, const ContactParams& c) : cp(c) {
    box.xhi = s.lx;
    box.yhi = s.ly;
    box.periodic_y = true;
    for (int k = 0; k < s.n; ++k) p.add(s.x[k], s.y[k], s.a[k], s.vx[k], s.vy[k], s.w[k], Group::Free, rho, k + 1);
    p.mass = mass;
    ref.compute(p, box, cp, 0.0);  // setup: the springs are not advanced
  }
  void kick() {
    const double dtf = 0.5 * kDt, dtfrotate = dtf / 0.4;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dtfm = dtf / p.mass[i];
      p.vx[i] += dtfm * p.fx[i];
      p.vy[i] += dtfm * p.fy[i];
      p.omega[i] += dtfrotate / (p.radius[i] * p.radius[i] * p.mass[i]) * p.torque[i];
    }
  }
  std::size_t step() {
    kick();
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += kDt * p.vx[i];
      p.y[i] += kDt * p.vy[i];
    }
    if (forget) ref.history.clear();
    const std::size_t c = ref.compute(p, box, cp, kDt);
    kick();
    return c;
  }
};

struct Diff {
  double force = 0, torque = 0, fscale = 0, tscale = 0;
};
// The reference's forces and torques at one moment.
struct Snapshot {
  std::vector<double> fx, fy, torque;
  explicit Snapshot(const Particles& p) : fx(p.fx), fy(p.fy), torque(p.torque) {}
};
// Largest difference of LAMMPS's forces and torques (f, t: gathered, 3 per atom) against
// the largest of each.
Diff compare(const std::vector<double>& f, const std::vector<double>& t, const Snapshot& r) {
  Diff d;
  for (std::size_t i = 0; i < r.fx.size(); ++i) {
    d.fscale = std::max({d.fscale, std::fabs(r.fx[i]), std::fabs(r.fy[i])});
    d.tscale = std::max(d.tscale, std::fabs(r.torque[i]));
    d.force = std::max({d.force, std::fabs(f[3 * i] - r.fx[i]), std::fabs(f[3 * i + 1] - r.fy[i])});
    d.torque = std::max(d.torque, std::fabs(t[3 * i + 2] - r.torque[i]));
  }
  return d;
}

std::string data_file(const std::string& name) { return fmt::format("{}_np{}.data", name, lmptest::ranks()); }

constexpr int kSteps = 400, kBlock = 50;  // compared every kBlock steps

// The reference's replay of the 24 x 24 packing for one law, kept for the process: the 2D
// and the 3D test compare against the same run (the plane of the 3D box is the 2D state).
struct ReferenceRun {
  std::vector<double> mass;
  std::vector<Snapshot> blocks;           // after each kBlock steps
  std::vector<Snapshot> control;          // the history dropped: after the first block only
  std::size_t contacts = 0, sliding = 0;  // at the end
};
const ReferenceRun& reference_run(const State& st, const std::vector<double>& mass, const std::string& branch,
                                  const std::string& cap) {
  static std::map<std::string, ReferenceRun> runs;
  ReferenceRun& run = runs[branch + "/" + cap];
  if (run.mass == mass) return run;
  run = ReferenceRun{};
  run.mass = mass;
  Replay r(st, mass, law(branch, cap));
  for (int k = 0; k < kSteps; k += kBlock) {
    for (int j = 0; j < kBlock; ++j) run.contacts = r.step();
    run.blocks.emplace_back(r.p);
  }
  run.sliding = std::count_if(r.ref.history.begin(), r.ref.history.end(), [](auto& e) { return e.second.ds != 0.0; });
  Replay control(st, mass, law(branch, cap));
  control.forget = true;
  for (int j = 0; j < kBlock; ++j) control.step();
  run.control.emplace_back(control.p);
  return run;
}

// dim 3: the same packing in a plane of a 3D box, so the 3D law (the spring as a vector
// turned with the contact plane) must give the 2D reference's forces.
void forces_equal_reference(int dim) {
  const State st = grid_state(24);
  const std::string data = data_file(fmt::format("packing{}d", dim));
  write_data(st, data, dim == 2 ? 1e-4 : 1e-3);
  std::vector<std::vector<double>> torques;  // final torques per law
  const bool me0 = lmptest::rank() == 0;     // crumble's side runs on rank 0
  for (const std::string branch : {"velocity", "unloading"})
    for (const std::string cap : {"magnitude", "shifted", "repulsive"}) {
      // On more ranks the law is the same code: one cap per branch rule (crumble's side is serial).
      if (lmptest::ranks() > 1 && cap != "magnitude") continue;
      Session s(fmt::format("log_packing{}d_{}_{}_np{}.lammps", dim, branch, cap, lmptest::ranks()));
      s.run(setup_commands(data, branch, cap, dim));
      s.run("run 0 post no");
      const auto mass = s.gather("rmass", 1);  // collective
      const ReferenceRun* ref = me0 ? &reference_run(st, mass, branch, cap) : nullptr;
      // The control (once per branch rule): the same replay with the history dropped.
      const bool with_control = cap == "magnitude";
      Diff worst, c;
      std::vector<double> f, t;
      for (int k = 0; k < kSteps; k += kBlock) {
        s.run(fmt::format("run {} pre no post no", kBlock));
        f = s.gather("f", 3);  // the gathers are collective
        t = s.gather("torque", 3);
        if (!me0) continue;
        const Diff d = compare(f, t, ref->blocks[k / kBlock]);
        worst.force = std::max(worst.force, d.force / d.fscale);
        worst.torque = std::max(worst.torque, d.torque / d.tscale);
        if (k == 0) c = compare(f, t, ref->control[0]);
      }
      torques.push_back(t);
      if (!me0) continue;
      EXPECT_LT(worst.force, 1e-10) << branch << " " << cap;
      EXPECT_LT(worst.torque, 1e-10) << branch << " " << cap;
      // The comparison sees the history: without it the forces differ at once.
      if (with_control) {
        EXPECT_GT(c.torque / c.tscale, 1e-2) << branch << " " << cap;
      }
      EXPECT_GT(ref->contacts, 800u);
      EXPECT_EQ(ref->sliding, ref->contacts);
      std::printf(
          "%dD, %d ranks, %s/%s: %zu contacts after %d steps; largest difference / largest value: force %.2e, "
          "torque %.2e%s\n",
          dim, lmptest::ranks(), branch.c_str(), cap.c_str(), ref->contacts, kSteps, worst.force, worst.torque,
          with_control
              ? fmt::format(" (history dropped, after {} steps: torque {:.2e})", kBlock, c.torque / c.tscale).c_str()
              : "");
    }
  // Each branch rule and cap changes the forces (the packing has capped and departing contacts).
  auto differ = [&](std::size_t u, std::size_t v) {
    double d = 0, m = 0;
    for (std::size_t i = 0; i < torques[u].size(); ++i) {
      d = std::max(d, std::fabs(torques[u][i] - torques[v][i]));
      m = std::max(m, std::fabs(torques[u][i]));
    }
    return d / m;
  };
  for (std::size_t u = 0; u < torques.size() && me0; ++u)
    for (std::size_t v = u + 1; v < torques.size(); ++v) EXPECT_GT(differ(u, v), 1e-3) << u << " " << v;
}
}  // namespace

TEST(LammpsPacking, ForcesEqualTheReferenceKernel) { forces_equal_reference(2); }
TEST(LammpsPacking, ForcesEqualTheReferenceKernelIn3D) { forces_equal_reference(3); }

// An 8 x 8 cluster of the packing, free, in a plane tilted in a 3D box: LAMMPS's 3D law
// on the rotated state (positions, velocities, spins R (0, 0, w)) gives R times the 2D
// reference's forces and torques: the vector spring, turned with its contact plane,
// holds in any orientation.
TEST(LammpsPacking, ForcesEqualTheReferenceKernelInATiltedPlane) {
  State st = grid_state(8);
  st.lx = st.ly = 1.0;  // crumble's box: no periodic image within reach
  double R[3][3];
  {
    const double u[3] = {1 / std::sqrt(14.0), 2 / std::sqrt(14.0), 3 / std::sqrt(14.0)}, c = std::cos(0.7),
                 sn = std::sin(0.7);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        R[i][j] = (i == j ? c : 0.0) + (1 - c) * u[i] * u[j] +
                  sn * (i == j ? 0.0 : ((j - i + 3) % 3 == 1 ? -u[3 - i - j] : u[3 - i - j]));
  }
  auto rot = [&](double x, double y, double z, int i) { return R[i][0] * x + R[i][1] * y + R[i][2] * z; };
  const double cx = 8 * 0.99 * a0, cy = cx;
  const std::string data = data_file("tilted");
  if (lmptest::rank() == 0) {
    FILE* f = std::fopen(data.c_str(), "w");
    std::fprintf(f,
                 "crumble cluster\n\n%d atoms\n1 atom types\n-3e-3 3e-3 xlo xhi\n-3e-3 3e-3 ylo yhi\n"
                 "-3e-3 3e-3 zlo zhi\n\nAtoms # sphere\n\n",
                 st.n);
    for (int k = 0; k < st.n; ++k)
      std::fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", k + 1, 2 * st.a[k], rho,
                   rot(st.x[k] - cx, st.y[k] - cy, 0, 0), rot(st.x[k] - cx, st.y[k] - cy, 0, 1),
                   rot(st.x[k] - cx, st.y[k] - cy, 0, 2));
    std::fprintf(f, "\nVelocities\n\n");
    for (int k = 0; k < st.n; ++k)
      std::fprintf(f, "%d %.17g %.17g %.17g %.17g %.17g %.17g\n", k + 1, rot(st.vx[k], st.vy[k], 0, 0),
                   rot(st.vx[k], st.vy[k], 0, 1), rot(st.vx[k], st.vy[k], 0, 2), rot(0, 0, st.w[k], 0),
                   rot(0, 0, st.w[k], 1), rot(0, 0, st.w[k], 2));
    std::fclose(f);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  for (const auto& [branch, cap] : {std::pair<std::string, std::string>{"unloading", "magnitude"},
                                    {"velocity", "shifted"},
                                    {"unloading", "repulsive"}}) {
    // On more ranks the first law only: each step waits for both ranks.
    if (lmptest::ranks() > 1 && cap != "magnitude") continue;
    Session s(fmt::format("log_tilted_{}_{}_np{}.lammps", branch, cap, lmptest::ranks()));
    s.run(fmt::format(
        "units si\ndimension 3\natom_style sphere\natom_modify map array sort 1 0\nnewton off\ncomm_modify vel yes\n"
        "boundary f f f\nread_data {}\n"
        "pair_style crumble chi 3 eta_n 8e-5 eta_s 5e-5 s 0.41 mu 0.1 branch {} cap {}\npair_coeff * *\n"
        "neighbor 2e-5 bin\nneigh_modify every 1 delay 0 check no\ntimestep {:.17g}\nfix 1 all nve/sphere\n"
        "run 400 post no\n",
        data, branch, cap, kDt));
    const auto f = s.gather("f", 3), t = s.gather("torque", 3), mass = s.gather("rmass", 1);  // collective
    if (lmptest::rank() != 0) continue;
    Replay r(st, mass, law(branch, cap));
    std::size_t contacts = 0;
    for (int k = 0; k < 400; ++k) contacts = r.step();
    Diff d;
    double off = 0;  // out of the plane
    for (std::size_t i = 0; i < r.p.size(); ++i) {
      double fl[3], tl[3];  // R^T of LAMMPS's force and torque
      for (int c = 0; c < 3; ++c) {
        fl[c] = R[0][c] * f[3 * i] + R[1][c] * f[3 * i + 1] + R[2][c] * f[3 * i + 2];
        tl[c] = R[0][c] * t[3 * i] + R[1][c] * t[3 * i + 1] + R[2][c] * t[3 * i + 2];
      }
      d.fscale = std::max({d.fscale, std::fabs(r.p.fx[i]), std::fabs(r.p.fy[i])});
      d.tscale = std::max(d.tscale, std::fabs(r.p.torque[i]));
      d.force = std::max({d.force, std::fabs(fl[0] - r.p.fx[i]), std::fabs(fl[1] - r.p.fy[i])});
      d.torque = std::max(d.torque, std::fabs(tl[2] - r.p.torque[i]));
      off = std::max({off, std::fabs(fl[2]), std::fabs(tl[0]), std::fabs(tl[1])});
    }
    EXPECT_LT(d.force / d.fscale, 1e-9) << branch << " " << cap;
    EXPECT_LT(d.torque / d.tscale, 1e-9) << branch << " " << cap;
    EXPECT_LT(off / d.fscale, 1e-9) << branch << " " << cap;
    EXPECT_GT(contacts, 80u);
    std::printf(
        "tilted plane, %d ranks, %s/%s: %zu contacts after 400 steps; largest difference / largest value: "
        "force %.2e, torque %.2e, out of the plane %.2e\n",
        lmptest::ranks(), branch.c_str(), cap.c_str(), contacts, d.force / d.fscale, d.torque / d.tscale,
        off / d.fscale);
  }
}

// Two powders side by side (normal along x) carried across the boundary between the two
// ranks at 1 m/s by fix move, sliding past each other at 2 mm/s: the spring, d_s = 2 w T,
// is still there after each has moved to the other rank.
TEST(LammpsRanks, ASlidingContactKeepsItsSpringAcrossRanks) {
  if (lmptest::ranks() != 2) GTEST_SKIP() << "needs 2 ranks (mpirun -np 2)";
  // The motion is prescribed, so the step is free: 2500 steps of 1.6e-7 s.
  const double a = 1.0e-4, d = 2.0e-6, w = 1.0e-3, U = 1.0, L = 1.0e-3, dt = 1.6e-7;
  const double xi = 3.0e-4, xj = xi + 2 * a - d, y = 5.0e-4;
  const int steps = 2500;  // T = 4e-4 s: x_i 3e-4 -> 7e-4, x_j 4.98e-4 -> 8.98e-4; the boundary is at 5e-4
  Session s("log_sliding_np2.lammps");
  s.run(
      fmt::format("units si\ndimension 2\natom_style sphere\natom_modify map array\nnewton off\ncomm_modify vel yes\n"
                  "processors 2 1 1\nboundary p p p\nregion b block 0 {0} 0 {0} -1e-4 1e-4\ncreate_box 1 b\n"
                  "create_atoms 1 single {1:.17g} {3:.17g} 0\ncreate_atoms 1 single {2:.17g} {3:.17g} 0\n"
                  "set atom * diameter {4:.17g} density {5}\n"
                  "pair_style crumble chi 0 mu 0.5\npair_coeff * *\nneighbor 1e-5 bin\ntimestep {6:.17g}\n"
                  "group i id 1\ngroup j id 2\nfix 1 i move linear {7:.17g} {8:.17g} NULL\nfix 2 j move linear "
                  "{7:.17g} {9:.17g} NULL\n"
                  "run 0 post no\n",
                  L, xi, xj, y, 2 * a, rho, dt, U, -w, w));
  const int before[2] = {s.owner(1), s.owner(2)};
  s.run(fmt::format("run {} post no", steps));
  const int after[2] = {s.owner(1), s.owner(2)};
  EXPECT_EQ(before[0], 0);
  EXPECT_EQ(before[1], 0);
  EXPECT_EQ(after[0], 1);
  EXPECT_EQ(after[1], 1);
  const auto f = s.gather("f", 3), t = s.gather("torque", 3);
  if (lmptest::rank() != 0) return;
  // crumble's reference kernel on the same prescribed motion: x = x0 + V k dt.
  Particles p;
  p.add(xi, y, a, U, -w, 0.0, Group::Free, rho, 1);
  p.add(xj, y, a, U, w, 0.0, Group::Free, rho, 2);
  Box box;
  box.xhi = box.yhi = L;
  box.periodic_y = true;
  ContactParams cp;
  cp.chi = 0.0;
  cp.eta_n = 8.0e-5;
  cp.eta_s = 5.0e-5;
  cp.mu = 0.5;
  cp.branch = BranchRule::Unloading;
  ReferenceKernel ref;
  ref.compute(p, box, cp, 0.0);
  for (int k = 1; k <= steps; ++k) {
    const double delta = static_cast<double>(k) * dt;
    p.x[0] = xi + U * delta;
    p.y[0] = y - w * delta;
    p.x[1] = xj + U * delta;
    p.y[1] = y + w * delta;
    ref.compute(p, box, cp, dt);
  }
  const double scale = std::fabs(p.fy[0]);
  EXPECT_NEAR(f[1], p.fy[0], 1e-9 * scale);
  EXPECT_NEAR(f[4], p.fy[1], 1e-9 * scale);
  EXPECT_NEAR(t[2], p.torque[0], 1e-9 * std::fabs(p.torque[0]));
  // The closed form: an uncapped spring K_s |d_s| + eta_s |v_t|, K_s = s k_H sqrt(d), d_s = 2 w T,
  // against the force on i along t = z x n (d and n turn slightly as the pair slides).
  const double kH = Hertz::k_H(cp.hertz, a, a), T = steps * dt;
  const double fs = cp.s * kH * std::sqrt(d) * 2 * w * T + cp.eta_s * 2 * w;
  const double ex = p.x[1] - p.x[0], ey = p.y[1] - p.y[0], r = std::hypot(ex, ey);
  const double ft = -f[0] * ey / r + f[1] * ex / r;
  EXPECT_NEAR(ft, fs, 1e-3 * fs);
  EXPECT_LT(fs, cp.mu * kH * d * std::sqrt(d));  // below the cap
  std::printf(
      "ranks of the pair: before %d %d, after %d %d; y force %.6g N (reference %.6g), along t %.6g N "
      "(closed form %.6g)\n",
      before[0], before[1], after[0], after[1], f[1], p.fy[0], ft, fs);
}

// write_restart, then read_restart in a new instance: the next steps' forces are those
// of the run that went on.
TEST(LammpsPacking, RestartContinuesWithTheSameForces) {
  const State st = grid_state(24);
  const std::string data = data_file("restart"), restart = fmt::format("packing_np{}.restart", lmptest::ranks());
  write_data(st, data);
  std::vector<double> f1, t1, x1;
  {
    Session s(fmt::format("log_restart_a_np{}.lammps", lmptest::ranks()));
    s.run(setup_commands(data, "unloading", "magnitude"));
    s.run("run 200 post no\nwrite_restart " + restart + "\nrun 100 post no");
    f1 = s.gather("f", 3);
    t1 = s.gather("torque", 3);
    x1 = s.gather("x", 3);
  }
  Session s(fmt::format("log_restart_b_np{}.lammps", lmptest::ranks()));
  s.run("read_restart " + restart + "\nnewton off" +
        "\natom_modify sort 1 0\ncomm_modify vel yes\nneighbor 2e-5 bin\nneigh_modify every 1 delay 0 check no\n"
        "fix 1 all nve/sphere\nfix 2 all enforce2d\nrun 100 post no");
  const auto f2 = s.gather("f", 3), t2 = s.gather("torque", 3), x2 = s.gather("x", 3);
  // The control: read back, the history then set to zero.
  std::vector<double> t3;
  {
    Session c(fmt::format("log_restart_c_np{}.lammps", lmptest::ranks()));
    c.run("read_restart " + restart +
          "\nnewton off\natom_modify sort 1 0\ncomm_modify vel yes\nneighbor 2e-5 bin\n"
          "neigh_modify every 1 delay 0 check no\nfix 1 all nve/sphere\nfix 2 all enforce2d\nrun 0 post no");
    for (int k = 1; k <= 12 * LAMMPS_NS::PairCrumble::kSlot; ++k)
      c.run(fmt::format("set atom * d2_{}[{}] 0.0", LAMMPS_NS::PairCrumble::kArray, k));
    c.run("run 100 post no");
    t3 = c.gather("torque", 3);
  }
  double dc = 0;
  for (std::size_t i = 0; i < t1.size(); ++i) dc = std::max(dc, std::fabs(t1[i] - t3[i]));
  double df = 0, dt = 0, fm = 0, tm = 0, dx = 0;
  for (std::size_t i = 0; i < f1.size(); ++i) {
    df = std::max(df, std::fabs(f1[i] - f2[i]));
    dt = std::max(dt, std::fabs(t1[i] - t2[i]));
    dx = std::max(dx, std::fabs(x1[i] - x2[i]));
    fm = std::max(fm, std::fabs(f1[i]));
    tm = std::max(tm, std::fabs(t1[i]));
  }
  EXPECT_LT(df / fm, 1e-10);
  EXPECT_LT(dt / tm, 1e-10);
  EXPECT_LT(dx, 1e-12 * a0);
  EXPECT_GT(dc / tm, 1e-2);
  if (lmptest::rank() == 0)
    std::printf(
        "%d ranks: after restart, largest difference / largest value: force %.2e, torque %.2e; position %.2e m "
        "(history zeroed: torque %.2e)\n",
        lmptest::ranks(), df / fm, dt / tm, dx, dc / tm);
}
