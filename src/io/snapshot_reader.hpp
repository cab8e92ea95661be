#pragma once
// Reads back a run's snapshots: the list in snapshots.pvd (time, file) and the LAMMPS
// text dumps written beside the VTU files (for `crumble movie`).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace crumble {

struct SnapshotEntry {
  double time = 0;
  std::string vtu;   // relative to the run directory, as in snapshots.pvd
  std::string dump;  // the LAMMPS dump of the same snapshot
  std::string tag;   // what write_snapshot named it: stage type, or end_<stage>
};

// The snapshots of a run directory in order of time. Throws std::runtime_error when
// snapshots.pvd is missing or malformed.
std::vector<SnapshotEntry> read_snapshot_list(const std::string& run_dir);

struct DumpFrame {
  std::int64_t step = 0;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  std::map<std::string, std::vector<double>> columns;  // by the names of the ATOMS line
  std::size_t size() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
  // The column `name`; throws std::runtime_error naming the file when it is absent.
  const std::vector<double>& column(const std::string& name) const;
  std::string path;
};

// A LAMMPS text dump with one frame (as write_lammps_dump writes it). header_only:
// step and box, no columns. Throws std::runtime_error naming the file and what is wrong.
DumpFrame read_lammps_dump(const std::string& path, bool header_only = false);

}  // namespace crumble
