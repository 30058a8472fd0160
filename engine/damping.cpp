#include "damping.hpp"

#include "kernel.hpp"
#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hmps {

void check_damping(const DampingSettings& damping) {
    if (!(damping.mass >= 0.0 && std::isfinite(damping.mass)))
        throw std::invalid_argument("damping.mass must be a finite value >= 0 (1/s)");
    if (!(damping.strain_rate >= 0.0 && std::isfinite(damping.strain_rate)))
        throw std::invalid_argument("damping.strain_rate must be a finite value >= 0 (s)");
    if (!(damping.start >= 0.0 && std::isfinite(damping.start)))
        throw std::invalid_argument("damping.start must be a finite time >= 0 (s)");
}

void damp_velocities(const Model& model, State& state, double dt) {
    const double factor = std::exp(-model.options.damping.mass * dt);
    const double removed_fraction = 1.0 - factor * factor;
    const bool small = model.rotations == Rotations::small;
    double kinetic = 0.0; // serial sum in master order: identical for any thread count
    for (int i = 0; i < model.masters; ++i) {
        if (model.inverse_mass[i] > 0.0) {
            double* v = &state.velocity[3 * i];
            kinetic += 0.5 * model.mass[i] * vec3::dot(v, v);
            for (int k = 0; k < 3; ++k)
                v[k] *= factor;
        }
        if (model.inverse_rotary_inertia[i] > 0.0) {
            double* rate = small ? &state.theta_rate[2 * i] : &state.angular_velocity[3 * i];
            const int count = small ? 2 : 3;
            double squared = 0.0;
            for (int k = 0; k < count; ++k) {
                squared += rate[k] * rate[k];
                rate[k] *= factor;
            }
            kinetic += 0.5 * model.rotary_inertia[i] * squared;
        }
    }
    state.dissipated += removed_fraction * kinetic;
}

void remember_configuration(State& state) {
    if (state.previous_strain_valid && state.position == state.previous_position &&
        state.director == state.previous_director)
        return;
    std::copy(state.position.begin(), state.position.end(), state.previous_position.begin());
    std::copy(state.director.begin(), state.director.end(), state.previous_director.begin());
    state.previous_strain_valid = false;
}

void viscous_slave_pass(const Model& model, State& state, double dt) {
    if (!state.previous_strain_valid) {
        // The measures at the step's start, from the remembered configuration.
#pragma omp parallel for schedule(static)
        for (int s = 0; s < model.slaves; ++s)
            kernel::store_measures(
                kernel::slave_measures(model, state.previous_position, state.previous_director, s),
                &state.previous_strain[strain_measures * s]);
    }
#pragma omp parallel
    kernel::viscous_slave_loop(model, state, model.options.damping.strain_rate / dt);
    // This configuration's measures are in previous_strain: they stand for the next step's
    // start while nothing moves the state before it (remember_configuration()).
    std::copy(state.position.begin(), state.position.end(), state.previous_position.begin());
    std::copy(state.director.begin(), state.director.end(), state.previous_director.begin());
    state.previous_strain_valid = true;
    double work = 0.0; // serial sum in slave order: identical for any thread count
    for (int s = 0; s < model.slaves; ++s)
        work += state.slave_dissipation[s];
    // The viscous forces of this step act in the kicks around its end, on the mean of this
    // and the next half-step velocity, so booking 3/4 of this step's viscous work and 1/4 of
    // the previous one's matches the kinetic energy they remove to O(dt^2); booking this
    // step's alone is off by dt/4 times the dissipation rate, O(dt). Both weights are >= 0,
    // so state.dissipated never decreases.
    state.dissipated += 0.75 * work + 0.25 * state.viscous_work;
    state.viscous_work = work;
}

double damped_time_step(const Model& model, double undamped_dt) {
    const double zeta = model.options.damping.strain_rate / undamped_dt; // (2/dt) tau / 2
    if (zeta == 0.0) return undamped_dt;
    return undamped_dt * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

} // namespace hmps
