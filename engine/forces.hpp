// Potential energy U = sum_s a_s W_s and its exact gradients (docs/formulation.md §3-4).
#pragma once

#include "state.hpp"

namespace hmps {

// Fills state.force (internal plus any loads at state.time), state.director_force and
// state.slave_energy from positions and directors.
void compute_forces(const Model& model, State& state);

// Membrane strain of one slave as a 3x3 tensor in reference-space coordinates,
// T eps T^T with T = [t1 t2] (row-major, 9 values); for patch tests and output fields.
void slave_membrane_strain(const Model& model, const State& state, int slave, double out[9]);

} // namespace hmps
