// Forces are the exact gradient of U; the stencil has only the physical zero modes; the
// membrane strain passes the patch test; U is objective (FORMULATION.md §2-4).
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

State perturbed_state(const Model& model, std::uint64_t seed) {
    State state = make_rest_state(model);
    RandomPerturbation p;
    p.seed = seed;
    p.displacement = 0.05 * model.spacing;
    p.rotation = 0.05;
    add_random_perturbation(model, state, p);
    return state;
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
