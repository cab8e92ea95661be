#pragma once
// Particle file: CSV with header x,y,radius,vx,vy,omega and an optional group column
// (0/free, 1/fixed, 2/rigid). Ids are the row numbers, from 0.
#include <string>

#include "core/particles.hpp"

namespace crumble {

// Throws ConfigError naming the file and line on any defect.
Particles read_particle_csv(const std::string& path, double rho);

}  // namespace crumble
