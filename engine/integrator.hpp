// Kick-drift-kick leapfrog for positions and directors (FORMULATION.md §5-6).
#pragma once

#include "stability.hpp"
#include "state.hpp"

namespace hmps {

// One step of length dt. Expects forces valid for the current state; leaves them valid.
void step(const Model& model, State& state, double dt);

} // namespace hmps
