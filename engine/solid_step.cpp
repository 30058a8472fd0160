#include "solid_step.hpp"

namespace hmps {

namespace {

void deformation_gradient(const SolidModel& m, const std::vector<double>& x, int s, double F[9]) {
    for (int c = 0; c < 9; ++c)
        F[c] = 0.0;
    for (int e = m.stencil_offset[s]; e < m.stencil_offset[s + 1]; ++e) {
        const double* r = &x[3 * m.stencil_master[e]];
        const double* B = &m.stencil_weight[3 * e];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                F[3 * a + b] += r[a] * B[b];
    }
}

// For every slave: V_s W_s and V_s P_s from the current positions.
void slave_pass(const SolidModel& m, SolidState& state) {
    const double lambda = m.lame_lambda, mu = m.shear_modulus;
#pragma omp parallel for schedule(static)
    for (int s = 0; s < m.slaves; ++s) {
        double F[9];
        deformation_gradient(m, state.position, s, F);
        double E[9];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                E[3 * a + b] = 0.5 * (F[a] * F[b] + F[3 + a] * F[3 + b] + F[6 + a] * F[6 + b] -
                                      (a == b ? 1.0 : 0.0));
        const double trace = E[0] + E[4] + E[8];
        double S[9], contraction = 0.0;
        for (int c = 0; c < 9; ++c) {
            S[c] = 2 * mu * E[c];
            contraction += E[c] * E[c];
        }
        for (int a = 0; a < 3; ++a)
            S[4 * a] += lambda * trace;
        const double V = m.slave_volume[s];
        state.slave_energy[s] = V * (0.5 * lambda * trace * trace + mu * contraction);
        double* P = &state.slave_stress[9 * s];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                P[3 * a + b] =
                    V * (F[3 * a] * S[b] + F[3 * a + 1] * S[3 + b] + F[3 * a + 2] * S[6 + b]);
    }
}

// f_j = -sum_s (V P)_s B_j in each master's fixed slave order; then, when kick_dt > 0, the
// kick of that master's velocity.
void gather_pass(const SolidModel& m, SolidState& state, double kick_dt) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < m.masters; ++i) {
        double f[3] = {0, 0, 0};
        for (int k = m.gather_offset[i]; k < m.gather_offset[i + 1]; ++k) {
            const int e = m.gather_entry[k];
            const double* B = &m.stencil_weight[3 * e];
            const double* P = &state.slave_stress[9 * m.entry_slave[e]];
            for (int a = 0; a < 3; ++a)
                f[a] -= P[3 * a] * B[0] + P[3 * a + 1] * B[1] + P[3 * a + 2] * B[2];
        }
        const double kick = kick_dt * m.inverse_mass[i];
        for (int a = 0; a < 3; ++a) {
            state.force[3 * i + a] = f[a];
            state.velocity[3 * i + a] += kick * f[a];
        }
    }
}

} // namespace

SolidState make_solid_rest_state(const SolidModel& model) {
    SolidState state;
    state.position = model.reference_position;
    state.velocity.assign(3 * model.masters, 0.0);
    state.force.assign(3 * model.masters, 0.0);
    state.slave_energy.assign(model.slaves, 0.0);
    state.slave_stress.assign(9 * model.slaves, 0.0);
    compute_solid_forces(model, state);
    return state;
}

void finish_solid_edit(const SolidModel& model, SolidState& state) {
    for (int i = 0; i < model.masters; ++i)
        if (model.fixed[i])
            for (int a = 0; a < 3; ++a)
                state.velocity[3 * i + a] = 0.0;
    compute_solid_forces(model, state);
}

void compute_solid_forces(const SolidModel& model, SolidState& state) {
    slave_pass(model, state);
    gather_pass(model, state, 0.0);
}

void solid_step(const SolidModel& model, SolidState& state, double dt) {
    const double half = 0.5 * dt;
    // First half kick and drift fused, per master; fixed masters have zero inverse mass and
    // zero velocity, so they stay where they are.
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i) {
        const double kick = half * model.inverse_mass[i];
        for (int a = 0; a < 3; ++a) {
            state.velocity[3 * i + a] += kick * state.force[3 * i + a];
            state.position[3 * i + a] += dt * state.velocity[3 * i + a];
        }
    }
    slave_pass(model, state);
    state.time += dt;
    ++state.step;
    gather_pass(model, state, half); // gather and second half kick fused
}

void solid_deformation_gradient(const SolidModel& model, const SolidState& state, int slave,
                                double F[9]) {
    deformation_gradient(model, state.position, slave, F);
}

void solid_rest_stiffness_apply(const SolidModel& m, const std::vector<double>& y,
                                std::vector<double>& out, std::vector<double>& scratch) {
    // At rest F = I and S = 0, so dP = lambda tr(eps) I + 2 mu eps with eps = sym(dF).
    const double lambda = m.lame_lambda, mu = m.shear_modulus;
#pragma omp parallel for schedule(static)
    for (int s = 0; s < m.slaves; ++s) {
        double G[9];
        deformation_gradient(m, y, s, G);
        const double trace = G[0] + G[4] + G[8];
        const double V = m.slave_volume[s];
        double* sigma = &scratch[9 * s];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                sigma[3 * a + b] =
                    V * (mu * (G[3 * a + b] + G[3 * b + a]) + (a == b ? lambda * trace : 0.0));
    }
#pragma omp parallel for schedule(static)
    for (int i = 0; i < m.masters; ++i) {
        double f[3] = {0, 0, 0};
        for (int k = m.gather_offset[i]; k < m.gather_offset[i + 1]; ++k) {
            const int e = m.gather_entry[k];
            const double* B = &m.stencil_weight[3 * e];
            const double* sigma = &scratch[9 * m.entry_slave[e]];
            for (int a = 0; a < 3; ++a)
                f[a] += sigma[3 * a] * B[0] + sigma[3 * a + 1] * B[1] + sigma[3 * a + 2] * B[2];
        }
        for (int a = 0; a < 3; ++a)
            out[3 * i + a] = f[a];
    }
}

} // namespace hmps
