// The 3-D particle solid (engine/solid_*.hpp): the baseline of the shell-versus-solid cost
// comparison (issue 5), held to the same standards as the shell: exact gradients, no
// hourglass modes, patch test, objectivity, conservation, determinism, the seed's cantilever.
#include "engine/solid_diagnostics.hpp"
#include "engine/solid_model.hpp"
#include "engine/solid_stability.hpp"
#include "engine/solid_step.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace hmps;
using hmps::test::same_bits;

namespace {

SolidModel small_block(std::vector<BlockFace> clamped = {}) {
    SolidSpec spec;
    spec.size[0] = 4.0;
    spec.size[1] = 3.0;
    spec.size[2] = 2.0;
    spec.spacing = 1.0;
    spec.material = {1.0e6, 0.4, 1000.0};
    spec.clamped = std::move(clamped);
    return build_solid_model(spec);
}

// Mass-weighted stiffness M^-1/2 K M^-1/2 at rest by central differences of the exact
// forces (so it tests the force code, not the linearised one), symmetrised.
Eigen::MatrixXd weighted_rest_stiffness(const SolidModel& m) {
    const int dofs = 3 * m.masters;
    const double h = 1e-6 * m.spacing[0];
    Eigen::MatrixXd K(dofs, dofs);
    for (int a = 0; a < dofs; ++a) {
        SolidState plus = make_solid_rest_state(m), minus = plus;
        plus.position[a] += h;
        minus.position[a] -= h;
        compute_solid_forces(m, plus);
        compute_solid_forces(m, minus);
        for (int b = 0; b < dofs; ++b)
            K(b, a) = -(plus.force[b] - minus.force[b]) / (2 * h) /
                      std::sqrt(m.mass[a / 3] * m.mass[b / 3]);
    }
    return 0.5 * (K + K.transpose());
}

// A deformed configuration: every master moved by up to amplitude x spacing, reproducibly.
void perturb(const SolidModel& m, SolidState& state, double amplitude, unsigned seed = 7) {
    std::uint64_t x = seed;
    for (double& r : state.position) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        r += amplitude * m.spacing[0] * (static_cast<double>(x >> 11) * 0x1.0p-53 - 0.5);
    }
}

void set_random_velocity(const SolidModel& m, SolidState& state, double speed) {
    std::uint64_t x = 99;
    for (double& v : state.velocity) {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        v = speed * (static_cast<double>(x >> 11) * 0x1.0p-53 - 0.5);
    }
    finish_solid_edit(m, state);
}

double strain_energy(const SolidModel& m, const SolidState& s) {
    return solid_energies(m, s).strain;
}

} // namespace

TEST_CASE("solid lattice: masses and slave volumes integrate the block", "[solid]") {
    const SolidModel m = small_block();
    CHECK(m.masters == 5 * 4 * 3);
    CHECK(m.slaves == 4 * 4 * 3 + 5 * 3 * 3 + 5 * 4 * 2); // bonds along x, y, z
    CHECK(m.total_volume() == Approx(24.0).epsilon(1e-14));
    CHECK(m.total_mass() == Approx(24.0e3).epsilon(1e-14));
    // Interior stencils: the two ends and their 4 neighbours across the bond each.
    int largest = 0;
    for (int s = 0; s < m.slaves; ++s)
        largest = std::max(largest, m.stencil_offset[s + 1] - m.stencil_offset[s]);
    CHECK(largest == 10);
}

TEST_CASE("free solid block has exactly 6 zero modes, a clamped one none", "[solid]") {
    const Eigen::VectorXd free_w2 =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(weighted_rest_stiffness(small_block()))
            .eigenvalues();
    const double largest = free_w2.maxCoeff();
    int zero = 0;
    for (double v : free_w2)
        zero += std::fabs(v) < 1e-8 * largest ? 1 : 0;
    CHECK(zero == 6);
    // No soft (near-hourglass) mode either: the first elastic one is a physical bending mode,
    // 1.2 % of the largest here (measured), far above round-off.
    CHECK(free_w2[6] / largest > 5e-3);

    const SolidModel clamped = small_block({BlockFace::x_min});
    Eigen::MatrixXd K = weighted_rest_stiffness(clamped);
    std::vector<int> free;
    for (int a = 0; a < 3 * clamped.masters; ++a)
        if (!clamped.fixed[a / 3]) free.push_back(a);
    Eigen::MatrixXd reduced(free.size(), free.size());
    for (std::size_t a = 0; a < free.size(); ++a)
        for (std::size_t b = 0; b < free.size(); ++b)
            reduced(a, b) = K(free[a], free[b]);
    const Eigen::VectorXd w2 =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(reduced).eigenvalues();
    CHECK(w2.minCoeff() > 1e-4 * w2.maxCoeff());
}

TEST_CASE("solid forces are the exact gradient of the strain energy", "[solid]") {
    const SolidModel m = small_block();
    SolidState state = make_solid_rest_state(m);
    perturb(m, state, 0.2); // strains of order 0.2: far into the nonlinear range
    compute_solid_forces(m, state);
    double worst = 0.0, scale = 0.0;
    for (double f : state.force)
        scale = std::max(scale, std::fabs(f));
    for (int a = 0; a < 3 * m.masters; ++a) {
        const double h = 1e-6 * m.spacing[0];
        SolidState plus = state, minus = state;
        plus.position[a] += h;
        minus.position[a] -= h;
        compute_solid_forces(m, plus);
        compute_solid_forces(m, minus);
        const double numeric = -(strain_energy(m, plus) - strain_energy(m, minus)) / (2 * h);
        worst = std::max(worst, std::fabs(numeric - state.force[a]));
    }
    CHECK(worst < 1e-7 * scale);
}

TEST_CASE("solid patch test: an affine motion gives the exact uniform strain", "[solid]") {
    const SolidModel m = small_block();
    SolidState state = make_solid_rest_state(m);
    const Eigen::Matrix3d G{{1.10, 0.20, -0.05}, {0.03, 0.95, 0.10}, {-0.08, 0.15, 1.20}};
    const Eigen::Vector3d c(0.3, -1.0, 2.0);
    for (int i = 0; i < m.masters; ++i) {
        const Eigen::Vector3d x = G * Eigen::Vector3d(&m.reference_position[3 * i]) + c;
        for (int a = 0; a < 3; ++a)
            state.position[3 * i + a] = x[a];
    }
    compute_solid_forces(m, state);
    double worst_F = 0.0;
    for (int s = 0; s < m.slaves; ++s) {
        double F[9];
        solid_deformation_gradient(m, state, s, F);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                worst_F = std::max(worst_F, std::fabs(F[3 * a + b] - G(a, b)));
    }
    CHECK(worst_F < 1e-13);
    // U = V W(E) with E = (G^T G - I)/2 exactly.
    const Eigen::Matrix3d E = 0.5 * (G.transpose() * G - Eigen::Matrix3d::Identity());
    const double W = 0.5 * m.lame_lambda * E.trace() * E.trace() +
                     m.shear_modulus * (E.array() * E.array()).sum();
    CHECK(strain_energy(m, state) == Approx(24.0 * W).epsilon(1e-12));
    // Uniform stress: the forces cancel at every interior master and sum to zero overall.
    double interior = 0.0, boundary = 0.0, total[3] = {0, 0, 0};
    for (int k = 0; k < m.counts[2]; ++k)
        for (int j = 0; j < m.counts[1]; ++j)
            for (int i = 0; i < m.counts[0]; ++i) {
                const int a = m.index(i, j, k);
                const bool inside = i > 0 && j > 0 && k > 0 && i < m.counts[0] - 1 &&
                                    j < m.counts[1] - 1 && k < m.counts[2] - 1;
                const double f = Eigen::Vector3d(&state.force[3 * a]).norm();
                (inside ? interior : boundary) = std::max(inside ? interior : boundary, f);
                for (int c2 = 0; c2 < 3; ++c2)
                    total[c2] += state.force[3 * a + c2];
            }
    REQUIRE(boundary > 1e4); // the tractions of the stressed block
    CHECK(interior < 1e-10 * boundary);
    CHECK(Eigen::Vector3d(total).norm() < 1e-10 * boundary);
}

TEST_CASE("solid: a rigid rotation stores no strain energy (objectivity)", "[solid]") {
    const SolidModel m = small_block();
    SolidState state = make_solid_rest_state(m);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(1.3, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    for (int i = 0; i < m.masters; ++i) {
        const Eigen::Vector3d x =
            R * Eigen::Vector3d(&m.reference_position[3 * i]) + Eigen::Vector3d(5, 6, -7);
        for (int a = 0; a < 3; ++a)
            state.position[3 * i + a] = x[a];
    }
    compute_solid_forces(m, state);
    // Against the energy of a 1 % stretch of the same block (about 1.2e3 J).
    SolidState stretched = make_solid_rest_state(m);
    for (int i = 0; i < m.masters; ++i)
        stretched.position[3 * i] *= 1.01;
    compute_solid_forces(m, stretched);
    CHECK(strain_energy(m, state) < 1e-12 * strain_energy(m, stretched));
    double largest = 0.0;
    for (double f : state.force)
        largest = std::max(largest, std::fabs(f));
    CHECK(largest < 1e-9 * m.material.young * m.spacing[0] * m.spacing[0]);
}

TEST_CASE("free solid block conserves linear and angular momentum to round-off", "[solid]") {
    const SolidModel m = small_block();
    SolidState state = make_solid_rest_state(m);
    perturb(m, state, 0.05);
    set_random_velocity(m, state, 0.5);
    const Momenta before = solid_momenta(m, state);
    const double dt = 0.9 * solid_stable_time_step(m);
    for (int n = 0; n < 300; ++n)
        solid_step(m, state, dt);
    const Momenta after = solid_momenta(m, state);
    // Scales: total mass x speed, and that x the block size.
    const double p_scale = m.total_mass() * 0.5, l_scale = p_scale * 4.0;
    for (int a = 0; a < 3; ++a) {
        CHECK(std::fabs(after.linear[a] - before.linear[a]) < 1e-12 * p_scale);
        CHECK(std::fabs(after.angular[a] - before.angular[a]) < 1e-12 * l_scale);
    }
    CHECK(std::fabs(before.angular[0]) + std::fabs(before.angular[1]) > 1e-3 * l_scale);
}

TEST_CASE("solid leapfrog: energy error bounded and of order dt^2", "[solid]") {
    const SolidModel m = small_block({BlockFace::x_min});
    const double dt0 = solid_stable_time_step(m);
    const auto max_energy_error = [&](double dt) {
        SolidState state = make_solid_rest_state(m);
        set_random_velocity(m, state, 0.2); // every mode excited, the highest included
        const double E0 = solid_energies(m, state).total();
        double worst = 0.0;
        for (double t = 0; t < 1.0; t += dt) {
            solid_step(m, state, dt);
            worst = std::max(worst, std::fabs(solid_energies(m, state).total() / E0 - 1.0));
        }
        return worst;
    };
    const double coarse = max_energy_error(0.2 * dt0), fine = max_energy_error(0.1 * dt0);
    CHECK(coarse < 1e-2);
    CHECK(coarse / fine == Approx(4.0).epsilon(0.1));
}

TEST_CASE("solid stable step: Lanczos omega_max equals the dense one and bounds the run",
          "[solid]") {
    const SolidModel m = small_block({BlockFace::x_min});
    Eigen::MatrixXd K = weighted_rest_stiffness(m);
    for (int a = 0; a < 3 * m.masters; ++a)
        if (m.fixed[a / 3]) K.row(a).setZero(), K.col(a).setZero();
    const double dense =
        std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues().maxCoeff());
    CHECK(solid_highest_frequency(m) == Approx(dense).epsilon(1e-6));
    const double dt0 = solid_stable_time_step(m);
    const auto growth = [&](double factor) {
        SolidState state = make_solid_rest_state(m);
        set_random_velocity(m, state, 1e-6); // linear regime
        const double E0 = solid_energies(m, state).total();
        double largest = 0.0;
        for (int n = 0; n < 2000; ++n) {
            solid_step(m, state, factor * dt0);
            largest = std::max(largest, solid_energies(m, state).total() / E0);
        }
        return largest;
    };
    // Bounded below the limit: leapfrog's shadow energy of the highest mode is off by
    // 1 / (1 - (omega dt / 2)^2) = 25 at 0.98 of it, so the measured energy swings but stays
    // bounded; above the limit it grows without bound (to inf and NaN).
    CHECK(growth(0.98) < 25.0);
    CHECK(!(growth(1.05) < 1e6));
}

TEST_CASE("solid steps are bit-identical on 1 and 2 threads", "[solid][threads]") {
    const SolidModel m = small_block({BlockFace::x_min});
    const double dt = 0.9 * solid_stable_time_step(m);
    const auto run_on = [&](int threads) {
        omp_set_num_threads(threads);
        SolidState state = make_solid_rest_state(m);
        set_random_velocity(m, state, 0.3);
        for (int n = 0; n < 200; ++n)
            solid_step(m, state, dt);
        return state;
    };
    const int previous = omp_get_max_threads();
    const SolidState one = run_on(1), two = run_on(2);
    omp_set_num_threads(previous);
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.velocity, two.velocity));
    CHECK(same_bits(one.slave_energy, two.slave_energy));
}

TEST_CASE("solid cantilever plate: first half period against plate theory", "[solid]") {
    // The seed's plate (docs/formulation.md §8) with 4 layers of masters through h = 2 m
    // (dx = 0.667 m, 16 x 16 x 4 masters), started in the first Euler-Bernoulli mode.
    SolidSpec spec;
    spec.size[0] = spec.size[1] = 10.0;
    spec.size[2] = 2.0;
    spec.spacing = 2.0 / 3.0;
    spec.material = {1.0e6, 0.4, 1000.0};
    spec.clamped = {BlockFace::x_min};
    const SolidModel m = build_solid_model(spec);
    SolidState state = make_solid_rest_state(m);
    const double kl = 1.875104, L = 10.0;
    const double sigma = (std::cosh(kl) + std::cos(kl)) / (std::sinh(kl) + std::sin(kl));
    const auto mode = [&](double x) {
        const double k = kl / L * x;
        return std::cosh(k) - std::cos(k) - sigma * (std::sinh(k) - std::sin(k));
    };
    for (int i = 0; i < m.masters; ++i)
        state.velocity[3 * i + 2] = 0.01 * mode(m.reference_position[3 * i]) / mode(L);
    finish_solid_edit(m, state);
    // Tip: the x = L masters on the two lines nearest y = W/2, through the thickness.
    std::vector<int> tip;
    for (int i = 0; i < m.masters; ++i) {
        const double* X = &m.reference_position[3 * i];
        if (X[0] == L && std::fabs(X[1] - 5.0) < 0.5 * m.spacing[1] + 1e-9) tip.push_back(i);
    }
    REQUIRE(tip.size() == 8);
    const auto tip_uz = [&] {
        double u = 0.0;
        for (int i : tip)
            u += state.position[3 * i + 2] - m.reference_position[3 * i + 2];
        return u / static_cast<double>(tip.size());
    };
    const double dt = 0.9 * solid_stable_time_step(m);
    std::vector<double> crossings;
    double previous = 0.0, previous_time = 0.0;
    while (state.time < 10.0) {
        solid_step(m, state, dt);
        const double u = tip_uz();
        if (previous != 0.0 && (previous > 0.0) != (u > 0.0))
            crossings.push_back(previous_time +
                                (state.time - previous_time) * previous / (previous - u));
        previous = u, previous_time = state.time;
    }
    REQUIRE(crossings.size() == 2);
    const double half_period = crossings[1] - crossings[0];
    // Plate strip theory: Kirchhoff 4.485 s, Reissner-Mindlin (the shell, converged) 4.822 s.
    // The coarse solid is stiff; measured 4.675 s here, converging from below with layers
    // (bench/shell_vs_solid: 3.80, 4.53, 4.68, ... s for 2, 3, 4, ... layers).
    CHECK(half_period == Approx(4.675).epsilon(0.002));
    CHECK(half_period > 4.485);
    CHECK(half_period == Approx(4.822).epsilon(0.04));
}

TEST_CASE("solid spec errors name the setting", "[solid]") {
    const auto with = [](auto edit) {
        SolidSpec spec;
        edit(spec);
        return spec;
    };
    using Catch::Contains;
    CHECK_THROWS_AS(build_solid_model(with([](SolidSpec& s) { s.spacing = 0.0; })),
                    std::invalid_argument);
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.spacing = -1.0; })),
                      Contains("spacing must be positive"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.spacing = NAN; })),
                      Contains("spacing must be positive"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.size[1] = 0.0; })),
                      Contains("size along y must be positive"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.spacing = 3.0; })),
                      Contains("spacing must not exceed the size along x"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.material.poisson = 0.5; })),
                      Contains("Poisson's ratio must lie in (-1, 0.5)"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.material.poisson = -1.0; })),
                      Contains("Poisson's ratio"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.material.young = 0.0; })),
                      Contains("Young's modulus must be positive"));
    CHECK_THROWS_WITH(build_solid_model(with([](SolidSpec& s) { s.material.density = -1.0; })),
                      Contains("density must be positive"));
    SolidSpec all_clamped;
    all_clamped.clamped = {BlockFace::x_min, BlockFace::x_max};
    all_clamped.spacing = 1.0;
    CHECK_THROWS_WITH(solid_stable_time_step(build_solid_model(all_clamped)),
                      Contains("every master is clamped"));
}
