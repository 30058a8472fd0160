// Initial conditions of the 3-D particle solid, the counterparts of initial.hpp's. Each edits
// a state and ends with finish_solid_edit(), so clamped masters stay at rest and the forces
// match the new configuration.
#pragma once

#include "solid_step.hpp"

namespace hmps {

void set_solid_uniform_velocity(const SolidModel& model, SolidState& state,
                                const double velocity[3]);

// v_z = V0 f(x - x0)/f(L) on every master, through the thickness too: the first
// Euler-Bernoulli cantilever mode as set_cantilever_mode() gives the shell (kL = 1.875104).
// Throws std::invalid_argument for a length that is not positive.
void set_solid_cantilever_mode(const SolidModel& model, SolidState& state, double clamp_x,
                               double length, double tip_velocity);

} // namespace hmps
