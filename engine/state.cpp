#include "state.hpp"

#include "director.hpp"
#include "forces.hpp"
#include "kernel.hpp"

#include <algorithm>

namespace hmps {

State make_rest_state(const Model& model) {
    const int n = model.masters;
    State state;
    state.position = model.reference_position;
    state.velocity.assign(3 * n, 0.0);
    state.director = model.reference_director;
    if (model.rotations == Rotations::small) {
        state.theta.assign(2 * n, 0.0);
        state.theta_rate.assign(2 * n, 0.0);
    } else {
        state.angular_velocity.assign(3 * n, 0.0);
    }
    state.force.assign(3 * n, 0.0);
    if (!model.loads.empty()) {
        state.external_force.assign(3 * n, 0.0);
        state.external_director_force.assign(3 * n, 0.0);
    }
    state.director_force.assign(3 * n, 0.0);
    if (model.options.damping.strain_rate > 0.0) {
        state.previous_position = state.position;
        state.previous_director = state.director;
        state.slave_dissipation.assign(model.slaves, 0.0);
        state.previous_strain.assign(strain_measures * model.slaves, 0.0);
    }
    state.slave_energy.assign(3 * model.slaves, 0.0);
    state.slave_work.assign(kernel::slave_work_size * model.slaves, 0.0);
    if (model.director_hourglass)
        state.entry_director_work.assign(3 * model.stencil_master.size(), 0.0);
    allocate_contact_buffers(model, state);
    compute_forces(model, state);
    return state;
}

void finish_state_edit(const Model& model, State& state) {
    for (int i = 0; i < model.masters; ++i) {
        if (model.support[i] != Support::free) {
            std::copy_n(&model.reference_position[3 * i], 3, &state.position[3 * i]);
            std::fill_n(&state.velocity[3 * i], 3, 0.0);
        }
        const bool clamped = model.support[i] == Support::clamp;
        if (model.rotations == Rotations::small) {
            if (clamped) {
                std::fill_n(&state.theta[2 * i], 2, 0.0);
                std::fill_n(&state.theta_rate[2 * i], 2, 0.0);
            }
            director::director_from_theta(model, state, i);
        } else {
            double* d = &state.director[3 * i];
            double* w = &state.angular_velocity[3 * i];
            if (clamped) {
                std::copy_n(&model.reference_director[3 * i], 3, d);
                std::fill_n(w, 3, 0.0);
            }
            // Keep w perpendicular to d: a spin about the director itself carries no energy.
            const double along = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
            for (int k = 0; k < 3; ++k)
                w[k] -= along * d[k];
        }
    }
    compute_forces(model, state);
}

void zero_velocities(State& state) {
    std::fill(state.velocity.begin(), state.velocity.end(), 0.0);
    std::fill(state.angular_velocity.begin(), state.angular_velocity.end(), 0.0);
    std::fill(state.theta_rate.begin(), state.theta_rate.end(), 0.0);
}

} // namespace hmps
