/* pair_style crumble: the contact law of Matsui et al., Plasma Fusion Res. 5, S2116
   (2010), as crumble's src/contact computes it (docs/lammps.md), for atom_style sphere
   in 2D and 3D. The law itself comes from src/contact's headers. */
#ifdef PAIR_CLASS
// clang-format off
PairStyle(crumble,PairCrumble);
// clang-format on
#else

#ifndef LMP_PAIR_CRUMBLE_H
#define LMP_PAIR_CRUMBLE_H

#include <vector>

// clang-format off
#include "fmt_shim.h"  // before the LAMMPS headers
// clang-format on
#include "contact/contact_law.hpp"
#include "pair.h"

namespace LAMMPS_NS {

class PairCrumble : public Pair {
 public:
  explicit PairCrumble(class LAMMPS*);
  ~PairCrumble() override;
  void compute(int, int) override;
  void settings(int, char**) override;
  void coeff(int, char**) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE*) override;
  void read_restart(FILE*) override;
  void write_restart_settings(FILE*) override;
  void read_restart_settings(FILE*) override;
  double memory_usage() override;

  static Pair* creator(class LAMMPS*);
  // Adds "crumble" to the pair-style table of lmp (a LAMMPS without the PLUGIN package).
  static void register_style(class LAMMPS*);

  // The per-contact history, per atom: maxc slots of kSlot values, keyed by the partner's
  // tag (0: empty), held by fix property/atom, so it moves with the atom between ranks and
  // is written to restart files.
  static constexpr int kSlot = 5;  // tag, dmax, ds (2D: the scalar along t) or ds_x, ds_y, ds_z
  static constexpr const char* kFixId = "CRUMBLE_HISTORY";
  static constexpr const char* kArray = "crumble_history";

 protected:
  crumble::ContactParams law;
  int maxc;                  // contacts per atom the history holds
  int hist_index;            // index of d2_crumble_history in atom->darray
  double maxrad;             // largest radius: the cutoff is 2 maxrad
  std::vector<double> next;  // history of this step, nlocal x maxc x kSlot
  std::vector<int> nnext;    // slots used per atom

  void allocate();
  template <class Adh, crumble::BranchRule B, crumble::FrictionCap C, int DIM>
  void compute_t(int, int);
  double* slot_of(double* h, double tag) const;
  void store(int i, double tag, double dmax, const double* ds);
};

}  // namespace LAMMPS_NS

#endif
#endif
