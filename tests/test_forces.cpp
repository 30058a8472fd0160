// Forces are the exact gradient of U; the stencil has only the physical zero modes; the
// membrane strain passes the patch test; U is objective (docs/formulation.md §2-4).
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

namespace {

double strain_energy(const Model& model, State& state) {
    compute_forces(model, state);
    return energies(model, state).strain();
}

// Largest |exact - central difference| over all coordinates, relative to the largest force.
struct GradientError {
    double position = 0, director = 0;
};

GradientError gradient_error(const Model& model, const State& state) {
    State exact = state;
    compute_forces(model, exact);
    double largest_f = 0, largest_g = 0, error_f = 0, error_g = 0;
    for (int i = 0; i < 3 * model.masters; ++i) {
        const double h = 1e-6 * model.spacing;
        State plus = state, minus = state;
        plus.position[i] += h;
        minus.position[i] -= h;
        const double f = -(strain_energy(model, plus) - strain_energy(model, minus)) / (2 * h);
        error_f = std::max(error_f, std::fabs(f - exact.force[i]));
        largest_f = std::max(largest_f, std::fabs(f));
        State dplus = state, dminus = state;
        dplus.director[i] += 1e-6;
        dminus.director[i] -= 1e-6;
        const double g = -(strain_energy(model, dplus) - strain_energy(model, dminus)) / 2e-6;
        error_g = std::max(error_g, std::fabs(g - exact.director_force[i]));
        largest_g = std::max(largest_g, std::fabs(g));
    }
    return {error_f / largest_f, error_g / largest_g};
}

} // namespace

TEST_CASE("forces and director forces are the exact gradients of U", "[forces]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        PlateSpec spec;
        spec.size_x = 0.5, spec.size_y = 0.375, spec.rotations = rotations;
        spec.clamp_x_min = true; // truncated stencils and a fixed edge in the same check
        const Model model = plate_model(spec);
        for (std::uint64_t seed : {1u, 2u, 3u}) {
            const GradientError e = gradient_error(model, perturbed_state(model, seed));
            INFO("rotations " << (rotations == Rotations::small ? "small" : "finite") << " seed "
                              << seed);
            CHECK(e.position < 1e-6);
            CHECK(e.director < 1e-6);
        }
    }
}

TEST_CASE("small-model generalised force is the theta gradient of U", "[forces]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 0.375;
    const Model model = plate_model(spec);
    State state = perturbed_state(model, 7);
    const Eigen::VectorXd q = generalised_force(model, state);
    double error = 0, largest = 0;
    for (int a = 3 * model.masters; a < 5 * model.masters; ++a) {
        State plus = state, minus = state;
        perturb_coordinate(model, plus, a, 1e-6);
        perturb_coordinate(model, minus, a, -1e-6);
        const double fd = -(strain_energy(model, plus) - strain_energy(model, minus)) / 2e-6;
        error = std::max(error, std::fabs(fd - q[a]));
        largest = std::max(largest, std::fabs(fd));
    }
    CHECK(error / largest < 1e-6);
}

TEST_CASE("a free 8x8 plate has exactly the 6 rigid zero modes", "[forces][zero-modes]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 7 * 0.125; // 8 x 8 masters
    const Model model = plate_model(spec);
    REQUIRE(model.masters == 64);
    const ZeroModes modes = zero_modes(model);
    CHECK(modes.count == 6);
    // The first elastic mode is far above round-off: no soft spurious modes either.
    CHECK(modes.next > 1e-6);
}

TEST_CASE("a periodic 8x8 patch has exactly the 3 translational zero modes",
          "[forces][zero-modes]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 8 * 0.125;
    spec.periodic = true;
    const Model model = plate_model(spec);
    REQUIRE(model.masters == 64);
    const ZeroModes modes = zero_modes(model);
    CHECK(modes.count == 3);
    CHECK(modes.next > 1e-6);
}

TEST_CASE("an affine deformation gives the exact uniform membrane strain at every slave",
          "[forces][patch]") {
    PlateSpec spec;
    spec.size_x = 1.0, spec.size_y = 0.75;
    const Model model = plate_model(spec);
    // r = F X + c with stretch, shear and an out-of-plane tilt.
    const Eigen::Matrix3d F =
        (Eigen::Matrix3d() << 1.10, 0.20, 0.0, -0.05, 0.95, 0.0, 0.30, 0.10, 1.0).finished();
    const Eigen::Vector3d c(0.3, -0.2, 0.1);
    State state = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i) {
        const Eigen::Vector3d x = F * Eigen::Vector3d(&model.reference_position[3 * i]) + c;
        for (int k = 0; k < 3; ++k)
            state.position[3 * i + k] = x[k];
    }
    compute_forces(model, state);
    Eigen::Matrix3d expected = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
    expected.row(2).setZero();
    expected.col(2).setZero(); // membrane strain lives in the reference plane
    double worst = 0;
    for (int s = 0; s < model.slaves; ++s) {
        double strain[9];
        slave_membrane_strain(model, state, s, strain);
        worst = std::max(
            worst, (Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(strain) - expected)
                       .cwiseAbs()
                       .maxCoeff());
    }
    CHECK(worst < 1e-12);
}

TEST_CASE("a rigid rotation by a large angle leaves U unchanged (finite model)",
          "[forces][objectivity]") {
    PlateSpec spec;
    spec.size_x = 0.75, spec.size_y = 0.5, spec.rotations = Rotations::finite;
    const Model model = plate_model(spec);
    const double axis[3] = {0.3, -0.7, 0.65}, center[3] = {0.2, 0.1, -0.3};

    State rest = make_rest_state(model);
    set_rigid_rotation(model, rest, axis, 2.6, center);
    // Strains are O(1e-16) after rotation; compare with the energy of a 1e-6 strain.
    const double tiny_strain_energy = 0.5 * model.membrane_stiffness * model.total_area() * 1e-12;
    CHECK(energies(model, rest).strain() < 1e-8 * tiny_strain_energy);
    for (double f : rest.force)
        CHECK(std::fabs(f) < 1e-6);

    State deformed = perturbed_state(model, 11);
    const double before = energies(model, deformed).strain();
    set_rigid_rotation(model, deformed, axis, 2.6, center);
    CHECK(energies(model, deformed).strain() == Approx(before).epsilon(1e-10));
}

namespace {

// A thin plate (h < dx, where scenes turn the director hourglass control on).
PlateSpec thin_plate(bool hourglass, Rotations rotations = Rotations::finite) {
    PlateSpec spec;
    spec.size_x = 0.5, spec.size_y = 0.375, spec.thickness = 0.01, spec.rotations = rotations;
    spec.director_hourglass = hourglass;
    return spec;
}

// The director checkerboard d = cos(phi) D + (-1)^(i+j) sin(phi) x on a flat plate at rest.
State checkerboard_state(const Model& model, double phi) {
    State state = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i) {
        const double* X = &model.reference_position[3 * i];
        const long long parity =
            std::llround(X[0] / model.spacing) + std::llround(X[1] / model.spacing);
        const double sign = parity % 2 == 0 ? 1.0 : -1.0;
        state.director[3 * i] = sign * std::sin(phi);
        state.director[3 * i + 1] = 0.0;
        state.director[3 * i + 2] = std::cos(phi);
    }
    compute_forces(model, state);
    return state;
}

} // namespace

TEST_CASE("with director hourglass control forces are still the exact gradients of U",
          "[forces][hourglass]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        PlateSpec spec = thin_plate(true, rotations);
        spec.clamp_x_min = true;
        const Model model = plate_model(spec);
        for (std::uint64_t seed : {1u, 2u}) {
            const GradientError e = gradient_error(model, perturbed_state(model, seed));
            INFO("rotations " << (rotations == Rotations::small ? "small" : "finite") << " seed "
                              << seed);
            CHECK(e.position < 1e-6);
            CHECK(e.director < 1e-6);
        }
    }
}

TEST_CASE("the director checkerboard costs shear energy only with hourglass control",
          "[forces][hourglass]") {
    // Every bond-midpoint stencil sums the checkerboard to cos(phi) D: without the control it
    // has no shear strain anywhere and only bending, ~h^3, resists it. With it, it costs shear
    // energy of the order of a Reissner-Mindlin shell's for a tilt phi, k_s G h sin(phi)^2 / 2
    // per area, times the control's h^2 / (h^2 + L^2) (the share of the pattern that is linear
    // over a stencil stays with bending).
    const double phi = 0.2;
    const Model bare = plate_model(thin_plate(false));
    const Model controlled = plate_model(thin_plate(true));
    const double shear_tilt_energy =
        0.5 * bare.shear_stiffness * std::sin(phi) * std::sin(phi) * bare.total_area();
    const double h_over_length = bare.thickness / bare.spacing;
    const double tilt_energy =
        shear_tilt_energy * h_over_length * h_over_length / (h_over_length * h_over_length + 1.0);
    const Energies without = energies(bare, checkerboard_state(bare, phi));
    const Energies with = energies(controlled, checkerboard_state(controlled, phi));
    CHECK(without.shear < 1e-12 * shear_tilt_energy);
    CHECK(without.bending < 0.01 * shear_tilt_energy); // measured 0.006
    CHECK(with.shear > 0.8 * tilt_energy);             // measured: 1.15
    CHECK(with.shear < 1.3 * tilt_energy);
    CHECK(with.bending == Approx(without.bending).epsilon(1e-12));
    CHECK(with.membrane == Approx(without.membrane).margin(1e-30));
}

TEST_CASE("hourglass control leaves rest, rigid motion and uniform bending alone",
          "[forces][hourglass][objectivity]") {
    const Model model = plate_model(thin_plate(true));
    const Model bare = plate_model(thin_plate(false));
    State rest = make_rest_state(model);
    CHECK(energies(model, rest).strain() == 0.0);
    for (double g : rest.director_force)
        CHECK(g == 0.0);

    const double axis[3] = {0.3, -0.7, 0.65}, center[3] = {0.2, 0.1, -0.3};
    State deformed = perturbed_state(model, 5);
    const double before = energies(model, deformed).strain();
    set_rigid_rotation(model, deformed, axis, 2.6, center);
    CHECK(energies(model, deformed).strain() == Approx(before).epsilon(1e-10));

    // Rolled onto a cylinder of radius R with directors on its normals: linear in X over
    // every stencil but for O((dx/R)^3), so the control adds next to nothing to the bending.
    const double R = 0.5;
    auto rolled = [&](const Model& m) {
        State state = make_rest_state(m);
        for (int i = 0; i < m.masters; ++i) {
            const double* X = &m.reference_position[3 * i];
            const double angle = X[0] / R;
            state.position[3 * i] = R * std::sin(angle);
            state.position[3 * i + 2] = R * (1.0 - std::cos(angle));
            state.director[3 * i] = -std::sin(angle);
            state.director[3 * i + 2] = std::cos(angle);
        }
        compute_forces(m, state);
        return energies(m, state);
    };
    const Energies with = rolled(model), without = rolled(bare);
    CHECK(without.bending > 0.0);
    CHECK(with.shear - without.shear < 1e-6 * without.bending);
}
