#pragma once
// Builds an Engine from a validated ParamSet (hand-made cases: a particle file).
#include <string>

#include "core/parameters.hpp"
#include "integrate/engine.hpp"
#include "protocol/sample.hpp"

namespace crumble {

ContactParams contact_params(const ParamSet& ps);
// The grid sample of the sample.* keys.
SampleSpec sample_spec(const ParamSet& ps);
// particles.file resolved against the case file's directory.
std::string particle_file_path(const ParamSet& ps);
// Particles from particles.file, box from box.*, walls if box.y_walls, dt and skin.
// Returns the time step explanation for the log. Throws ConfigError on bad input.
std::string setup_file_case(Engine& e, const ParamSet& ps);
// Chooses dt (auto or given) and the skin from the current particles.
std::string choose_time_step(Engine& e, const ParamSet& ps);

}  // namespace crumble
