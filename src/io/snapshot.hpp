#pragma once
// Per-powder fields written with every snapshot (VTU and LAMMPS dump).
#include <cstdint>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct SnapshotFields {
  std::vector<std::uint32_t> contacts;  // touching contacts per slot
  std::vector<std::uint32_t> broken;    // contacts lost since the fracture stage began, per slot
};

// VTK UnstructuredGrid of points (ParaView: Glyph by "radius").
void write_vtu(const std::string& path, const Particles& p, const SnapshotFields& f, double time, std::int64_t step);
// LAMMPS text dump (OVITO reads it directly): id type x y z radius vx vy omega contacts broken.
void write_lammps_dump(const std::string& path, const Particles& p, const Box& box, const SnapshotFields& f,
                       std::int64_t step);

}  // namespace crumble
