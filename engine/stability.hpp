// The stable time step of the leapfrog: 2 / omega_max of the linearised system.
#pragma once

#include "model.hpp"
#include "state.hpp"

namespace hmps {

// docs/formulation.md §6: min(1.17 dx/c, 2/omega_rot) for the bond-midpoint lattice. It is up to
// 12 % too large where the two limits meet (h close to dx), so it is not used alone.
double formula_time_step(const Model& model);

// Largest angular frequency of the free-and-supported system linearised about a configuration
// (the state's positions and directors; at rest without one), in rad/s, by Lanczos iteration
// on M^-1/2 K M^-1/2 with K applied matrix-free as central differences of the exact forces.
// Ritz values approach omega_max from below.
double highest_frequency(const Model& model, int iterations = 40);
double highest_frequency(const Model& model, const State& configuration, int iterations = 40);

// min(formula_time_step, 2 / highest_frequency), lowered by strain-rate damping
// (damped_time_step): what the run uses before its safety factor. With an initial state, the
// frequency is taken about it: a start strained by a few percent stiffens the highest mode.
double stable_time_step(const Model& model);
double stable_time_step(const Model& model, const State& initial);

// stable_time_step in two parts: the elastic step min(formula_time_step, 2 / highest_frequency)
// about a configuration, and the step that the contact springs and strain-rate damping leave
// of it. A change of contact stiffness or damping between steps recomputes the second from
// the first, without another eigenvalue iteration.
double elastic_time_step(const Model& model, const State& configuration);
double stable_time_step_from_elastic(const Model& model, double elastic);

} // namespace hmps
