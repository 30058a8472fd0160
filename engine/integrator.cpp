#include "integrator.hpp"

#include "director.hpp"
#include "kernel.hpp"

#include <algorithm>
#include <cmath>

namespace hmps {

double stable_time_step(const Model& model) {
    const double E = model.material.young, nu = model.material.poisson;
    const double rho = model.material.density, h = model.thickness;
    // Membrane waves: measured dt_crit = 1.17 dx/c on the bond-midpoint stencil.
    const double wave_speed = std::sqrt(E / (rho * (1.0 - nu * nu)));
    const double membrane_limit = 1.17 * model.spacing / wave_speed;
    // Director rotation against transverse shear: omega^2 = k_s G h / (I per area),
    // which is 12 k_s G / (rho h^2) without rotary-inertia scaling.
    // I_i / m_i = (I per area) / (rho h); the largest ratio gives the slowest rotation limit
    // only if it varies, so take the smallest (stiffest) one.
    double inertia_to_mass = model.rotary_inertia[0] / model.mass[0];
    for (int i = 1; i < model.masters; ++i)
        inertia_to_mass = std::min(inertia_to_mass, model.rotary_inertia[i] / model.mass[i]);
    const double omega_rotation =
        std::sqrt(model.shear_stiffness / (rho * h * inertia_to_mass));
    return std::min(membrane_limit, 2.0 / omega_rotation);
}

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
            director::drift_finite(model, state, i, dt);
        }
    }
    kernel::slave_pass(model, state);
    kernel::gather_pass(model, state, half);
    state.time += dt;
    ++state.step;
}

} // namespace hmps
