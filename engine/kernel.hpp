// The hot loops shared by compute_forces() and step(): a pass over slaves that evaluates
// strains, energy and the stress-like derivatives, and a pass over masters that gathers
// them into forces in a fixed order (FORMULATION.md §3-4). Internal to the engine.
#pragma once

#include "director.hpp"
#include "state.hpp"

namespace hmps::kernel {

// Strain measures of one slave (slave frame, symmetric tensors as (11, 22, 12)).
struct SlaveMeasures {
    double eps[3], gam[2], kap[3];
};
SlaveMeasures slave_measures(const Model& model, const State& state, int slave);

// Plane-stress resultant C [(1 - nu) e + nu tr(e) I] of a symmetric (11, 22, 12) measure:
// N from eps with C = membrane_stiffness, M from kap with C = bending_stiffness.
inline void plane_stress_resultant(double stiffness, double poisson, const double e[3],
                                   double out[3]) {
    const double trace = e[0] + e[1];
    out[0] = stiffness * ((1 - poisson) * e[0] + poisson * trace);
    out[1] = stiffness * ((1 - poisson) * e[1] + poisson * trace);
    out[2] = stiffness * (1 - poisson) * e[2];
}

// For every slave: energies into state.slave_energy and a_s dW/d(g1, g2, h1, h2) plus the
// slave-director term into state.slave_work.
void slave_pass(const Model& model, State& state);

// For every master: gathers force and director force from the slave pass, then, when
// kick_dt > 0, kicks the velocities by kick_dt (the second half kick of a step).
void gather_pass(const Model& model, State& state, double kick_dt);

// v += dt f / m and the director kick of either model, for one master.
inline void kick_master(const Model& model, State& state, int i, double dt, bool small) {
    const double a = dt * model.inverse_mass[i];
    for (int c = 0; c < 3; ++c)
        state.velocity[3 * i + c] += a * state.force[3 * i + c];
    if (small)
        director::kick_small(model, state, i, dt);
    else
        director::kick_finite(model, state, i, dt);
}

// Kicks every master's velocities by dt with the forces in the state.
void kick_pass(const Model& model, State& state, double dt);

} // namespace hmps::kernel
