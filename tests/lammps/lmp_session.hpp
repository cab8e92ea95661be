#pragma once
// A LAMMPS instance with pair_style crumble registered, driven through the library
// interface on MPI_COMM_WORLD (1 rank, or 2 under mpirun).
#include <mpi.h>

#include <sstream>
#include <string>
#include <vector>

// clang-format off
#include "fmt_shim.h"  // before the LAMMPS headers
// clang-format on
#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "pair_crumble.h"

namespace crumble::lmptest {

inline int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int ranks() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

class Session {
 public:
  explicit Session(const std::string& log) {
    std::vector<std::string> a = {"crumble_lammps_tests", "-log", log, "-screen", "none", "-nocite"};
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
    LAMMPS_NS::PairCrumble::register_style(lmp);
  }
  ~Session() { delete lmp; }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // One command per line.
  void run(const std::string& lines) {
    std::istringstream in(lines);
    std::string l;
    while (std::getline(in, l))
      if (!l.empty()) lmp->input->one(l);
  }
  long natoms() const { return static_cast<long>(lammps_get_natoms(lmp)); }
  // A per-atom property of every atom in tag order, count values each, on every rank.
  std::vector<double> gather(const char* name, int count) {
    std::vector<double> out(static_cast<size_t>(natoms()) * count);
    lammps_gather_atoms(lmp, const_cast<char*>(name), 1, count, out.data());
    return out;
  }
  // The rank owning the atom with this tag.
  int owner(long tag) {
    const int i = lmp->atom->map(static_cast<LAMMPS_NS::tagint>(tag));
    int mine = (i >= 0 && i < lmp->atom->nlocal) ? rank() : -1, who = -1;
    MPI_Allreduce(&mine, &who, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return who;
  }
  LAMMPS_NS::LAMMPS* lmp;
};

}  // namespace crumble::lmptest
