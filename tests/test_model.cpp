// Model construction: tributary masses and areas, bond-midpoint stencils and their
// least-squares weights, supports and settings checks (docs/formulation.md §2-4, §6).
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("areas and masses are tributary and add up to the plate", "[model]") {
    PlateSpec spec;
    spec.size_x = 1.0, spec.size_y = 0.5, spec.spacing = 0.125;
    const Model model = plate_model(spec);
    CHECK(model.total_area() == Approx(0.5).epsilon(1e-12));
    CHECK(model.total_mass() == Approx(1000.0 * 0.05 * 0.5).epsilon(1e-12));
    const double cell = 0.125 * 0.125, rho_h = 1000.0 * 0.05;
    const double corner[3] = {0, 0, 0}, edge[3] = {0.5, 0, 0}, inside[3] = {0.5, 0.25, 0};
    CHECK(model.mass[nearest_master(model, corner)] == Approx(rho_h * cell / 4));
    CHECK(model.mass[nearest_master(model, edge)] == Approx(rho_h * cell / 2));
    CHECK(model.mass[nearest_master(model, inside)] == Approx(rho_h * cell));
    CHECK(model.rotary_inertia[nearest_master(model, inside)] ==
          Approx(1000.0 * std::pow(0.05, 3) / 12 * cell));
    // Bond diamonds: dx^2/2 inside, dx^2/4 on the boundary.
    int inner = 0, boundary = 0;
    for (double a : model.slave_area) {
        inner += std::fabs(a - cell / 2) < 1e-15;
        boundary += std::fabs(a - cell / 4) < 1e-15;
    }
    CHECK(inner + boundary == model.slaves);
    CHECK(boundary == 2 * (8 + 4));
}

TEST_CASE("one slave per bond with 6 masters inside and 4 on a free edge", "[model]") {
    PlateSpec spec;
    spec.size_x = 1.0, spec.size_y = 0.5, spec.spacing = 0.125;
    const Model model = plate_model(spec);
    const int nx = 8, ny = 4;
    CHECK(model.slaves == nx * (ny + 1) + (nx + 1) * ny);
    for (int s = 0; s < model.slaves; ++s) {
        const int size = model.stencil_offset[s + 1] - model.stencil_offset[s];
        const bool on_boundary = std::fabs(model.slave_area[s] - 0.125 * 0.125 / 4) < 1e-15;
        CHECK(size == (on_boundary ? 4 : 6));
    }
}

TEST_CASE("least-squares weights reproduce constants and linear fields exactly", "[model]") {
    PlateSpec spec;
    spec.size_x = 0.75, spec.size_y = 0.5;
    const Model model = plate_model(spec);
    for (int s = 0; s < model.slaves; ++s) {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        Eigen::Matrix<double, 3, 2> G = Eigen::Matrix<double, 3, 2>::Zero();
        for (int e = model.stencil_offset[s]; e < model.stencil_offset[s + 1]; ++e) {
            const Eigen::Vector2d B(model.stencil_weight[2 * e], model.stencil_weight[2 * e + 1]);
            sum += B;
            G += Eigen::Vector3d(&model.reference_position[3 * model.stencil_master[e]]) *
                 B.transpose();
        }
        CHECK(sum.norm() < 1e-12 / model.spacing);
        // G0 = [t1 t2]: the gradient of the identity map is the slave's tangent frame.
        const Eigen::Map<const Eigen::Matrix<double, 3, 2>> frame(&model.slave_tangent[6 * s]);
        CHECK((G - frame).cwiseAbs().maxCoeff() < 1e-12);
        CHECK(model.metric0[3 * s] == Approx(1.0));
        CHECK(std::fabs(model.metric0[3 * s + 2]) < 1e-12);
    }
}

TEST_CASE("gather lists visit every stencil entry once", "[model]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    std::vector<int> seen(model.stencil_master.size(), 0);
    for (int i = 0; i < model.masters; ++i)
        for (int k = model.gather_offset[i]; k < model.gather_offset[i + 1]; ++k) {
            const int e = model.gather_entry[k];
            ++seen[e];
            CHECK(model.stencil_master[e] == i);
            // The kernel's resolved copy of the same list.
            CHECK(model.gather_slave[k] == model.entry_slave[e]);
            CHECK(model.gather_weight[2 * k] == model.stencil_weight[2 * e]);
            CHECK(model.gather_weight[2 * k + 1] == model.stencil_weight[2 * e + 1]);
        }
    for (int count : seen)
        CHECK(count == 1);
}

TEST_CASE("supports zero the inverse masses they fix", "[model]") {
    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.25});
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1e6, 0.3, 1000};
    settings.support.assign(g.masters(), Support::free);
    settings.support[0] = Support::clamp;
    settings.support[1] = Support::pin;
    const Model model = build_model(g, settings);
    CHECK(model.inverse_mass[0] == 0.0);
    CHECK(model.inverse_rotary_inertia[0] == 0.0);
    CHECK(model.inverse_mass[1] == 0.0);
    CHECK(model.inverse_rotary_inertia[1] > 0.0);
    CHECK(model.inverse_mass[2] == Approx(1.0 / model.mass[2]));
}

TEST_CASE("rotary-inertia scaling raises thin-shell inertia to rho A h dx^2/9", "[model]") {
    PlateSpec spec;
    spec.thickness = 0.01;
    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.125});
    ModelSettings settings;
    settings.thickness = 0.01;
    settings.material = {1e6, 0.3, 1000};
    settings.rotary_inertia_scaling = true;
    const Model scaled = build_model(g, settings);
    settings.rotary_inertia_scaling = false;
    const Model plain = build_model(g, settings);
    CHECK(scaled.rotary_inertia_scaled);
    CHECK(scaled.rotary_inertia[20] / plain.rotary_inertia[20] ==
          Approx(12.0 / 9.0 * 0.125 * 0.125 / (0.01 * 0.01)));
    // The step is restored to about dx/c (docs/formulation.md §6: 1.03 measured at nu = 0.3,
    // the corner masters' deflection and tilt together are the fastest mode), and it is still
    // 2/omega_max.
    const double c = std::sqrt(1e6 / (1000 * (1 - 0.09)));
    CHECK(stable_time_step(scaled) / (0.125 / c) > 1.0);
    CHECK(stable_time_step(plain) < 0.2 * stable_time_step(scaled));
    const ShellGeometry small = make_rectangle({7 * 0.125, 7 * 0.125, 0.125});
    settings.rotary_inertia_scaling = true;
    const Model scaled_small = build_model(small, settings);
    const double omega_max = std::sqrt(squared_frequencies(scaled_small).maxCoeff());
    CHECK(stable_time_step(scaled_small) == Approx(2.0 / omega_max).epsilon(0.05));
}

TEST_CASE("a lattice bond's slope along it comes from its two ends alone", "[model]") {
    // docs/formulation.md §3: B = (-1/dx, 0), (1/dx, 0) at the ends and (0, +-1/(4 dx)) at
    // the four other masters of an interior bond (equal least-squares weights would give
    // every row a third of the slope).
    const Model model = plate_model(PlateSpec{});
    const double dx = 0.125;
    int interior = 0;
    for (int s = 0; s < model.slaves; ++s) {
        const int begin = model.stencil_offset[s];
        if (model.stencil_offset[s + 1] - begin != 6) continue;
        ++interior;
        CHECK(model.stencil_weight[2 * begin] == Approx(-1.0 / dx));
        CHECK(model.stencil_weight[2 * begin + 2] == Approx(1.0 / dx));
        for (int j = 0; j < 2; ++j)
            CHECK(model.stencil_weight[2 * (begin + j) + 1] == Approx(0.0).margin(1e-12));
        for (int j = 2; j < 6; ++j) {
            CHECK(model.stencil_weight[2 * (begin + j)] == Approx(0.0).margin(1e-12));
            CHECK(std::fabs(model.stencil_weight[2 * (begin + j) + 1]) == Approx(0.25 / dx));
        }
    }
    CHECK(interior > model.slaves / 2);
}

TEST_CASE("invalid model settings are rejected with a reason", "[model]") {
    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.25});
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1e6, 0.3, 1000};
    const auto rejects = [&](ModelSettings bad, const char* word) {
        try {
            build_model(g, bad);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what()).find(word) != std::string::npos;
        }
        return false;
    };
    ModelSettings bad = settings;
    bad.thickness = -1;
    CHECK(rejects(bad, "thickness"));
    bad = settings;
    bad.material.poisson = 0.5;
    CHECK(rejects(bad, "Poisson"));
    bad = settings;
    bad.material.young = 0;
    CHECK(rejects(bad, "Young"));
    bad = settings;
    bad.material.density = 0;
    CHECK(rejects(bad, "density"));
    bad = settings;
    bad.support.assign(3, Support::free);
    CHECK(rejects(bad, "support"));
}
