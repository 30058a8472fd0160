// The stable time step of the solid's leapfrog: 2 / omega_max of the linearised system.
#pragma once

#include "solid_model.hpp"

namespace hmps {

// Largest angular frequency (rad/s) of the linearised system at rest with its clamps, by
// Lanczos iteration on M^-1/2 K M^-1/2 with K applied exactly (solid_rest_stiffness_apply).
// Ritz values approach omega_max from below.
double solid_highest_frequency(const SolidModel& model, int iterations = 60);

// 2 / solid_highest_frequency: what a run uses before its safety factor.
double solid_stable_time_step(const SolidModel& model);

} // namespace hmps
