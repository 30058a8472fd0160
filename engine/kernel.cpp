#include "kernel.hpp"

#include "director.hpp"

#include <algorithm>
#include <cmath>

namespace hmps::kernel {

SlaveMeasures slave_measures(const Model& model, const State& state, int slave) {
    return slave_measures(model, state.position, state.director, slave);
}

SlaveMeasures slave_measures(const Model& model, const std::vector<double>& position,
                             const std::vector<double>& director, int slave) {
    const SlaveGradients q = gradients(model, position, director, slave);
    double ds[3];
    slave_director(model, q, ds);
    return measures(model, slave, q, ds);
}

namespace {

// Energies and work of slave s, whose stencil has size masters (0: any number); with
// viscous, the Kelvin-Voigt resultants of viscous_slave_loop() too.
template <int size, bool viscous>
void evaluate_slave(const Model& model, State& state, int s, double viscous_factor) {
    const SlaveGradients q = gradients<size>(model, state.position, state.director, s);
    double ds[3];
    const double length = slave_director(model, q, ds);
    const BasicSlaveReference<double> reference = slave_reference(model, s);
    const SlaveMeasures m = measures(q, ds, reference, model.bond_shear());

    Resultants r = elastic_resultants(model, m, model.shear_weight[s]);
    const double area = model.slave_area[s];
    double* work = &state.slave_work[slave_work_size * s];
    work_densities(r, m, 0.5 * area, &state.slave_energy[3 * s]);
    if constexpr (viscous) {
        double* strain = &state.previous_strain[strain_measures * s];
        add_viscous_resultants(model, m, strain, model.shear_weight[s], area, viscous_factor, r,
                               state.slave_dissipation[s]);
        store_measures(m, strain);
    }
    write_slave_work(area, gradient_resultants(r, q, reference), q, ds, length,
                     model.bond_inverse_length[s], model.bond_shear(), work);
    write_chord_resultants(area, r, q, work);
    if (model.director_hourglass)
        add_director_hourglass(model, q, state.director, s, state.slave_energy[3 * s + 1], work,
                               state.entry_director_work.data());
}

// Force and director force on master i; the hourglass terms come per entry, between the
// slave terms, in the order the gather has always summed them.
template <bool hourglass> void gather_master(const Model& model, State& state, int i) {
    const int* gather_slave = model.gather_slave.data();
    const double* gather_weight = model.gather_weight.data();
    const double* gather_shear = model.gather_shear.data();
    const double* slave_work = state.slave_work.data();
    double f[3] = {0, 0, 0}, g[3] = {0, 0, 0};
    for (int k = model.gather_offset[i]; k < model.gather_offset[i + 1]; ++k) {
        const double b1 = gather_weight[2 * k], b2 = gather_weight[2 * k + 1];
        const double chord = gather_shear[2 * k], director = gather_shear[2 * k + 1];
        const double* w = &slave_work[slave_work_size * gather_slave[k]];
        for (int c = 0; c < 3; ++c) {
            f[c] -= b1 * w[c] + b2 * w[3 + c] + chord * w[15 + c];
            g[c] -= b1 * w[6 + c] + b2 * w[9 + c] + director * w[12 + c];
        }
        if constexpr (hourglass) {
            const double* entry_work = &state.entry_director_work[3 * model.gather_entry[k]];
            for (int c = 0; c < 3; ++c)
                g[c] -= entry_work[c];
        }
    }
    // The transverse chords from i to each neighbour j: their slaves' resultants summed
    // first, then one force from the two masters' difference (write_chord_resultants()).
    const double* position = state.position.data();
    const double* director = state.director.data();
    for (int p = model.chord_pair_offset[i]; p < model.chord_pair_offset[i + 1]; ++p) {
        double pull = 0.0, bend = 0.0;
        for (int t = model.chord_term_offset[p]; t < model.chord_term_offset[p + 1]; ++t) {
            const double beta = model.chord_term_coefficient[t];
            const double* w = &slave_work[slave_work_size * model.chord_term_slave[t]];
            pull += beta * w[chord_resultants_at];
            bend += beta * w[chord_resultants_at + 1];
        }
        const int j = model.chord_pair_master[p];
        double chord[3], turn[3];
        for (int c = 0; c < 3; ++c) {
            chord[c] = position[3 * i + c] - position[3 * j + c];
            turn[c] = director[3 * i + c] - director[3 * j + c];
        }
        if (model.chord_shifted)
            for (int c = 0; c < 3; ++c)
                chord[c] += model.chord_pair_shift[3 * p + c];
        for (int c = 0; c < 3; ++c) {
            f[c] -= pull * chord[c] + bend * turn[c];
            g[c] -= bend * chord[c];
        }
    }
    for (int c = 0; c < 3; ++c) {
        state.force[3 * i + c] = f[c];
        state.director_force[3 * i + c] = g[c];
    }
}

// A lane mask for the vector ?: of Lanes (all bits set where true).
using EndMask = long long __attribute__((vector_size(4 * sizeof(long long))));

// values[index[l]] in lane l.
[[gnu::always_inline]] inline Lanes lanes_at(const double* values, const int (&index)[lane_count]) {
    static_assert(lane_count == 4);
    return Lanes{values[index[0]], values[index[1]], values[index[2]], values[index[3]]};
}

// values[stride * slaves[l] + c] in lane l.
[[gnu::always_inline]] inline Lanes per_slave(const std::vector<double>& values, int stride,
                                              const int* slaves, int c) {
    int index[lane_count];
    for (int l = 0; l < lane_count; ++l)
        index[l] = stride * slaves[l] + c;
    return lanes_at(values.data(), index);
}

// The slaves slaves[0 .. lane_count - 1], each with the 6-master stencil of an interior bond
// (and its 4 transverse chords with AcrossBond::chords), the bond shear and no hourglass
// control, in the lanes of one evaluation: the same operations in the same order as
// evaluate_slave<6> (the build contracts no multiply-add: -std=c++20, not gnu++20), so the
// same bits.
template <bool viscous>
[[gnu::always_inline]] inline void evaluate_lanes(const Model& model, State& state,
                                                  const int* slaves, double viscous_factor) {
    BasicSlaveGradients<Lanes> q;
    for (int k = 0; k < 3; ++k) {
        q.g1[k] = per_slave(model.gradient_shift, 6, slaves, k);
        q.g2[k] = per_slave(model.gradient_shift, 6, slaves, 3 + k);
        q.h1[k] = q.h2[k] = Lanes{};
    }
    Lanes entry_position[6][3], entry_director[6][3];
    for (int e = 0; e < 6; ++e) {
        int weight1[lane_count], weight2[lane_count], master[lane_count];
        for (int l = 0; l < lane_count; ++l) {
            const int entry = model.stencil_offset[slaves[l]] + e;
            weight1[l] = 2 * entry;
            weight2[l] = 2 * entry + 1;
            master[l] = 3 * model.stencil_master[entry];
        }
        const Lanes b1 = lanes_at(model.stencil_weight.data(), weight1);
        const Lanes b2 = lanes_at(model.stencil_weight.data(), weight2);
        for (int k = 0; k < 3; ++k) {
            const Lanes r = lanes_at(state.position.data() + k, master);
            const Lanes d = lanes_at(state.director.data() + k, master);
            entry_position[e][k] = r;
            entry_director[e][k] = d;
            q.g1[k] += b1 * r;
            q.g2[k] += b2 * r;
            q.h1[k] += b1 * d;
            q.h2[k] += b2 * d;
        }
    }
    for (int k = 0; k < 3; ++k) {
        const Lanes shift = per_slave(model.bond_shift, 3, slaves, k);
        q.chord[k] = entry_position[1][k] - entry_position[0][k] + shift;
        q.director_sum[k] = entry_director[0][k] + entry_director[1][k];
    }
    const bool tied = model.across_bond == AcrossBond::chords;
    Lanes chord_coefficient[max_transverse_chords], chord_reference[max_transverse_chords],
        chord_curvature_reference[max_transverse_chords], chord_tie[2];
    if (tied) {
        // Chord c runs from end 0 or 1 to place c + 2 (Model::interior_slaves): the lanes pick
        // their end's values, which the loop above loaded.
        q.transverse_chords = max_transverse_chords;
        for (int c = 0; c < max_transverse_chords; ++c) {
            int chord[lane_count];
            EndMask from_b;
            for (int l = 0; l < lane_count; ++l) {
                chord[l] = model.chord_offset[slaves[l]] + c;
                from_b[l] =
                    model.chord_entry[2 * chord[l]] != model.stencil_offset[slaves[l]] ? -1 : 0;
            }
            for (int k = 0; k < 3; ++k) {
                const Lanes r_end = from_b ? entry_position[1][k] : entry_position[0][k];
                const Lanes d_end = from_b ? entry_director[1][k] : entry_director[0][k];
                q.transverse[c][k] = entry_position[c + 2][k] - r_end;
                q.transverse_turn[c][k] = entry_director[c + 2][k] - d_end;
            }
            if (model.chord_shifted)
                for (int k = 0; k < 3; ++k) {
                    int shift[lane_count];
                    for (int l = 0; l < lane_count; ++l)
                        shift[l] = 3 * chord[l] + k;
                    q.transverse[c][k] += lanes_at(model.chord_shift.data(), shift);
                }
            chord_coefficient[c] = lanes_at(model.chord_coefficient.data(), chord);
            chord_reference[c] = lanes_at(model.chord_reference.data(), chord);
            chord_curvature_reference[c] = lanes_at(model.chord_curvature_reference.data(), chord);
        }
        for (int c = 0; c < 2; ++c)
            chord_tie[c] = per_slave(model.chord_tie, 2, slaves, c);
    }
    Lanes ds[3], length;
    normalize_director_sum(q, true, ds, length);
    Lanes metric0[3], shear0[2], curvature0[3];
    for (int c = 0; c < 3; ++c) {
        metric0[c] = per_slave(model.metric0, 3, slaves, c);
        curvature0[c] = per_slave(model.curvature0, 3, slaves, c);
    }
    for (int c = 0; c < 2; ++c)
        shear0[c] = per_slave(model.shear0, 2, slaves, c);
    const Lanes area = per_slave(model.slave_area, 1, slaves, 0);
    const Lanes inverse_length = per_slave(model.bond_inverse_length, 1, slaves, 0);
    const Lanes shear_weight = per_slave(model.shear_weight, 1, slaves, 0);
    const BasicSlaveReference<Lanes> reference{metric0,
                                               shear0,
                                               curvature0,
                                               inverse_length,
                                               chord_coefficient,
                                               chord_reference,
                                               chord_curvature_reference,
                                               chord_tie};
    const BasicSlaveMeasures<Lanes> m = measures(q, ds, reference, true);
    BasicResultants<Lanes> r = elastic_resultants(model, m, shear_weight);
    Lanes energy[3], work[slave_work_size];
    work_densities(r, m, 0.5 * area, energy);
    if constexpr (viscous) {
        Lanes start[strain_measures], dissipation;
        for (int c = 0; c < strain_measures; ++c)
            start[c] = per_slave(state.previous_strain, strain_measures, slaves, c);
        add_viscous_resultants(model, m, start, shear_weight, area, viscous_factor, r, dissipation);
        Lanes now[strain_measures];
        store_measures(m, now);
        for (int l = 0; l < lane_count; ++l) {
            state.slave_dissipation[slaves[l]] = dissipation[l];
            for (int c = 0; c < strain_measures; ++c)
                state.previous_strain[strain_measures * slaves[l] + c] = now[c][l];
        }
    }
    write_slave_work(area, gradient_resultants(r, q, reference), q, ds, length, inverse_length,
                     true, work);
    write_chord_resultants(area, r, q, work);
    for (int l = 0; l < lane_count; ++l) {
        for (int c = 0; c < 3; ++c)
            state.slave_energy[3 * slaves[l] + c] = energy[c][l];
        for (int c = 0; c < slave_work_size; ++c)
            state.slave_work[slave_work_size * slaves[l] + c] = work[c][l];
    }
}

// One slave, by the size of its stencil.
template <bool viscous>
[[gnu::always_inline]] inline void evaluate_one(const Model& model, State& state, int s,
                                                double viscous_factor) {
    switch (model.stencil_offset[s + 1] - model.stencil_offset[s]) {
    case 6: // a bond inside a quad lattice
        evaluate_slave<6, viscous>(model, state, s, viscous_factor);
        break;
    case 4: // a bond on its boundary
        evaluate_slave<4, viscous>(model, state, s, viscous_factor);
        break;
    default:
        evaluate_slave<0, viscous>(model, state, s, viscous_factor);
    }
}

#if defined(__x86_64__)
// The slave loop for a machine with AVX2: the interior slaves lane_count at a time, then the
// few left over and the other slaves one at a time. Only here are lanes one register each;
// in the portable build's SSE2 they are two halves, and filling them lane by lane made the
// pass slower than one slave at a time.
template <bool viscous>
[[gnu::target("avx2")]] void slave_loop_in_lanes(const Model& model, State& state,
                                                 double viscous_factor) {
    const int* interior = model.interior_slaves.data();
    const int groups = static_cast<int>(model.interior_slaves.size()) / lane_count;
    const int tail = static_cast<int>(model.interior_slaves.size()) - groups * lane_count;
    const int others = static_cast<int>(model.other_slaves.size());
#pragma omp for schedule(static) nowait
    for (int g = 0; g < groups; ++g)
        evaluate_lanes<viscous>(model, state, interior + lane_count * g, viscous_factor);
#pragma omp for schedule(static)
    for (int k = 0; k < tail + others; ++k)
        evaluate_one<viscous>(model, state,
                              k < tail ? interior[groups * lane_count + k]
                                       : model.other_slaves[k - tail],
                              viscous_factor);
}
#endif

template <bool viscous>
void any_slave_loop(const Model& model, State& state, double viscous_factor) {
#if defined(__x86_64__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2 && model.bond_shear() && !model.director_hourglass) {
        slave_loop_in_lanes<viscous>(model, state, viscous_factor);
        return;
    }
#endif
#pragma omp for schedule(static)
    for (int s = 0; s < model.slaves; ++s)
        evaluate_one<viscous>(model, state, s, viscous_factor);
}

} // namespace

void slave_loop(const Model& model, State& state) {
    any_slave_loop<false>(model, state, 0.0);
}

void viscous_slave_loop(const Model& model, State& state, double viscous_factor) {
    any_slave_loop<true>(model, state, viscous_factor);
}

void gather_masters(const Model& model, State& state, int begin, int end, double kick_dt) {
    const bool small = model.rotations == Rotations::small;
    const bool hourglass = model.director_hourglass;
    for (int i = begin; i < end; ++i) {
        if (hourglass)
            gather_master<true>(model, state, i);
        else
            gather_master<false>(model, state, i);
        if (kick_dt > 0.0) kick_master(model, state, i, kick_dt, small);
    }
}

void slave_pass(const Model& model, State& state) {
#pragma omp parallel
    slave_loop(model, state);
}

void gather_pass(const Model& model, State& state, double kick_dt) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i)
        gather_masters(model, state, i, i + 1, kick_dt);
}

void kick_pass(const Model& model, State& state, double dt) {
    const bool small = model.rotations == Rotations::small;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i)
        kick_master(model, state, i, dt, small);
}

} // namespace hmps::kernel
