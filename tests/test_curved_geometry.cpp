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
