#pragma once
// Particle file: CSV with header x,y,radius,vx,vy,omega and an optional group column
// (0/free, 1/fixed, 2/rigid). Ids are the row numbers, from 0.
#include <istream>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace crumble {

// Throws ConfigError naming the file and line on any defect. lines (optional): the
// file's line number of each powder.
Particles read_particle_csv(const std::string& path, double rho, std::vector<std::size_t>* lines = nullptr);
// The same from a stream; `path` names it in messages.
Particles parse_particle_csv(std::istream& in, const std::string& path, double rho,
                             std::vector<std::size_t>* lines = nullptr);

}  // namespace crumble
