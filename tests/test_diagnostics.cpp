// Diagnostics: energies, momenta, rotation extent and the health check.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("kinetic energies count translation and rotation", "[diagnostics]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        PlateSpec spec;
        spec.rotations = rotations;
        const Model model = plate_model(spec);
        State state = make_rest_state(model);
        const double omega[3] = {0.0, 0.0, 2.0}, center[3] = {0, 0, 0};
        set_rigid_spin(model, state, omega, center);
        double inertia = 0;
        for (int i = 0; i < model.masters; ++i) {
            const double* x = &model.reference_position[3 * i];
            inertia += model.mass[i] * (x[0] * x[0] + x[1] * x[1]);
        }
        const Energies e = energies(model, state);
        CHECK(e.kinetic_translational == Approx(0.5 * inertia * 4.0));
        // A spin about the normal does not turn the directors.
        CHECK(e.kinetic_rotational == Approx(0.0).margin(1e-15));
        CHECK(momenta(model, state).angular[2] == Approx(inertia * 2.0));
    }
}

TEST_CASE("the rotation extent and the health check find the offending master", "[diagnostics]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    CHECK(check_health(model, state).trouble == Trouble::none);
    state.theta[2 * 17] = 0.35; // past the default bound of 0.3 rad
    finish_state_edit(model, state);
    const RotationExtent extent = max_rotation(model, state);
    CHECK(extent.master == 17);
    CHECK(extent.value == Approx(0.35));
    const Health bound = check_health(model, state);
    CHECK(bound.trouble == Trouble::rotation_bound);
    CHECK(bound.master == 17);
    state.velocity[3 * 23 + 1] = std::numeric_limits<double>::quiet_NaN();
    const Health nan = check_health(model, state);
    CHECK(nan.trouble == Trouble::not_finite);
    CHECK(nan.master == 23);
}

TEST_CASE("finite-model rotation extent is the angle between d and D", "[diagnostics]") {
    PlateSpec spec;
    spec.rotations = Rotations::finite;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double axis[3] = {0, 1, 0}, center[3] = {0, 0, 0};
    set_rigid_rotation(model, state, axis, 2.0, center);
    CHECK(max_rotation(model, state).value == Approx(2.0));
    CHECK(check_health(model, state).trouble == Trouble::none); // no bound for finite rotations
}

TEST_CASE("probe displacement and nearest master", "[diagnostics]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double point[3] = {0.51, 0.26, 0.0};
    const int i = nearest_master(model, point);
    CHECK(model.reference_position[3 * i] == Approx(0.5));
    CHECK(model.reference_position[3 * i + 1] == Approx(0.25));
    state.position[3 * i + 2] += 0.01;
    double u[3];
    displacement(model, state, i, u);
    CHECK(u[2] == Approx(0.01));
    CHECK(u[0] == 0.0);
}
