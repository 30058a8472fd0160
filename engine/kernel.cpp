#include "kernel.hpp"

#include "director.hpp"

#include <cmath>

namespace hmps::kernel {

namespace {

// Surface gradient g_a = sum_j B_ja r_j (+ periodic shift), director gradient
// h_a = sum_j B_ja d_j and director sum of one slave (its direction is the slave director).
struct SlaveGradients {
    double g1[3], g2[3], h1[3], h2[3], director_sum[3];
};

inline SlaveGradients gradients(const Model& model, const State& state, int s) {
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
        const double* r = &state.position[3 * j];
        const double* d = &state.director[3 * j];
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

inline double dot(const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline SlaveMeasures measures(const Model& model, int s, const SlaveGradients& q,
                              const double* ds) {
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

} // namespace

SlaveMeasures slave_measures(const Model& model, const State& state, int slave) {
    const SlaveGradients q = gradients(model, state, slave);
    const double length = std::sqrt(dot(q.director_sum, q.director_sum));
    const double ds[3] = {q.director_sum[0] / length, q.director_sum[1] / length,
                          q.director_sum[2] / length};
    return measures(model, slave, q, ds);
}

void slave_pass(const Model& model, State& state) {
    const double nu = model.material.poisson;
    const double cm = model.membrane_stiffness, cs = model.shear_stiffness,
                 cb = model.bending_stiffness;
#pragma omp parallel for schedule(static)
    for (int s = 0; s < model.slaves; ++s) {
        const SlaveGradients q = gradients(model, state, s);
        const double length = std::sqrt(dot(q.director_sum, q.director_sum));
        const double ds[3] = {q.director_sum[0] / length, q.director_sum[1] / length,
                              q.director_sum[2] / length};
        const SlaveMeasures m = measures(model, s, q, ds);

        // Plane-stress resultants N, Q, M = dW/d(eps, gam, kap); eps12 counts twice in eps:eps.
        double n[3], bending[3];
        plane_stress_resultant(cm, nu, m.eps, n);
        plane_stress_resultant(cb, nu, m.kap, bending);
        const double n11 = n[0], n22 = n[1], n12 = n[2];
        const double m11 = bending[0], m22 = bending[1], m12 = bending[2];
        const double q1 = cs * m.gam[0], q2 = cs * m.gam[1];

        const double area = model.slave_area[s];
        double* energy = &state.slave_energy[3 * s];
        energy[0] = area * 0.5 * (n11 * m.eps[0] + n22 * m.eps[1] + 2 * n12 * m.eps[2]);
        energy[1] = area * 0.5 * (q1 * m.gam[0] + q2 * m.gam[1]);
        energy[2] = area * 0.5 * (m11 * m.kap[0] + m22 * m.kap[1] + 2 * m12 * m.kap[2]);

        // a_s dW/dg_a, a_s dW/dh_b and the slave-director term (I - ds ds^T) dW/dds / |sum_j d_j|,
        // the derivative of ds = normalize(sum_j d_j) with respect to each d_j.
        double* w = &state.slave_work[15 * s];
        double qv[3];
        for (int k = 0; k < 3; ++k) {
            w[k] =
                area * (n11 * q.g1[k] + n12 * q.g2[k] + q1 * ds[k] + m11 * q.h1[k] + m12 * q.h2[k]);
            w[3 + k] =
                area * (n12 * q.g1[k] + n22 * q.g2[k] + q2 * ds[k] + m12 * q.h1[k] + m22 * q.h2[k]);
            w[6 + k] = area * (m11 * q.g1[k] + m12 * q.g2[k]);
            w[9 + k] = area * (m12 * q.g1[k] + m22 * q.g2[k]);
            qv[k] = q1 * q.g1[k] + q2 * q.g2[k];
        }
        const double along = dot(qv, ds);
        const double scale = area / length;
        for (int k = 0; k < 3; ++k)
            w[12 + k] = scale * (qv[k] - along * ds[k]);
    }
}

void gather_pass(const Model& model, State& state, double kick_dt) {
    const bool small = model.rotations == Rotations::small;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i) {
        double f[3] = {0, 0, 0}, g[3] = {0, 0, 0};
        for (int k = model.gather_offset[i]; k < model.gather_offset[i + 1]; ++k) {
            const int e = model.gather_entry[k];
            const double b1 = model.stencil_weight[2 * e], b2 = model.stencil_weight[2 * e + 1];
            const double* w = &state.slave_work[15 * model.entry_slave[e]];
            for (int c = 0; c < 3; ++c) {
                f[c] -= b1 * w[c] + b2 * w[3 + c];
                g[c] -= b1 * w[6 + c] + b2 * w[9 + c] + w[12 + c];
            }
        }
        for (int c = 0; c < 3; ++c) {
            state.force[3 * i + c] = f[c];
            state.director_force[3 * i + c] = g[c];
        }
        if (kick_dt > 0.0) kick_master(model, state, i, kick_dt, small);
    }
}

void kick_pass(const Model& model, State& state, double dt) {
    const bool small = model.rotations == Rotations::small;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i)
        kick_master(model, state, i, dt, small);
}

} // namespace hmps::kernel
