// The hot loops shared by compute_forces() and step(): a pass over slaves that evaluates
// strains, energy and the stress-like derivatives, and a pass over masters that gathers
// them into forces in a fixed order (FORMULATION.md §3-4). Internal to the engine.
#pragma once

#include "state.hpp"

namespace hmps::kernel {

// Strain measures of one slave (slave frame, symmetric tensors as (11, 22, 12)).
struct SlaveMeasures {
    double eps[3], gam[2], kap[3];
};
SlaveMeasures slave_measures(const Model& model, const State& state, int slave);

// For every slave: energies into state.slave_energy and a_s dW/d(g1, g2, h1, h2) plus the
// slave-director term into state.slave_work.
void slave_pass(const Model& model, State& state);

// For every master: gathers force and director force from the slave pass, then, when
// kick_dt > 0, kicks the velocities by kick_dt (the second half kick of a step).
void gather_pass(const Model& model, State& state, double kick_dt);

} // namespace hmps::kernel
