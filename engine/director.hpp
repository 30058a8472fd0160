// Director kinematics of docs/formulation.md §5, per master. Internal to the engine; inline
// because the integrator calls these once per master per step.
#pragma once

#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>

namespace hmps::director {

// sqrt(1 - |theta|^2), clamped at zero so |theta| >= 1 gives a flat director, not NaN; the
// health check stops such a run long before, at the small-rotation bound.
inline double normal_component(const State& state, int i) {
    const double tx = state.theta[2 * i], ty = state.theta[2 * i + 1];
    return std::sqrt(std::max(0.0, 1.0 - tx * tx - ty * ty));
}

// Small rotations (the seed's model): d = theta_x t1 + theta_y t2 + sqrt(1 - |theta|^2) D.
inline void director_from_theta(const Model& model, State& state, int i) {
    const double tx = state.theta[2 * i], ty = state.theta[2 * i + 1];
    const double c = normal_component(state, i);
    const double* t1 = &model.tangent1[3 * i];
    const double* t2 = &model.tangent2[3 * i];
    const double* D = &model.reference_director[3 * i];
    for (int k = 0; k < 3; ++k)
        state.director[3 * i + k] = tx * t1[k] + ty * t2[k] + c * D[k];
}

// dd/dtheta as two 3-vectors (columns of the 3x2 Jacobian).
inline void theta_jacobian(const Model& model, const State& state, int i, double column1[3],
                           double column2[3]) {
    const double c = std::max(normal_component(state, i), 1e-12);
    const double tx = state.theta[2 * i], ty = state.theta[2 * i + 1];
    const double* t1 = &model.tangent1[3 * i];
    const double* t2 = &model.tangent2[3 * i];
    const double* D = &model.reference_director[3 * i];
    for (int k = 0; k < 3; ++k) {
        column1[k] = t1[k] - tx / c * D[k];
        column2[k] = t2[k] - ty / c * D[k];
    }
}

// theta_rate += dt (dd/dtheta)^T g / I.
inline void kick_small(const Model& model, State& state, int i, double dt) {
    const double a = dt * model.inverse_rotary_inertia[i];
    if (a == 0.0) return;
    double j1[3], j2[3];
    theta_jacobian(model, state, i, j1, j2);
    const double* g = &state.director_force[3 * i];
    state.theta_rate[2 * i] += a * vec3::dot(j1, g);
    state.theta_rate[2 * i + 1] += a * vec3::dot(j2, g);
}

// theta += dt theta_rate, then the director from theta.
inline void drift_small(const Model& model, State& state, int i, double dt) {
    if (model.inverse_rotary_inertia[i] == 0.0) return;
    state.theta[2 * i] += dt * state.theta_rate[2 * i];
    state.theta[2 * i + 1] += dt * state.theta_rate[2 * i + 1];
    director_from_theta(model, state, i);
}

// Finite rotations: w += dt (d x g) / I (the torque is perpendicular to d, so w stays so).
inline void kick_finite(const Model& model, State& state, int i, double dt) {
    const double a = dt * model.inverse_rotary_inertia[i];
    if (a == 0.0) return;
    double torque[3];
    vec3::cross(&state.director[3 * i], &state.director_force[3 * i], torque);
    for (int k = 0; k < 3; ++k)
        state.angular_velocity[3 * i + k] += a * torque[k];
}

// d <- Rot(w dt) d exactly, so |d| = 1 to round-off.
inline void drift_finite(State& state, int i, double dt) {
    const double* w = &state.angular_velocity[3 * i];
    const double rate = vec3::norm(w);
    if (rate == 0.0) return;
    const double axis[3] = {w[0] / rate, w[1] / rate, w[2] / rate};
    vec3::rotate(&state.director[3 * i], axis, rate * dt);
}

// Director rate d_dot of either model.
inline void director_rate(const Model& model, const State& state, int i, double out[3]) {
    if (model.rotations == Rotations::small) {
        double j1[3], j2[3];
        theta_jacobian(model, state, i, j1, j2);
        const double r1 = state.theta_rate[2 * i], r2 = state.theta_rate[2 * i + 1];
        for (int k = 0; k < 3; ++k)
            out[k] = j1[k] * r1 + j2[k] * r2;
    } else {
        vec3::cross(&state.angular_velocity[3 * i], &state.director[3 * i], out);
    }
}

} // namespace hmps::director
