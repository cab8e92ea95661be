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

// Binary: raw little-endian arrays in one AppendedData block (UInt64 size headers),
// exact doubles; for 40,000 powders 3.7 MB in 3 ms against ASCII's 4.7 MB in 97 ms
// (tests/io/snapshot_test.cpp). ASCII: every value as text, 10 significant digits.
enum class VtuFormat { Binary, Ascii };

// VTU format from its output.vtu_format name ("binary" or "ascii"); throws otherwise.
VtuFormat vtu_format_from(const std::string& name);

// VTK UnstructuredGrid of points (ParaView: Glyph by "radius"). Point data: id,
// radius, velocity, omega, group, contacts, broken; field data TIME and STEP.
void write_vtu(const std::string& path, const Particles& p, const SnapshotFields& f, double time, std::int64_t step,
               VtuFormat format = VtuFormat::Binary);
// LAMMPS text dump (OVITO and LAMMPS read_dump read it): id type x y z radius vx vy
// omegaz contacts broken. Ids from 1 (powder id + 1), type = group + 1.
void write_lammps_dump(const std::string& path, const Particles& p, const Box& box, const SnapshotFields& f,
                       std::int64_t step);

}  // namespace crumble
