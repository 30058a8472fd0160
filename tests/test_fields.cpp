// Per-master fields: each against a state whose value is known in closed form.
#include "engine/fields.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("displacement fields of a uniform translation", "[fields]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i) {
        state.position[3 * i] += 0.03;
        state.position[3 * i + 2] += 0.04;
    }
    std::vector<double> field;
    master_field(model, state, Field::displacement, field);
    for (double v : field)
        CHECK(v == Approx(0.05));
    master_field(model, state, Field::vertical_displacement, field);
    for (double v : field)
        CHECK(v == Approx(0.04));
}

TEST_CASE("a uniaxial stretch gives its energy density and von Mises stress everywhere",
          "[fields]") {
    PlateSpec spec;
    spec.material = {1.0e6, 0.3, 1000.0};
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double stretch = 1.01; // Green strain e = (stretch^2 - 1)/2 along x, free of y
    for (int i = 0; i < model.masters; ++i)
        state.position[3 * i] *= stretch;
    compute_forces(model, state);
    const double e = 0.5 * (stretch * stretch - 1);
    // Plane stress with eps22 = 0 imposed: N11 = C e, N22 = C nu e; W = C e^2 / 2.
    const double c = model.membrane_stiffness;
    const double s11 = c * e / model.thickness, s22 = c * 0.3 * e / model.thickness;
    std::vector<double> field;
    master_field(model, state, Field::membrane_energy_density, field);
    for (double v : field)
        CHECK(v == Approx(0.5 * c * e * e).epsilon(1e-9));
    master_field(model, state, Field::von_mises, field);
    for (double v : field)
        CHECK(v == Approx(std::sqrt(s11 * s11 + s22 * s22 - s11 * s22)).epsilon(1e-9));
    master_field(model, state, Field::bending_energy_density, field);
    for (double v : field)
        CHECK(std::fabs(v) < 1e-12 * 0.5 * c * e * e);
}

TEST_CASE("director angle field of a uniform tilt", "[fields]") {
    PlateSpec spec;
    spec.rotations = Rotations::finite;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    const double angle = 0.2;
    for (int i = 0; i < model.masters; ++i) {
        state.director[3 * i] = std::sin(angle);
        state.director[3 * i + 2] = std::cos(angle);
    }
    std::vector<double> field;
    master_field(model, state, Field::director_angle, field);
    for (double v : field)
        CHECK(v == Approx(angle));
}

TEST_CASE("surface triangles cover the plate once", "[fields]") {
    PlateSpec spec;
    spec.size_x = 1.0, spec.size_y = 0.5;
    const Model model = plate_model(spec);
    REQUIRE(model.surface_triangles.size() == 3u * 2 * 8 * 4);
    double area = 0;
    for (std::size_t t = 0; t < model.surface_triangles.size(); t += 3) {
        const Eigen::Vector3d a(&model.reference_position[3 * model.surface_triangles[t]]);
        const Eigen::Vector3d b(&model.reference_position[3 * model.surface_triangles[t + 1]]);
        const Eigen::Vector3d c(&model.reference_position[3 * model.surface_triangles[t + 2]]);
        const Eigen::Vector3d n = (b - a).cross(c - a);
        CHECK(n.z() > 0); // counter-clockwise about the normal
        area += 0.5 * n.norm();
    }
    CHECK(area == Approx(0.5));
}
