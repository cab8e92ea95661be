#pragma once
// Builds an Engine from a validated ParamSet (hand-made cases: a particle file).
#include <string>

#include "core/parameters.hpp"
#include "integrate/engine.hpp"
#include "integrate/time_step.hpp"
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
// The fastest approaches the inputs allow: the powders' initial relative speeds (and
// against the walls, if closed), twice each driven boundary's speed limit (the piston,
// the affine top, the gray layer's V_e), each marked adhesive if the stage has adhesion.
std::vector<ApproachSpeed> approach_speeds(const Particles& p, bool walls, const ParamSet& ps);
// time.* and those speeds.
TimeStepRule time_step_rule(const Particles& p, bool walls, const ParamSet& ps);
// Chooses dt (auto or given) and the skin from the current particles. A given dt coarser
// than the auto rule's adds a second line, "warning: ...", naming the approach it cannot
// resolve.
std::string choose_time_step(Engine& e, const ParamSet& ps);

}  // namespace crumble
