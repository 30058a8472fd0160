// The hot loops shared by compute_forces() and step(): a pass over slaves that evaluates
// strains, energy and the stress-like derivatives, and a pass over masters that gathers
// them into forces in a fixed order (docs/formulation.md §3-4). Internal to the engine.
#pragma once

#include "director.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <cmath>
#include <vector>

namespace hmps::kernel {

// Four slaves side by side in the slave pass: GCC's generic vectors, one AVX2 register in
// the slave loop that kernel.cpp compiles for AVX2 (and picks when the machine has it).
using Lanes = double __attribute__((vector_size(4 * sizeof(double))));
constexpr int lane_count = 4;

// x = sqrt(x), lane by lane (in place: a 32-byte vector is not passed by value, whose ABI
// depends on the build's target).
inline void take_sqrt(double& x) {
    x = std::sqrt(x);
}
inline void take_sqrt(Lanes& x) {
    for (int l = 0; l < lane_count; ++l)
        x[l] = std::sqrt(x[l]);
}

// The slave formulas below take their number type as a template parameter: double for one
// slave, or Lanes (kernel.cpp) for several slaves side by side in SIMD lanes. Lanes only
// applies the same IEEE operations lane by lane in the same order, so each slave's result is
// bit for bit that of the double version.

// Values per slave in State::slave_work: a_s dW/dg_1, dW/dg_2, dW/dh_1, dW/dh_2 (3 each), the
// shear's director term (3), with the bond shear its chord term (3), and with
// AcrossBond::chords the across-bond resultants its chords carry (2, write_chord_resultants()).
constexpr int slave_work_size = 20;
constexpr int chord_resultants_at = 18;

// Surface gradient g_a = sum_j B_ja r_j (+ periodic shift), director gradient
// h_a = sum_j B_ja d_j of one slave, and what its transverse shear needs: with the bond shear
// the chord r_b - r_a between the bond's masters (stencil entries 0 and 1, + periodic shift)
// and their director sum d_a + d_b; with the stencil shear (and for director hourglass
// control) the sum of all stencil directors.
// The most transverse chords a slave has (Model::chord_*): two per face of its bond.
constexpr int max_transverse_chords = 4;

template <class T> struct BasicSlaveGradients {
    T g1[3], g2[3], h1[3], h2[3];
    T chord[3];         // bond shear only
    T director_sum[3];  // bond shear: d_a + d_b; stencil shear: sum_j d_j
    T director_mean[3]; // sum_j d_j / n, only with director hourglass control
    // Only with director hourglass control: the least-squares director gradient
    // sum_j d_j (A^-1 X_j)^T (Model::hourglass_weight), whose residual map is a projection.
    T fit1[3], fit2[3];
    // AcrossBond::chords: the transverse chords c_k = r_other - r_end (+ shift) and
    // their director differences t_k = d_other - d_end.
    T transverse[max_transverse_chords][3];
    T transverse_turn[max_transverse_chords][3];
    int transverse_chords = 0;
};
using SlaveGradients = BasicSlaveGradients<double>;

// The gradients of slave s from the positions and directors of its stencil entries, which
// position_of(e) and director_of(e) give (3 values each) for e in stencil_offset[s] .. end.
// size: the stencil's size when the caller knows it (the slave pass does for the 6 masters of
// an interior bond and the 4 of a boundary one, so the loop unrolls), 0 for any size.
template <int size, class T, class PositionOf, class DirectorOf>
[[gnu::always_inline]] inline BasicSlaveGradients<T>
stencil_gradients(const Model& model, int s, const PositionOf& position_of,
                  const DirectorOf& director_of) {
    BasicSlaveGradients<T> q;
    const double* shift = &model.gradient_shift[6 * s];
    const int begin = model.stencil_offset[s];
    const int end = size > 0 ? begin + size : model.stencil_offset[s + 1];
    const bool bond = model.bond_shear();
    const bool stencil_sum = !bond || model.director_hourglass;
    T stencil_director_sum[3];
    for (int k = 0; k < 3; ++k) {
        q.g1[k] = T(shift[k]);
        q.g2[k] = T(shift[3 + k]);
        q.h1[k] = q.h2[k] = stencil_director_sum[k] = T{};
    }
    for (int e = begin; e < end; ++e) {
        const double b1 = model.stencil_weight[2 * e], b2 = model.stencil_weight[2 * e + 1];
        const T* r = position_of(e);
        const T* d = director_of(e);
        for (int k = 0; k < 3; ++k) {
            q.g1[k] += b1 * r[k];
            q.g2[k] += b2 * r[k];
            q.h1[k] += b1 * d[k];
            q.h2[k] += b2 * d[k];
        }
        if (stencil_sum)
            for (int k = 0; k < 3; ++k)
                stencil_director_sum[k] += d[k];
    }
    if (bond) {
        const T *ra = position_of(begin), *rb = position_of(begin + 1);
        const T *da = director_of(begin), *db = director_of(begin + 1);
        const double* bond_shift = &model.bond_shift[3 * s];
        for (int k = 0; k < 3; ++k) {
            q.chord[k] = rb[k] - ra[k] + bond_shift[k];
            q.director_sum[k] = da[k] + db[k];
        }
    } else {
        for (int k = 0; k < 3; ++k)
            q.director_sum[k] = stencil_director_sum[k];
    }
    if (model.director_hourglass) {
        const double weight = 1.0 / (end - begin);
        for (int k = 0; k < 3; ++k) {
            q.director_mean[k] = weight * stencil_director_sum[k];
            q.fit1[k] = q.fit2[k] = T{};
        }
        for (int e = begin; e < end; ++e) {
            const double* b = &model.hourglass_weight[2 * e];
            const T* d = director_of(e);
            for (int k = 0; k < 3; ++k) {
                q.fit1[k] += b[0] * d[k];
                q.fit2[k] += b[1] * d[k];
            }
        }
    }
    const int chord_begin = model.chord_offset[s];
    q.transverse_chords = model.chord_offset[s + 1] - chord_begin;
    for (int c = 0; c < q.transverse_chords; ++c) {
        const int chord = chord_begin + c;
        const int end_entry = model.chord_entry[2 * chord];
        const int other_entry = model.chord_entry[2 * chord + 1];
        const T *r_end = position_of(end_entry), *r_other = position_of(other_entry);
        const T *d_end = director_of(end_entry), *d_other = director_of(other_entry);
        for (int k = 0; k < 3; ++k) {
            q.transverse[c][k] = r_other[k] - r_end[k];
            q.transverse_turn[c][k] = d_other[k] - d_end[k];
        }
        if (model.chord_shifted)
            for (int k = 0; k < 3; ++k)
                q.transverse[c][k] += model.chord_shift[3 * chord + k];
    }
    return q;
}

// The gradients of slave s from the masters' positions and directors (3 per master).
template <int size = 0>
inline SlaveGradients gradients(const Model& model, const std::vector<double>& position,
                                const std::vector<double>& director, int s) {
    const int* master = model.stencil_master.data();
    return stencil_gradients<size, double>(
        model, s, [&](int e) { return &position[3 * master[e]]; },
        [&](int e) { return &director[3 * master[e]]; });
}

template <class T> inline T dot3(const T* a, const T* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Slave director ds and length = |director_sum|. Stencil shear: ds = normalize(sum_j d_j).
// Bond shear: the plain mean (d_a + d_b) / 2, not normalized (length 1, unused): the bond's two
// directors can turn far apart in a sharp fold, where normalizing their sum would divide the
// director stiffness by |d_a + d_b|^2 -> 0; the mean's length, cos of half their angle, leaves
// the small-strain shear as it is.
template <class T>
inline void normalize_director_sum(const BasicSlaveGradients<T>& q, bool bond, T ds[3], T& length) {
    if (bond) {
        for (int k = 0; k < 3; ++k)
            ds[k] = 0.5 * q.director_sum[k];
        length = T{} + 1.0;
        return;
    }
    length = dot3(q.director_sum, q.director_sum);
    take_sqrt(length);
    for (int k = 0; k < 3; ++k)
        ds[k] = q.director_sum[k] / length;
}

// The same for one slave of the model; returns length.
inline double slave_director(const Model& model, const SlaveGradients& q, double ds[3]) {
    double length;
    normalize_director_sum(q, model.bond_shear(), ds, length);
    return length;
}

// Strain measures of one slave (slave frame, symmetric tensors as (11, 22, 12)). gam: the
// stencil shear's two components G^T ds; the bond shear's one component along the bond in
// gam[0] (gam[1] = 0).
template <class T> struct BasicSlaveMeasures { T eps[3], gam[2], kap[3]; };
using SlaveMeasures = BasicSlaveMeasures<double>;

// Reference values of a slave for measures(): G0^T G0 and sym(G0^T H0) as (11, 22, 12), the
// reference shear (2 values), for the bond shear 1 / L of the reference bond and, for the
// across-bond chords, beta_k, |C_k|^2 and C_k . T_k of its transverse chords and (p, q)
// (Model::chord_*; unread without chords).
template <class T> struct BasicSlaveReference {
    const T *metric0, *shear0, *curvature0;
    T inverse_length;
    const T *chord_coefficient = nullptr, *chord_reference = nullptr,
            *chord_curvature_reference = nullptr, *chord_tie = nullptr;
};

// The measures from the gradients and the slave director. The bond shear is the tied shear of
// assumed-natural-strain shells (docs/formulation.md, "Transverse shear"): chord . ds / L,
// which a bending field whose director tilt matches the chord's slope leaves at zero.
template <class T>
inline BasicSlaveMeasures<T> measures(const BasicSlaveGradients<T>& q, const T* ds,
                                      const BasicSlaveReference<T>& reference, bool bond) {
    BasicSlaveMeasures<T> m;
    m.eps[0] = 0.5 * (dot3(q.g1, q.g1) - reference.metric0[0]);
    m.eps[1] = 0.5 * (dot3(q.g2, q.g2) - reference.metric0[1]);
    m.eps[2] = 0.5 * (dot3(q.g1, q.g2) - reference.metric0[2]);
    if (bond) {
        m.gam[0] = dot3(q.chord, ds) * reference.inverse_length - reference.shear0[0];
        m.gam[1] = T{};
    } else {
        m.gam[0] = dot3(q.g1, ds) - reference.shear0[0];
        m.gam[1] = dot3(q.g2, ds) - reference.shear0[1];
    }
    m.kap[0] = dot3(q.g1, q.h1) - reference.curvature0[0];
    m.kap[1] = dot3(q.g2, q.h2) - reference.curvature0[1];
    m.kap[2] = 0.5 * (dot3(q.g1, q.h2) + dot3(q.g2, q.h1)) - reference.curvature0[2];
    if (q.transverse_chords > 0) {
        // The tied strains across the bond (docs/formulation.md, "Strains across a bond"): from
        // each chord's own stretch and turn, which bending without stretching leaves at zero
        // and a circle's arc measures to (k L)^2 / 12.
        T stretch = T{}, turn = T{};
        for (int c = 0; c < q.transverse_chords; ++c) {
            const T& beta = reference.chord_coefficient[c];
            stretch +=
                beta * (dot3(q.transverse[c], q.transverse[c]) - reference.chord_reference[c]);
            turn += beta * (dot3(q.transverse[c], q.transverse_turn[c]) -
                            reference.chord_curvature_reference[c]);
        }
        m.eps[1] = stretch - reference.chord_tie[0] * m.eps[0] - reference.chord_tie[1] * m.eps[2];
        m.kap[1] =
            2.0 * turn - reference.chord_tie[0] * m.kap[0] - reference.chord_tie[1] * m.kap[2];
    }
    return m;
}

inline BasicSlaveReference<double> slave_reference(const Model& model, int s) {
    const int chord = model.chord_offset[s];
    return {&model.metric0[3 * s],
            &model.shear0[2 * s],
            &model.curvature0[3 * s],
            model.bond_inverse_length[s],
            model.chord_coefficient.data() + chord,
            model.chord_reference.data() + chord,
            model.chord_curvature_reference.data() + chord,
            &model.chord_tie[2 * s]};
}

inline SlaveMeasures measures(const Model& model, int s, const SlaveGradients& q,
                              const double* ds) {
    return measures(q, ds, slave_reference(model, s), model.bond_shear());
}

SlaveMeasures slave_measures(const Model& model, const State& state, int slave);
// The same from any positions and directors (3 per master), as the viscous pass's
// remembered start of the step.
SlaveMeasures slave_measures(const Model& model, const std::vector<double>& position,
                             const std::vector<double>& director, int slave);

// Plane-stress resultant C [(1 - nu) e + nu tr(e) I] of a symmetric (11, 22, 12) measure:
// N from eps with C = membrane_stiffness, M from kap with C = bending_stiffness.
template <class T>
inline void plane_stress_resultant(double stiffness, double poisson, const T e[3], T out[3]) {
    const T trace = e[0] + e[1];
    out[0] = stiffness * ((1 - poisson) * e[0] + poisson * trace);
    out[1] = stiffness * ((1 - poisson) * e[1] + poisson * trace);
    out[2] = stiffness * (1 - poisson) * e[2];
}

// Resultants N, Q, M conjugate to (eps, gam, kap), symmetric ones as (11, 22, 12).
template <class T> struct BasicResultants { T n[3], q[2], m[3]; };
using Resultants = BasicResultants<double>;

// C (eps, gam, kap) with the model's plane-stress and shear stiffnesses, scaled by factor
// (1 for the elastic resultants, the retardation time over dt for viscous ones from strain
// increments). shear_weight: the slave's Model::shear_weight (1 for the stencil shear).
template <class T, class Weight>
inline BasicResultants<T> elastic_resultants(const Model& model, const BasicSlaveMeasures<T>& e,
                                             const Weight& shear_weight, double factor = 1.0) {
    const double nu = model.material.poisson;
    BasicResultants<T> r;
    plane_stress_resultant(factor * model.membrane_stiffness, nu, e.eps, r.n);
    plane_stress_resultant(factor * model.bending_stiffness, nu, e.kap, r.m);
    const Weight shear = factor * model.shear_stiffness * shear_weight;
    r.q[0] = shear * e.gam[0];
    r.q[1] = shear * e.gam[1];
    return r;
}

// scale * (N : eps, Q . gam, M : kap) into out; eps12 counts twice in eps : eps.
template <class T, class Scale>
inline void work_densities(const BasicResultants<T>& r, const BasicSlaveMeasures<T>& e,
                           const Scale& scale, T out[3]) {
    out[0] = scale * (r.n[0] * e.eps[0] + r.n[1] * e.eps[1] + 2 * r.n[2] * e.eps[2]);
    out[1] = scale * (r.q[0] * e.gam[0] + r.q[1] * e.gam[1]);
    out[2] = scale * (r.m[0] * e.kap[0] + r.m[1] * e.kap[1] + 2 * r.m[2] * e.kap[2]);
}

// With AcrossBond::chords, eps_22 and kap_22 depend on the state through the chords
// and through p eps_11 + q eps_12 (p kap_11 + q kap_12), not through g2 . g2 (g2 . h2): the
// resultants that multiply the gradients in write_slave_work() are then N_11 - p N_22, 0 and
// N_12 - q N_22 / 2 (the same for M), and the chords carry the rest (write_chord_resultants()).
template <class T>
inline BasicResultants<T> gradient_resultants(const BasicResultants<T>& r,
                                              const BasicSlaveGradients<T>& q,
                                              const BasicSlaveReference<T>& reference) {
    if (q.transverse_chords == 0) return r;
    BasicResultants<T> path = r;
    path.n[0] = r.n[0] - reference.chord_tie[0] * r.n[1];
    path.n[1] = T{};
    path.n[2] = r.n[2] - 0.5 * reference.chord_tie[1] * r.n[1];
    path.m[0] = r.m[0] - reference.chord_tie[0] * r.m[1];
    path.m[1] = T{};
    path.m[2] = r.m[2] - 0.5 * reference.chord_tie[1] * r.m[1];
    return path;
}

// The chords' share of a slave's work (slave_work entries chord_resultants_at, + 1):
// 2 a_s N_22 and 2 a_s M_22, zero without transverse chords. A chord c_k = r_other - r_end
// (+ shift), t_k = d_other - d_end then takes a_s dW/dc_k = beta_k (2 a_s N_22 c_k +
// 2 a_s M_22 t_k) and a_s dW/dt_k = beta_k 2 a_s M_22 c_k, which act at its other master
// and, negated, at its bond end. The gather forms them there from the two masters' state,
// with the slaves that share the chord summed first (Model::chord_pair_*): 2 values stored
// per slave instead of 6 per chord.
template <class T, class Scalar>
inline void write_chord_resultants(const Scalar& area, const BasicResultants<T>& r,
                                   const BasicSlaveGradients<T>& q, T* w) {
    if (q.transverse_chords == 0) {
        w[chord_resultants_at] = T{};
        w[chord_resultants_at + 1] = T{};
        return;
    }
    w[chord_resultants_at] = (2.0 * area) * r.n[1];
    w[chord_resultants_at + 1] = (2.0 * area) * r.m[1];
}

// Lanes pass by reference here and above: a 32-byte vector passed by value travels in a ymm
// register from the AVX2 slave loop but in memory to a copy compiled for the default target,
// and where the compiler does not inline (-O2 with sanitizers) that mismatch gave garbage: a
// stable step 34 times too small on the cantilever.
// The slave's slave_work_size values: a_s dW/dg_a and a_s dW/dh_b; the director term, the
// derivative through ds with respect to each director in its sum ((I - ds ds^T) dW/dds /
// |director_sum| for the stencil shear's normalized sum, dW/dds / 2 for the bond's mean); and
// with the bond shear a_s dW/dchord.
template <class T, class Scalar>
inline void write_slave_work(const Scalar& area, const BasicResultants<T>& r,
                             const BasicSlaveGradients<T>& q, const T ds[3], const T& length,
                             const Scalar& inverse_length, bool bond, T* w) {
    T shear_pull[3]; // dW/dds
    for (int k = 0; k < 3; ++k) {
        w[k] = area * (r.n[0] * q.g1[k] + r.n[2] * q.g2[k] + r.m[0] * q.h1[k] + r.m[2] * q.h2[k]);
        w[3 + k] =
            area * (r.n[2] * q.g1[k] + r.n[1] * q.g2[k] + r.m[2] * q.h1[k] + r.m[1] * q.h2[k]);
        w[6 + k] = area * (r.m[0] * q.g1[k] + r.m[2] * q.g2[k]);
        w[9 + k] = area * (r.m[2] * q.g1[k] + r.m[1] * q.g2[k]);
    }
    if (bond) {
        // ds = (d_a + d_b) / 2: dW/dd_a = dW/dd_b = Q chord / (2 L).
        const T along_bond = area * r.q[0] * inverse_length;
        for (int k = 0; k < 3; ++k) {
            w[12 + k] = 0.5 * along_bond * q.chord[k];
            w[15 + k] = along_bond * ds[k];
        }
        return;
    }
    for (int k = 0; k < 3; ++k) {
        w[k] += area * r.q[0] * ds[k];
        w[3 + k] += area * r.q[1] * ds[k];
        shear_pull[k] = r.q[0] * q.g1[k] + r.q[1] * q.g2[k];
        w[15 + k] = T{};
    }
    const T along = dot3(shear_pull, ds);
    const T scale = area / length;
    for (int k = 0; k < 3; ++k)
        w[12 + k] = scale * (shear_pull[k] - along * ds[k]);
}

// Director hourglass control. The slave measures see the stencil directors only through
// their sum (ds) and their least-squares gradient (H), so a director field that is not linear
// across a stencil goes unseen except for what leaks into H. On the bond-midpoint lattice the
// checkerboard tilt d_j = cos(phi) n + (-1)^(i+j) sin(phi) t sums to cos(phi) n over every stencil:
// no shear strain at any phi, only bending, which scales as h^3. With h << dx (cloth) it is
// nearly a mechanism; the directors of a sheet hung from a point fan out in it, so that
// |sum_j d_j| / n falls (to 0.33 when cloth_hang broke down at 0.9 x the stable step, 0.15 at
// 0.25 x) and the director stiffness, which normalizing ds divides by |sum_j d_j|^2, outgrows
// the step. A transverse shear strain is what a Reissner-Mindlin shell pays for such a tilt,
// so the unseen part pays it: the residual r_j = d_j - mean_k d_k - F X_j of the linear
// least-squares fit F (not H, whose bond-row weights would make the residual map oblique),
// whose shear strains G^T r_j (relative to the reference ones) cost k_s G h a_s / n each, as
// if the slave's area were shared by its n masters (a smaller share does not do: 0.1 of it
// and cloth_hang still breaks down, at 0.2 s). For director fields linear over the stencil,
// rigid motion and uniform bending (third order in dx / R) included, r_j vanishes; curvature
// that varies along the shell leaves a second-order residual, which converges away (the Sze
// strip, h = 0.1 m: 2.5 % of the bending energy and tip deflection -1.2 % at dx = 0.5 m,
// -0.1 % at dx = 0.25 m).

// r_j of stencil entry e (d its director; q the slave's gradients from the same directors).
template <class T>
inline void hourglass_director(const Model& model, const BasicSlaveGradients<T>& q, const T* d,
                               int e, T r[3]) {
    const double* X = &model.stencil_position[2 * e];
    for (int k = 0; k < 3; ++k)
        r[k] = d[k] - q.director_mean[k] - X[0] * q.fit1[k] - X[1] * q.fit2[k];
}

// Adds slave s's hourglass energy to energy, a_s dW/dg_a to w[0..5] and, per stencil entry,
// dU/dd_j = c G e_j (e_j its strain, c = k_s G h a_s / n; the residual map is a projection,
// so no other entry's strain enters) to entry_work[3 * (e - entry_base)].
template <class T, class DirectorOf>
inline void add_director_hourglass(const Model& model, const BasicSlaveGradients<T>& q,
                                   const DirectorOf& director_of, int s, T& energy, T* w,
                                   T* entry_work, int entry_base = 0) {
    const int begin = model.stencil_offset[s], end = model.stencil_offset[s + 1];
    // k_s G h h^2 / (h^2 + L^2): the full shear when h > L, the bending scale 5 (1 - nu) D / L^2 of
    // a tilt that varies over one bond when h << L, so that the second-order residual of smooth
    // bending does not lock a thin plate (0.019 of the Kirchhoff deflection at L/h = 1e3 with the
    // full shear, dx = L/20).
    const double h_over_length = model.thickness * model.bond_inverse_length[s];
    const double c = model.shear_stiffness * model.slave_area[s] / (end - begin) *
                     (h_over_length * h_over_length / (h_over_length * h_over_length + 1.0));
    for (int e = begin; e < end; ++e) {
        T r[3];
        hourglass_director(model, q, director_of(e), e, r);
        const T e1 = dot3(q.g1, r) - model.hourglass_shear0[2 * e];
        const T e2 = dot3(q.g2, r) - model.hourglass_shear0[2 * e + 1];
        energy += 0.5 * c * (e1 * e1 + e2 * e2);
        T* work = &entry_work[3 * (e - entry_base)];
        for (int k = 0; k < 3; ++k) {
            w[k] += c * e1 * r[k];
            w[3 + k] += c * e2 * r[k];
            work[k] = c * (e1 * q.g1[k] + e2 * q.g2[k]);
        }
    }
}

// The same with the masters' directors (3 per master) and the state's entry array.
inline void add_director_hourglass(const Model& model, const SlaveGradients& q,
                                   const std::vector<double>& director, int s, double& energy,
                                   double* w, double* entry_work) {
    const int* master = model.stencil_master.data();
    add_director_hourglass(
        model, q, [&](int e) { return &director[3 * master[e]]; }, s, energy, w, entry_work);
}

// For every slave: energies into state.slave_energy and a_s dW/d(g1, g2, h1, h2) plus the
// slave-director term into state.slave_work.
void slave_pass(const Model& model, State& state);

// For every master: gathers force and director force from the slave pass, then, when
// kick_dt > 0, kicks the velocities by kick_dt (the second half kick of a step).
void gather_pass(const Model& model, State& state, double kick_dt);

// The slave pass as worksharing loops (`omp for`, static schedule, a barrier at the end) for
// a caller inside a parallel region: advance() runs a bare run's steps in one region. Outside
// a region one thread does all of it. Every slave's result is the same bits however the
// slaves are shared out.
void slave_loop(const Model& model, State& state);

// The slave pass with Kelvin-Voigt resultants (damping.hpp, viscous_slave_pass()): energies
// as slave_loop(); each slave's strain increment from its measures at the step's start in
// state.previous_strain (which it then overwrites with its measures now), the viscous
// resultants viscous_factor C increment added to the elastic ones in the work, and its
// viscous work a_s sigma_v : increment into state.slave_dissipation. A worksharing loop as
// slave_loop(), with the same lanes.
void viscous_slave_loop(const Model& model, State& state, double viscous_factor);

// A slave's measures as State::previous_strain holds them (strain_measures values).
template <class T> inline void store_measures(const BasicSlaveMeasures<T>& m, T* out) {
    for (int k = 0; k < 3; ++k) {
        out[k] = m.eps[k];
        out[5 + k] = m.kap[k];
    }
    for (int k = 0; k < 2; ++k)
        out[3 + k] = m.gam[k];
}

// Viscous part of a slave's step (viscous_slave_loop()): the strain increment m - start,
// where start[c] is measure c as store_measures() orders them, its resultants
// factor C increment added to r, and its viscous work into dissipation.
template <class T, class Weight, class Area>
inline void add_viscous_resultants(const Model& model, const BasicSlaveMeasures<T>& m,
                                   const T start[strain_measures], const Weight& shear_weight,
                                   const Area& area, double factor, BasicResultants<T>& r,
                                   T& dissipation) {
    // Differences of the objective measures, so a rigid step gives zero to round-off.
    BasicSlaveMeasures<T> increment;
    for (int k = 0; k < 3; ++k) {
        increment.eps[k] = m.eps[k] - start[k];
        increment.kap[k] = m.kap[k] - start[5 + k];
    }
    for (int k = 0; k < 2; ++k)
        increment.gam[k] = m.gam[k] - start[3 + k];
    const BasicResultants<T> viscous = elastic_resultants(model, increment, shear_weight, factor);
    T work[3]; // a_s sigma_v : (strain increment), >= 0 as C is positive definite
    work_densities(viscous, increment, area, work);
    dissipation = work[0] + work[1] + work[2];
    for (int k = 0; k < 3; ++k) {
        r.n[k] += viscous.n[k];
        r.m[k] += viscous.m[k];
    }
    for (int k = 0; k < 2; ++k)
        r.q[k] += viscous.q[k];
}

// gather_pass for the masters begin .. end - 1 only, on the calling thread (no barrier).
void gather_masters(const Model& model, State& state, int begin, int end, double kick_dt);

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
