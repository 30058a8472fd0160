// Initial conditions: each gives the motion it names.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include "engine/curved_geometry.hpp"
#include "engine/mesh_geometry.hpp"

#include <algorithm>
#include <cmath>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("a uniform velocity carries momentum M v and no strain", "[initial]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double v[3] = {0.1, -0.2, 0.3};
    set_uniform_velocity(model, state, v);
    const Momenta p = momenta(model, state);
    for (int k = 0; k < 3; ++k)
        CHECK(p.linear[k] == Approx(model.total_mass() * v[k]));
    CHECK(energies(model, state).kinetic_translational == Approx(0.5 * model.total_mass() * 0.14));
}

TEST_CASE("a rigid spin turns the directors with the plate (finite model)", "[initial]") {
    PlateSpec spec;
    spec.rotations = Rotations::finite;
    spec.size_x = 0.75, spec.size_y = 0.5, spec.thickness = 0.2; // h > dx: membrane step
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    // About a principal axis through the centroid (an off-axis spin would precess).
    const double omega[3] = {1.5, 0.0, 0.0}, center[3] = {0.375, 0.25, 0.0};
    set_rigid_spin(model, state, omega, center);
    const double dt = 0.5 * stable_time_step(model);
    const int steps = 500;
    const double rate = 1.5, angle = rate * dt * steps;
    REQUIRE(angle > 0.5);
    for (int n = 0; n < steps; ++n)
        step(model, state, dt);
    // Centrifugal strain is O(rho omega^2 L^2 / E) ~ 1e-3: directors stay within that of
    // the rigidly rotated normal.
    const double axis[3] = {omega[0] / rate, omega[1] / rate, omega[2] / rate};
    double worst = 0;
    for (int i = 0; i < model.masters; ++i) {
        double expected[3] = {0, 0, 1};
        const double c = std::cos(angle), s = std::sin(angle);
        const double along = axis[2] * (1 - c);
        const double turned[3] = {axis[1] * s + axis[0] * along, -axis[0] * s + axis[1] * along,
                                  c + axis[2] * along};
        for (int k = 0; k < 3; ++k)
            expected[k] = turned[k];
        const double dot = expected[0] * state.director[3 * i] +
                           expected[1] * state.director[3 * i + 1] +
                           expected[2] * state.director[3 * i + 2];
        worst = std::max(worst, std::acos(std::min(1.0, dot)));
    }
    CHECK(worst < 0.01);
}

TEST_CASE("a rigid spin of the small model sets theta rates to omega x D", "[initial]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double omega[3] = {0.5, 0.25, 0.0}, center[3] = {0, 0, 0};
    set_rigid_spin(model, state, omega, center);
    // omega x z = (omega_y, -omega_x, 0) in the x-y tangent frame.
    CHECK(state.theta_rate[0] == Approx(0.25));
    CHECK(state.theta_rate[1] == Approx(-0.5));
}

TEST_CASE("the cantilever mode gives the tip the amplitude and the clamp nothing", "[initial]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 10.0, spec.spacing = 1.0, spec.thickness = 2.0;
    spec.clamp_x_min = true;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    set_cantilever_mode(model, state, 0.0, 10.0, 0.01);
    const double tip[3] = {10, 5, 0}, middle[3] = {5, 5, 0};
    CHECK(state.velocity[3 * nearest_master(model, tip) + 2] == Approx(0.01));
    // f(L/2)/f(L) of the first Euler-Bernoulli mode is 0.339523.
    CHECK(state.velocity[3 * nearest_master(model, middle) + 2] ==
          Approx(0.01 * 0.339523).epsilon(1e-5));
    for (int i : std::vector<int>{0, 11, 22})
        CHECK(state.velocity[3 * i + 2] == 0.0);
}

TEST_CASE("a random perturbation is reproducible from its seed", "[initial]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    RandomPerturbation p;
    p.displacement = 1e-3, p.velocity = 0.1;
    const auto perturbed = [&](std::uint64_t seed) {
        State s = make_rest_state(model);
        p.seed = seed;
        add_random_perturbation(model, s, p);
        return s;
    };
    const State a = perturbed(5), b = perturbed(5), c = perturbed(6);
    CHECK(a.position == b.position);
    CHECK(a.velocity == b.velocity);
    CHECK(a.position != c.position);
    for (int i = 0; i < 3 * model.masters; ++i)
        CHECK(std::fabs(a.position[i] - model.reference_position[i]) <= 1e-3);
}

TEST_CASE("a rigid rotation moves positions and directors by the rotation", "[initial]") {
    PlateSpec spec;
    spec.rotations = Rotations::finite;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double axis[3] = {1, 0, 0}, center[3] = {0, 0, 0};
    set_rigid_rotation(model, state, axis, M_PI / 2, center);
    const double corner[3] = {1, 1, 0};
    const int i = nearest_master(model, corner);
    CHECK(state.position[3 * i + 1] == Approx(0.0).margin(1e-15));
    CHECK(state.position[3 * i + 2] == Approx(1.0));
    CHECK(state.director[3 * i + 1] == Approx(-1.0));
}

TEST_CASE("the checkerboard alternates across every face edge and carries no net momentum",
          "[initial][checkerboard]") {
    const ShellGeometry plate = make_rectangle({1.0, 0.75, 0.125}); // 9 x 7 masters
    const std::vector<int> signs = checkerboard_signs(plate);
    REQUIRE(static_cast<int>(signs.size()) == plate.masters());
    for (int i = 0; i < plate.masters(); ++i) {
        // Lattice index from the reference position: the sign is (-1)^(ix + iy).
        const long ix = std::lround(plate.position[3 * i] / 0.125);
        const long iy = std::lround(plate.position[3 * i + 1] / 0.125);
        CHECK(signs[i] == ((ix + iy) % 2 == 0 ? 1 : -1));
    }
    ModelSettings settings;
    settings.thickness = 0.05;
    settings.material = {1.0e6, 0.3, 1000.0};
    const Model model = build_model(plate, settings);
    State state = make_rest_state(model);
    const double velocity[3] = {0.0, 0.0, 0.02};
    set_checkerboard_velocity(model, state, signs, velocity);
    for (int i = 0; i < model.masters; ++i)
        CHECK(state.velocity[3 * i + 2] == signs[i] * 0.02);
    // Tributary masses weigh edge masters 1/2 and corners 1/4: along an odd row of masters
    // the colours balance, 1/2 - 1 + 1 ... - 1 + 1/2 = 0, so the pattern has no momentum.
    const Momenta p = momenta(model, state);
    CHECK(std::fabs(p.linear[2]) <= 1e-12 * 0.02 * model.total_mass());
    CHECK(energies(model, state).strain() == 0.0);
}

TEST_CASE("a checkerboard on a closed ring needs an even number of cells around it",
          "[initial][checkerboard][errors]") {
    CylinderSpec even{1.0, 1.0, 2 * 3.141592653589793, 2 * 3.141592653589793 / 12};
    const ShellGeometry twelve = make_cylinder(even);
    CHECK_NOTHROW(checkerboard_signs(twelve));
    CylinderSpec odd = even;
    odd.spacing = 2 * 3.141592653589793 / 11;
    CHECK_THROWS_WITH(checkerboard_signs(make_cylinder(odd)),
                      Catch::Matchers::Contains("even number of cells"));
    const ShellGeometry triangle = make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    CHECK_THROWS_WITH(checkerboard_signs(triangle), Catch::Matchers::Contains("checkerboard"));
    const Model model = plate_model(PlateSpec{});
    State state = make_rest_state(model);
    const double velocity[3] = {0, 0, 1};
    CHECK_THROWS_AS(set_checkerboard_velocity(model, state, {1, -1}, velocity),
                    std::invalid_argument);
}
