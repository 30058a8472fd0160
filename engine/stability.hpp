// The stable time step of the leapfrog: 2 / omega_max of the linearised system.
#pragma once

#include "model.hpp"

namespace hmps {

// FORMULATION.md §6: min(1.17 dx/c, 2/omega_rot) for the bond-midpoint lattice. It is up to
// 12 % too large where the two limits meet (h close to dx), so it is not used alone.
double formula_time_step(const Model& model);

// Largest angular frequency of the linearised free-and-supported system at rest (rad/s), by
// Lanczos iteration on M^-1/2 K M^-1/2 with K applied matrix-free as central differences of
// the exact forces. Ritz values approach omega_max from below.
double highest_frequency(const Model& model, int iterations = 40);

// min(formula_time_step, 2 / highest_frequency), lowered by strain-rate damping
// (damped_time_step): what the run uses before its safety factor.
double stable_time_step(const Model& model);

} // namespace hmps
