// One slave's energy and its exact gradient with respect to its stencil masters, from any
// positions and directors and in any number type: the kernel's slave formulas (kernel.hpp)
// composed for one slave, with the gather done locally. The static solver differentiates it
// once more, in forward-mode dual numbers, for the exact tangent stiffness.
#pragma once

#include "kernel.hpp"

namespace hmps {

// Energy of slave s (membrane + shear + bending, + director hourglass when on) and its
// exact gradient with respect to the positions and directors of its stencil masters, in
// stencil-entry order (model.stencil_offset[s] .. stencil_offset[s+1]-1). r, d: 3 values
// per entry (the masters' state positions and directors; periodic shifts are added
// inside). dr, dd: 3 per entry, overwritten. T: double or any forward-mode dual number
// type with +, -, *, / against T and double, and a take_sqrt(T&) overload found by ADL
// or in namespace hmps::kernel. The kernel's forces are -(sum over slaves) of dr, dd.
template <class T>
T slave_energy_gradient(const Model& model, int s, const T* r, const T* d, T* dr, T* dd) {
    using namespace kernel;
    const int begin = model.stencil_offset[s], end = model.stencil_offset[s + 1];
    const BasicSlaveGradients<T> q = stencil_gradients<0, T>(
        model, s, [&](int e) { return &r[3 * (e - begin)]; },
        [&](int e) { return &d[3 * (e - begin)]; });
    T ds[3], length;
    normalize_director_sum(q, model.bond_shear(), ds, length);
    const double* metric0 = &model.metric0[3 * s];
    const double* shear0 = &model.shear0[2 * s];
    const double* curvature0 = &model.curvature0[3 * s];
    const T reference_values[8] = {T(metric0[0]),    T(metric0[1]),   T(metric0[2]),
                                   T(shear0[0]),     T(shear0[1]),    T(curvature0[0]),
                                   T(curvature0[1]), T(curvature0[2])};
    const int chord_begin = model.chord_offset[s];
    T chord_coefficient[max_transverse_chords], chord_reference[max_transverse_chords],
        chord_curvature_reference[max_transverse_chords];
    for (int c = 0; c < q.transverse_chords; ++c) {
        chord_coefficient[c] = T(model.chord_coefficient[chord_begin + c]);
        chord_reference[c] = T(model.chord_reference[chord_begin + c]);
        chord_curvature_reference[c] = T(model.chord_curvature_reference[chord_begin + c]);
    }
    const T chord_tie[2] = {T(model.chord_tie[2 * s]), T(model.chord_tie[2 * s + 1])};
    const BasicSlaveReference<T> reference{
        reference_values,          reference_values + 3,
        reference_values + 5,      T(model.bond_inverse_length[s]),
        chord_coefficient,         chord_reference,
        chord_curvature_reference, chord_tie};
    const BasicSlaveMeasures<T> m = measures(q, ds, reference, model.bond_shear());
    const BasicResultants<T> resultants = elastic_resultants(model, m, model.shear_weight[s]);
    const double area = model.slave_area[s];
    T energy[3], w[slave_work_size];
    work_densities(resultants, m, 0.5 * area, energy);
    write_slave_work(area, gradient_resultants(resultants, q, reference), q, ds, length,
                     model.bond_inverse_length[s], model.bond_shear(), w);
    write_chord_resultants(area, resultants, q, w);
    const int entries = end - begin;
    for (int k = 0; k < 3 * entries; ++k)
        dd[k] = T{};
    if (model.director_hourglass)
        add_director_hourglass(
            model, q, [&](int e) { return &d[3 * (e - begin)]; }, s, energy[1], w, dd, begin);
    for (int e = begin; e < end; ++e) {
        const int place = e - begin;
        const double b1 = model.stencil_weight[2 * e], b2 = model.stencil_weight[2 * e + 1];
        const double chord = model.entry_shear[2 * e], director = model.entry_shear[2 * e + 1];
        for (int c = 0; c < 3; ++c) {
            dr[3 * place + c] = b1 * w[c] + b2 * w[3 + c] + chord * w[15 + c];
            dd[3 * place + c] += b1 * w[6 + c] + b2 * w[9 + c] + director * w[12 + c];
        }
    }
    for (int c = 0; c < q.transverse_chords; ++c) {
        const int chord = chord_begin + c;
        const int end_place = model.chord_entry[2 * chord] - begin;
        const int other_place = model.chord_entry[2 * chord + 1] - begin;
        const T& beta = chord_coefficient[c];
        const T pull = beta * w[chord_resultants_at], bend = beta * w[chord_resultants_at + 1];
        for (int k = 0; k < 3; ++k) {
            const T along = pull * q.transverse[c][k] + bend * q.transverse_turn[c][k];
            const T turn = bend * q.transverse[c][k];
            dr[3 * other_place + k] += along;
            dr[3 * end_place + k] -= along;
            dd[3 * other_place + k] += turn;
            dd[3 * end_place + k] -= turn;
        }
    }
    return energy[0] + energy[1] + energy[2];
}

} // namespace hmps
