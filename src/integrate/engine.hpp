#pragma once
// The DEM engine: particles, contacts, walls and the gray rigid layer advanced by
// velocity Verlet. Forces at the half-step velocities (standard DEM practice).
// Its code by concern: engine.cpp (set-up, rebuilds, changes by hand), engine_step.cpp
// (the step: kicks, drift, force pass, look-ahead), engine_walls.cpp (walls and layers),
// engine_checkpoint.cpp (save, load), engine_measures.cpp (energies, virial, checks).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/reference_kernel.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/contact_list.hpp"
#include "walls/flat_wall.hpp"
#include "walls/rigid_layer.hpp"

namespace crumble {

enum class KernelKind { Fast, Reference };

struct EngineSettings {
  double dt = 1e-8;        // [s]
  double skin = 1e-5;      // neighbour skin [m]
  int sort_every = 1;      // spatial sort every N list rebuilds (0 = never)
  KernelKind kernel = KernelKind::Fast;
};

struct Energies {
  double kinetic = 0.0;     // translational + rotational of free powders [J]
  double elastic = 0.0;     // Hertz potential (2/5) k_H d^(5/2), pairs and walls [J]
};

class Engine {
 public:
  Particles p;
  Box box;
  ContactParams cp;
  EngineSettings set;
  std::vector<FlatWall> walls;
  RigidLayer rigid;
  bool has_rigid = false;
  // x velocity of the Group::Fixed powders, 0 but for boundary.split_drive (set by the
  // stage before every step; not state).
  double fixed_vx = 0.0;

  double time = 0.0;
  std::int64_t step_count = 0;
  std::int64_t rebuilds = 0;
  std::size_t touching = 0;   // touching powder pairs after the last force pass

  // Builds lists and the first forces. Call after particles, box and walls are set.
  void init();
  // One velocity Verlet step. look_ahead (fast kernel): the force pass also takes the
  // free powders' first half kick and drift of the next step, into the packed lines, so
  // that the next step() makes one pass over the powders instead of two; the same bits.
  // The state between steps (p) is the step's state either way. After changing a
  // powder's position or velocity by hand, call drop_ahead() before the next step (the
  // engine's own methods that change them do).
  void step(bool look_ahead = false);
  void run(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) step(k + 1 < n);
  }
  // Forgets the next step's half kick and drift taken by step(true): the next step takes
  // them from p.
  void drop_ahead() { ahead_ = false; }
  // Forces a neighbour-list rebuild (e.g. after changing positions by hand).
  void rebuild();

  const ContactList& contacts() const { return cl_; }
  ContactList& contacts_mut() { return cl_; }
  Energies energies() const;
  // Kinetic energy alone (no pass over the pairs) [J].
  double kinetic_energy() const;
  // Total momentum of free powders [kg m/s].
  std::array<double, 2> momentum() const;
  // Wraps particle positions into the box (positions drift out between rebuilds).
  void wrap_positions();
  // Reflects the powders y -> lo + hi - y: vy, spins, the forces' y and torques change
  // sign, and so do the tangential springs (the tangent t turns into -t). Call before a
  // rebuild.
  void mirror_y(double lo, double hi);
  // Changes the contact parameters mid-run (e.g. adhesion off); per-pair constants follow.
  void set_contact(const ContactParams& c);
  // After changing groups: rigid mass, pair lists and the rigid body's force sums.
  void refresh_groups();
  // Pairs of ids touching now (lo, hi), sorted.
  std::vector<std::pair<std::int64_t, std::int64_t>> touching_pairs() const;
  // Contact virial sum over pairs of l (x) F (l = r_j - r_i, F the force on j) at the
  // positions of the last force pass: {xx, yy, xy} [N m]. Stress sigma = -W / area.
  std::array<double, 3> contact_virial() const;
  // Per powder: number of touching contacts (by slot).
  std::vector<std::uint32_t> contact_counts() const;

  // Blow-up check: first non-finite value or overlap above max_fraction of a_i + a_j.
  struct Fault {
    bool bad = false;
    std::int64_t id = -1;
    std::string what;
  };
  Fault check(double max_fraction) const;

  // Exact state for checkpoints (particles, lists, history, walls, body, clocks).
  void save(class BinaryWriter& w) const;
  // Refuses (std::runtime_error) content that is not a state this engine could have
  // written: lengths, ids, pair indices.
  void load(class BinaryReader& r);

 private:
  void check_loaded() const;
  // advance = false: the initial pass of init(), which leaves the tangential history
  // where it is (no vt dt added). packed_fresh: cl_.packed holds the present state
  // (written by kick_drift or rebuild).
  void compute_forces(bool advance, bool packed_fresh);
  void rigid_sums();
  void sum_rigid_mass();  // rigid.mass and has_rigid from the groups
  // A wall's force on powder i (y component), when collected instead of added to fy.
  struct WallHit {
    std::uint32_t i;
    double fy;
  };
  // Forces of the walls on the powders near them: added to fy, or collected in *hits.
  void wall_forces(std::vector<WallHit>* hits);
  void kick_walls(double h);  // movable walls: v += h (contact force - pressure) / mass, speed limit
  // The force pass with the second half kick inside it (fast kernel), walls and gray layer
  // too; with look_ahead also the next step's kick and drift of the free powders that no
  // wall touched (ahead_).
  void fused_forces_kick(double h, bool look_ahead);
  void kick(double h);  // v += h F/m (free), rigid body vy += h F/M
  void drift();         // x += dt v
  // kick(h) then drift() in one pass over the powders; also writes cl_.packed, and
  // returns whether a powder moved more than skin/2 since the last rebuild (fast
  // kernel), i.e. whether the list must be rebuilt. rest_only: the powders the last
  // pass did not drift ahead (the layers' and those a wall touched).
  bool kick_drift(double h, bool rest_only = false);
  // p takes the half-step state of the packed lines (before a rebuild after a look-ahead).
  void take_packed_state();

  CellList cells_;
  ContactList cl_;
  ReferenceKernel ref_;
  std::vector<double> x0_, y0_;  // positions at the last rebuild
  // Per wall: the free powders that can reach it before the next list rebuild (gap at the
  // rebuild positions below the skin), the wall's y and side when they were picked.
  struct WallReach {
    std::vector<std::uint32_t> near;
    double y = 0.0;
    bool top = false;
  };
  std::vector<WallReach> wall_reach_;
  std::int64_t wall_reach_rebuild_ = -1;  // rebuild count the lists belong to
  std::vector<WallHit> wall_hits_;
  // The gray layer's powders in index order, for the rebuild count they belong to.
  const std::vector<std::uint32_t>& rigid_powders();
  std::vector<std::uint32_t> rigid_list_;
  std::int64_t rigid_list_rebuild_ = -1;
  std::size_t rigid_list_size_ = 0;
  // The powders of the layers (not free) as runs [begin, end) of indices, for the
  // rebuild count they belong to.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bound_runs();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bound_runs_;
  std::int64_t bound_runs_rebuild_ = -1;
  std::size_t bound_runs_size_ = 0;
  // The look-ahead: whether cl_.packed holds the next step's half-step state of the
  // powders the last pass drifted ahead, and whether one of them moved past skin/2;
  // ahead_skip_[i] = 1 for the free powders a wall touched in that pass.
  bool ahead_ = false;
  int ahead_far_ = 0;
  std::vector<std::uint8_t> ahead_skip_;
  double max_radius_ = 0.0;
};

}  // namespace crumble
