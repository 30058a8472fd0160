// The slave pass: where the machine has AVX2, interior slaves go four at a time in SIMD
// lanes; each must come out bit for bit as the slave formulas give it one slave at a time.
#include "physics_support.hpp"

#include "engine/curved_geometry.hpp"
#include "engine/kernel.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace hmps;
using namespace hmps::test;

namespace {

// Energies (3) and work of slave s from the one-slave formulas.
void one_slave(const Model& model, const State& state, int s, double energy[3],
               double work[kernel::slave_work_size]) {
    const kernel::SlaveGradients q = kernel::gradients(model, state.position, state.director, s);
    double ds[3];
    const double length = kernel::slave_director(model, q, ds);
    const kernel::BasicSlaveReference<double> reference = kernel::slave_reference(model, s);
    const kernel::SlaveMeasures m = kernel::measures(q, ds, reference, model.bond_shear());
    const kernel::Resultants r = kernel::elastic_resultants(model, m, model.shear_weight[s]);
    kernel::work_densities(r, m, 0.5 * model.slave_area[s], energy);
    kernel::write_slave_work(model.slave_area[s], kernel::gradient_resultants(r, q, reference), q,
                             ds, length, model.bond_inverse_length[s], model.bond_shear(), work);
    kernel::write_chord_resultants(model.slave_area[s], r, q, work);
}

Model cylinder_model() {
    const ShellGeometry geometry = make_cylinder({1.0, 1.0, 1.5, 0.1});
    ModelSettings settings;
    settings.thickness = 0.02;
    settings.material = {2.0e9, 0.3, 1000.0};
    settings.rotations = Rotations::finite;
    return build_model(geometry, settings);
}

} // namespace

TEST_CASE("the slave pass gives every slave the bits of the one-slave formulas (lanes or not)",
          "[kernel]") {
    PlateSpec periodic;
    periodic.periodic = true;
    PlateSpec clamped;
    clamped.size_x = 2.0;
    clamped.clamp_x_min = true;
    clamped.rotations = Rotations::finite;
    const Model models[] = {plate_model(PlateSpec{}), plate_model(periodic), plate_model(clamped),
                            cylinder_model()};
    for (const Model& model : models) {
        State state = perturbed_state(model, 11);
        kernel::slave_pass(model, state);
        int interior = 0, differing = 0, chords = 0;
        for (int s = 0; s < model.slaves; ++s) {
            interior += model.stencil_offset[s + 1] - model.stencil_offset[s] == 6;
            double energy[3], work[kernel::slave_work_size];
            one_slave(model, state, s, energy, work);
            chords += model.chord_offset[s + 1] - model.chord_offset[s];
            differing +=
                std::memcmp(energy, &state.slave_energy[3 * s], sizeof energy) != 0 ||
                std::memcmp(work, &state.slave_work[kernel::slave_work_size * s], sizeof work) != 0;
        }
        INFO("slaves " << model.slaves << ", interior " << interior << ", chords " << chords);
        CHECK(interior > model.slaves / 2); // most blocks of four go through the lanes
        CHECK(chords > 2 * model.slaves);   // most slaves tie their across-bond strains
        CHECK(differing == 0);
    }
}

TEST_CASE("a cylinder bent to another radius without stretching a chord stores no membrane "
          "energy with the chord strains across the bonds",
          "[kernel][locking]") {
    // The masters of a cylindrical panel (R = 1) moved onto a circle of radius 0.8 with every
    // circumferential chord keeping its length, the axial ones unchanged: a discrete bending
    // without stretching. The chords' strains across the bonds see none of it; the stencil's
    // gradient across a bond, the mean of two chords that now turn against each other, sees a
    // compression that costs membrane energy (membrane locking, docs/formulation.md §4).
    const ShellGeometry geometry = make_cylinder({1.0, 1.0, 1.5, 0.1});
    ModelSettings settings;
    settings.thickness = 0.02;
    settings.material = {2.0e9, 0.3, 1000.0};
    settings.rotations = Rotations::finite;
    const Model chords = build_model(geometry, settings);
    settings.across_bond = AcrossBond::stencil;
    const Model stencil = build_model(geometry, settings);
    const auto bent = [](const Model& model) {
        const double radius = 0.8, cell = 1.5 / std::round(1.5 / 0.1);
        const double bent_cell = 2 * std::asin(std::sin(cell / 2) / radius);
        State state = make_rest_state(model);
        for (int i = 0; i < model.masters; ++i) {
            const double* X = &model.reference_position[3 * i];
            const double phi = std::atan2(X[1], X[2]) * bent_cell / cell;
            const double position[3] = {X[0], radius * std::sin(phi), radius * std::cos(phi)};
            const double director[3] = {0.0, std::sin(phi), std::cos(phi)};
            for (int k = 0; k < 3; ++k) {
                state.position[3 * i + k] = position[k];
                state.director[3 * i + k] = director[k];
            }
        }
        finish_state_edit(model, state);
        return energies(model, state);
    };
    const Energies with_chords = bent(chords), with_stencil = bent(stencil);
    INFO("membrane / bending: chords " << with_chords.membrane / with_chords.bending << ", stencil "
                                       << with_stencil.membrane / with_stencil.bending);
    CHECK(with_chords.bending == Approx(with_stencil.bending).epsilon(0.05));
    CHECK(with_chords.membrane < 1e-9 * with_chords.bending);
    CHECK(with_stencil.membrane > 0.01 * with_stencil.bending);
}
