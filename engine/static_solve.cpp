#include "static_solve.hpp"

#include "diagnostics.hpp"
#include "integrator.hpp"
#include "partial_supports.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hmps {

namespace {

// v <- P v for a row-major 3x3 projector, or v unchanged without one.
void project(const double* projection, const double* v, double out[3]) {
    for (int r = 0; r < 3; ++r)
        out[r] = projection ? projection[3 * r] * v[0] + projection[3 * r + 1] * v[1] +
                                  projection[3 * r + 2] * v[2]
                            : v[r];
}

void zero_velocities(State& state) {
    std::fill(state.velocity.begin(), state.velocity.end(), 0.0);
    std::fill(state.angular_velocity.begin(), state.angular_velocity.end(), 0.0);
    std::fill(state.theta_rate.begin(), state.theta_rate.end(), 0.0);
}

} // namespace

double static_residual(const Model& model, const State& state) {
    // Supports hold the force (and torque) components along the directions they fix.
    std::vector<const Projection*> held(model.masters, nullptr);
    for (const Projection& p : model.projections)
        held[p.master] = &p;
    double force = 0, torque = 0, applied = 0, internal = 0;
    for (int i = 0; i < model.masters; ++i) {
        if (!state.external_force.empty())
            applied += vec3::dot(&state.external_force[3 * i], &state.external_force[3 * i]);
        internal += vec3::dot(&state.force[3 * i], &state.force[3 * i]);
        if (model.inverse_mass[i] > 0) {
            double f[3];
            project(held[i] ? held[i]->translation : nullptr, &state.force[3 * i], f);
            force += vec3::dot(f, f);
        }
        if (model.inverse_rotary_inertia[i] > 0) {
            double t[3], free_t[3];
            vec3::cross(&state.director[3 * i], &state.director_force[3 * i], t);
            project(held[i] ? held[i]->rotation : nullptr, t, free_t);
            torque += vec3::dot(free_t, free_t);
        }
    }
    const double scale = std::sqrt(applied > 0 ? applied : internal);
    if (scale == 0) return 0.0;
    return std::max(std::sqrt(force), std::sqrt(torque) / model.spacing) / scale;
}

RelaxationResult relax_to_static(const Model& model, State& state,
                                 const RelaxationSettings& settings) {
    if (!(settings.dt > 0)) throw std::invalid_argument("static solve: dt must be positive");
    if (!(settings.tolerance > 0))
        throw std::invalid_argument("static solve: tolerance must be positive");
    double last_ramp_end = 0;
    for (const Load& load : model.loads)
        last_ramp_end = std::max(last_ramp_end, load.ramp.start + load.ramp.duration);
    RelaxationResult result;
    zero_velocities(state);
    double previous_kinetic = 0;
    for (; result.steps < settings.max_steps; ++result.steps) {
        step(model, state, settings.dt);
        const double kinetic = energies(model, state).kinetic();
        if (kinetic < previous_kinetic) { // a peak passed: the state is near a valley of U
            zero_velocities(state);
            ++result.resets;
            previous_kinetic = 0;
            result.residual = static_residual(model, state);
            if (state.time >= last_ramp_end && result.residual < settings.tolerance) {
                result.converged = true;
                ++result.steps;
                return result;
            }
        } else {
            previous_kinetic = kinetic;
        }
    }
    result.residual = static_residual(model, state);
    result.converged = result.residual < settings.tolerance;
    return result;
}

} // namespace hmps
