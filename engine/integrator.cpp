#include "integrator.hpp"

#include "director.hpp"
#include "kernel.hpp"
#include "loads.hpp"

#include <algorithm>
#include <cmath>

namespace hmps {

void step(const Model& model, State& state, double dt) {
    const double half = 0.5 * dt;
    const bool small = model.rotations == Rotations::small;
    // First half kick and drift, per master.
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i) {
        const double a = half * model.inverse_mass[i];
        for (int c = 0; c < 3; ++c) {
            double& v = state.velocity[3 * i + c];
            v += a * state.force[3 * i + c];
            state.position[3 * i + c] += dt * v;
        }
        if (small) {
            director::kick_small(model, state, i, half);
            director::drift_small(model, state, i, dt);
        } else {
            director::kick_finite(model, state, i, half);
            director::drift_finite(state, i, dt);
        }
    }
    kernel::slave_pass(model, state);
    state.time += dt;
    ++state.step;
    if (model.loads.empty()) {
        kernel::gather_pass(model, state, half); // the bare kernel: gather and kick fused
        return;
    }
    kernel::gather_pass(model, state, 0.0);
    apply_loads(model, state, dt); // at t + dt, with the half-step velocities for the work
    kernel::kick_pass(model, state, half);
}

} // namespace hmps
