// The hot loops shared by compute_forces() and step(): a pass over slaves that evaluates
// strains, energy and the stress-like derivatives, and a pass over masters that gathers
// them into forces in a fixed order (FORMULATION.md §3-4). Internal to the engine.
#pragma once

#include "director.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <vector>

namespace hmps::kernel {

// Surface gradient g_a = sum_j B_ja r_j (+ periodic shift), director gradient
// h_a = sum_j B_ja d_j and director sum of one slave (its direction is the slave director),
// from any positions and directors (3 per master).
struct SlaveGradients {
    double g1[3], g2[3], h1[3], h2[3], director_sum[3];
};

inline SlaveGradients gradients(const Model& model, const std::vector<double>& position,
                                const std::vector<double>& director, int s) {
    SlaveGradients q;
    const double* shift = &model.gradient_shift[6 * s];
    for (int k = 0; k < 3; ++k) {
        q.g1[k] = shift[k];
        q.g2[k] = shift[3 + k];
        q.h1[k] = q.h2[k] = q.director_sum[k] = 0.0;
    }
    const int begin = model.stencil_offset[s], end = model.stencil_offset[s + 1];
    for (int e = begin; e < end; ++e) {
        const int j = model.stencil_master[e];
        const double b1 = model.stencil_weight[2 * e], b2 = model.stencil_weight[2 * e + 1];
        const double* r = &position[3 * j];
        const double* d = &director[3 * j];
        for (int k = 0; k < 3; ++k) {
            q.g1[k] += b1 * r[k];
            q.g2[k] += b2 * r[k];
            q.h1[k] += b1 * d[k];
            q.h2[k] += b2 * d[k];
            q.director_sum[k] += d[k];
        }
    }
    return q;
}

// Slave director ds = normalize(sum_j d_j); returns |sum_j d_j|.
inline double slave_director(const SlaveGradients& q, double ds[3]) {
    const double length = vec3::norm(q.director_sum);
    for (int k = 0; k < 3; ++k)
        ds[k] = q.director_sum[k] / length;
    return length;
}

// Strain measures of one slave (slave frame, symmetric tensors as (11, 22, 12)).
struct SlaveMeasures {
    double eps[3], gam[2], kap[3];
};

inline SlaveMeasures measures(const Model& model, int s, const SlaveGradients& q,
                              const double* ds) {
    using vec3::dot;
    const double* metric0 = &model.metric0[3 * s];
    const double* shear0 = &model.shear0[2 * s];
    const double* curvature0 = &model.curvature0[3 * s];
    SlaveMeasures m;
    m.eps[0] = 0.5 * (dot(q.g1, q.g1) - metric0[0]);
    m.eps[1] = 0.5 * (dot(q.g2, q.g2) - metric0[1]);
    m.eps[2] = 0.5 * (dot(q.g1, q.g2) - metric0[2]);
    m.gam[0] = dot(q.g1, ds) - shear0[0];
    m.gam[1] = dot(q.g2, ds) - shear0[1];
    m.kap[0] = dot(q.g1, q.h1) - curvature0[0];
    m.kap[1] = dot(q.g2, q.h2) - curvature0[1];
    m.kap[2] = 0.5 * (dot(q.g1, q.h2) + dot(q.g2, q.h1)) - curvature0[2];
    return m;
}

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

// Resultants N, Q, M conjugate to (eps, gam, kap), symmetric ones as (11, 22, 12).
struct Resultants {
    double n[3], q[2], m[3];
};

// C (eps, gam, kap) with the model's plane-stress and shear stiffnesses, scaled by factor
// (1 for the elastic resultants, the retardation time over dt for viscous ones from strain
// increments).
inline Resultants elastic_resultants(const Model& model, const SlaveMeasures& e,
                                     double factor = 1.0) {
    const double nu = model.material.poisson;
    Resultants r;
    plane_stress_resultant(factor * model.membrane_stiffness, nu, e.eps, r.n);
    plane_stress_resultant(factor * model.bending_stiffness, nu, e.kap, r.m);
    r.q[0] = factor * model.shear_stiffness * e.gam[0];
    r.q[1] = factor * model.shear_stiffness * e.gam[1];
    return r;
}

// scale * (N : eps, Q . gam, M : kap) into out; eps12 counts twice in eps : eps.
inline void work_densities(const Resultants& r, const SlaveMeasures& e, double scale,
                           double out[3]) {
    out[0] = scale * (r.n[0] * e.eps[0] + r.n[1] * e.eps[1] + 2 * r.n[2] * e.eps[2]);
    out[1] = scale * (r.q[0] * e.gam[0] + r.q[1] * e.gam[1]);
    out[2] = scale * (r.m[0] * e.kap[0] + r.m[1] * e.kap[1] + 2 * r.m[2] * e.kap[2]);
}

// a_s dW/dg_a, a_s dW/dh_b and the slave-director term (I - ds ds^T) dW/dds / |sum_j d_j|
// (the derivative of ds = normalize(sum_j d_j) with respect to each d_j), 15 values.
inline void write_slave_work(double area, const Resultants& r, const SlaveGradients& q,
                             const double ds[3], double length, double* w) {
    double qv[3];
    for (int k = 0; k < 3; ++k) {
        w[k] = area * (r.n[0] * q.g1[k] + r.n[2] * q.g2[k] + r.q[0] * ds[k] + r.m[0] * q.h1[k] +
                       r.m[2] * q.h2[k]);
        w[3 + k] = area * (r.n[2] * q.g1[k] + r.n[1] * q.g2[k] + r.q[1] * ds[k] + r.m[2] * q.h1[k] +
                           r.m[1] * q.h2[k]);
        w[6 + k] = area * (r.m[0] * q.g1[k] + r.m[2] * q.g2[k]);
        w[9 + k] = area * (r.m[2] * q.g1[k] + r.m[1] * q.g2[k]);
        qv[k] = r.q[0] * q.g1[k] + r.q[1] * q.g2[k];
    }
    const double along = vec3::dot(qv, ds);
    const double scale = area / length;
    for (int k = 0; k < 3; ++k)
        w[12 + k] = scale * (qv[k] - along * ds[k]);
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
