// crumble-lmp: LAMMPS (Debian's liblammps, which has no PLUGIN package) with
// pair_style crumble in its pair-style table; otherwise lmp itself: the same command
// line (-in, -var, -log, -screen, ...) and MPI use (mpirun -np N crumble-lmp -in run.in).
#include <mpi.h>

// clang-format off
#include "fmt_shim.h"  // before the LAMMPS headers
// clang-format on
#include "input.h"
#include "lammps.h"
#include "pair_crumble.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  LAMMPS_NS::PairCrumble::register_style(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
