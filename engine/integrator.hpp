// Kick-drift-kick leapfrog for positions and directors (FORMULATION.md §5-6).
#pragma once

#include "state.hpp"

namespace hmps {

// Stable step estimate min(1.17 dx/c, 2/omega_rot) of FORMULATION.md §6 (s).
double stable_time_step(const Model& model);

// One step of length dt. Expects forces valid for the current state; leaves them valid.
void step(const Model& model, State& state, double dt);

} // namespace hmps
