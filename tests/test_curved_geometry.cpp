// Cylinders and spherical caps: on their surfaces, strain-free at rest, 6 zero modes free.
#include "engine/curved_geometry.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace hmps;
using namespace hmps::test;

namespace {

constexpr double pi = std::numbers::pi;

Model curved_model(const ShellGeometry& geometry, Rotations rotations = Rotations::small) {
    ModelSettings settings;
    settings.thickness = 0.02;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.rotations = rotations;
    return build_model(geometry, settings);
}

int zero_mode_count(const Model& model) {
    const ZeroModes modes = zero_modes(model);
    CHECK(modes.next > 1e-8); // and nothing soft just above them
    return modes.count;
}

} // namespace

TEST_CASE("cylinder masters lie on the cylinder with outward normals", "[geometry][curved]") {
    const ShellGeometry g = make_cylinder({2.0, 3.0, 1.0, 0.25});
    for (int i = 0; i < g.masters(); ++i) {
        const double* x = &g.position[3 * i];
        const double* n = &g.normal[3 * i];
        CHECK(std::hypot(x[1], x[2]) == Approx(2.0));
        CHECK(n[1] * 2.0 == Approx(x[1]).margin(1e-12));
        CHECK(n[2] * 2.0 == Approx(x[2]).margin(1e-12));
        CHECK(std::fabs(std::atan2(x[1], x[2])) <= 0.5 + 1e-12);
    }
    const Model model = curved_model(g);
    // Flat facets under-estimate the arc area by ~ (d phi)^2 / 24.
    CHECK(model.total_area() == Approx(2.0 * 1.0 * 3.0).epsilon(1e-3));
}

TEST_CASE("a full cylinder wraps around without a seam", "[geometry][curved]") {
    const ShellGeometry g = make_cylinder({0.5, 1.0, 2 * pi, 0.125});
    const RectangleLattice lattice = rectangle_lattice({1.0, 0.5 * 2 * pi, 0.125});
    CHECK(g.masters() == (lattice.cells_x + 1) * lattice.cells_y);
    const Model model = curved_model(g);
    for (int s = 0; s < model.slaves; ++s) // no free edge along the circumference: 6 or 4 (ends)
        CHECK(model.stencil_offset[s + 1] - model.stencil_offset[s] >= 4);
}

TEST_CASE("curved shells are strain-free and stay at rest", "[geometry][curved]") {
    const ShellGeometry shapes[] = {make_cylinder({1.0, 1.0, 1.2, 0.125}),
                                    make_sphere_cap({1.0, 18 * pi / 180, pi / 2, 2 * pi, 0.2}),
                                    make_sphere_cap({1.0, 0.0, 1.0, 2 * pi, 0.15})};
    for (const ShellGeometry& g : shapes)
        for (Rotations rotations : {Rotations::small, Rotations::finite}) {
            const Model model = curved_model(g, rotations);
            State state = make_rest_state(model);
            const double dt = 0.9 * stable_time_step(model);
            for (int n = 0; n < 200; ++n)
                step(model, state, dt);
            double moved = 0;
            for (int i = 0; i < 3 * model.masters; ++i)
                moved = std::max(moved, std::fabs(state.position[i] - model.reference_position[i]));
            CHECK(moved < 1e-14);
            CHECK(energies(model, state).total() < 1e-20);
        }
}

TEST_CASE("free curved shells have exactly the 6 rigid zero modes",
          "[geometry][curved][zero-modes]") {
    CHECK(zero_mode_count(curved_model(make_cylinder({1.0, 1.0, 1.2, 0.125}))) == 6);
    CHECK(zero_mode_count(curved_model(make_cylinder({0.5, 1.0, 2 * pi, 0.125}))) == 6);
    CHECK(zero_mode_count(
              curved_model(make_sphere_cap({1.0, 18 * pi / 180, pi / 2, 2 * pi, 0.2}))) == 6);
    CHECK(zero_mode_count(curved_model(make_sphere_cap({1.0, 0.0, 1.0, 2 * pi, 0.15}))) == 6);
}

TEST_CASE("a hemisphere spun by more than 180 degrees about a tilted axis stays rigid",
          "[geometry][curved][conservation]") {
    // Stiff enough that the centrifugal strain rho w^2 R^2 / E is 1e-5: the body moves
    // rigidly up to the small elastic response to it (it precesses, as a free top spun off its
    // symmetry axis does), and angular momentum is exact up to round-off.
    ModelSettings settings;
    settings.thickness = 0.05;
    settings.material = {1.0e8, 0.3, 1000.0};
    settings.rotations = Rotations::finite;
    settings.rotary_inertia_scaling = true; // h < spacing, as scenes do automatically
    const Model model =
        build_model(make_sphere_cap({1.0, 18 * pi / 180, pi / 2, 2 * pi, 0.35}), settings);
    State state = make_rest_state(model);
    const double rate = 1.0; // rad/s
    const double omega[3] = {rate / std::sqrt(6.0), rate / std::sqrt(6.0),
                             2 * rate / std::sqrt(6.0)};
    const double center[3] = {0, 0, 0};
    set_rigid_spin(model, state, omega, center);
    const Momenta before = momenta(model, state);
    const double kinetic = energies(model, state).kinetic();
    const double dt = 0.9 * stable_time_step(model);
    double peak_strain = 0;
    while (state.time * rate < 1.1 * pi) {
        step(model, state, dt);
        peak_strain = std::max(peak_strain, energies(model, state).strain());
    }
    const double centrifugal = 1000.0 * rate * rate / 1.0e8;
    CHECK(peak_strain < 20 * centrifugal * kinetic);
    const Momenta after = momenta(model, state);
    const double scale =
        std::sqrt(before.angular[0] * before.angular[0] + before.angular[1] * before.angular[1] +
                  before.angular[2] * before.angular[2]);
    const double change[3] = {after.angular[0] - before.angular[0],
                              after.angular[1] - before.angular[1],
                              after.angular[2] - before.angular[2]};
    CHECK(std::sqrt(change[0] * change[0] + change[1] * change[1] + change[2] * change[2]) <
          1e-12 * scale);
    // Rigid: every distance between masters, and every angle between directors, as at rest.
    double stretch = 0, turn = 0;
    for (int i = 0; i < model.masters; ++i)
        for (int j = 0; j < i; ++j) {
            const auto distance = [&](const std::vector<double>& x) {
                return std::hypot(x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1],
                                  x[3 * i + 2] - x[3 * j + 2]);
            };
            const auto cosine = [&](const std::vector<double>& d) {
                return d[3 * i] * d[3 * j] + d[3 * i + 1] * d[3 * j + 1] +
                       d[3 * i + 2] * d[3 * j + 2];
            };
            stretch = std::max(
                stretch, std::fabs(distance(state.position) - distance(model.reference_position)));
            turn = std::max(turn,
                            std::fabs(cosine(state.director) - cosine(model.reference_director)));
        }
    // The open rim yields to the centrifugal load by bending, which is softer than the
    // membrane stretch rho w^2 R^3 / E = 1e-5 m; both stay below 0.2 % of the radius (measured
    // 0.13 %: bending without stretching is free of membrane locking, docs/formulation.md §4).
    CHECK(stretch < 2e-3); // m, on a radius of 1 m
    CHECK(turn < 2e-3);
}

TEST_CASE("a quarter hemisphere with a hole spans its angles", "[geometry][curved]") {
    const ShellGeometry g = make_sphere_cap({10.0, 18 * pi / 180, pi / 2, pi / 2, 1.0});
    double lowest_polar = pi, highest_polar = 0, widest_azimuth = 0;
    for (int i = 0; i < g.masters(); ++i) {
        const double* x = &g.position[3 * i];
        CHECK(std::hypot(x[0], x[1], x[2]) == Approx(10.0));
        const double polar = std::acos(x[2] / 10.0);
        lowest_polar = std::min(lowest_polar, polar);
        highest_polar = std::max(highest_polar, polar);
        widest_azimuth = std::max(widest_azimuth, std::atan2(x[1], x[0]));
        CHECK(std::atan2(x[1], x[0]) >= -1e-12);
    }
    CHECK(lowest_polar == Approx(18 * pi / 180));
    CHECK(highest_polar == Approx(pi / 2));
    CHECK(widest_azimuth == Approx(pi / 2));
}

TEST_CASE("invalid curved shells are rejected", "[geometry][curved]") {
    CHECK_THROWS_AS(make_cylinder({-1.0, 1.0, 1.0, 0.1}), std::invalid_argument);
    CHECK_THROWS_AS(make_cylinder({1.0, 1.0, 7.0, 0.1}), std::invalid_argument);
    CHECK_THROWS_AS(make_sphere_cap({1.0, 0.5, 0.4, pi, 0.1}), std::invalid_argument);
    CHECK_THROWS_AS(make_sphere_cap({1.0, 0.0, 1.0, pi, 0.1}), std::invalid_argument);
}
