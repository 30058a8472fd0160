// Symmetry planes and rigid diaphragms: they hold exactly what they fix, conserve energy, and
// a half model with a symmetry plane reproduces the full model.
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

namespace {

Model plate_with(const std::vector<PartialSupportSpec>& partial, Rotations rotations,
                 double size_y = 1.0, bool clamp = false) {
    const ShellGeometry g = make_rectangle({1.0, size_y, 0.125});
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.rotations = rotations;
    settings.partial_supports = partial;
    if (clamp) {
        settings.support.assign(g.masters(), Support::free);
        for (int i : select_edge(g, Edge::x_min))
            settings.support[i] = Support::clamp;
    }
    return build_model(g, settings);
}

PartialSupportSpec on_edge(PartialKind kind, Edge edge, double nx, double ny, double nz,
                           double size_y = 1.0) {
    PartialSupportSpec spec;
    spec.kind = kind;
    spec.normal[0] = nx, spec.normal[1] = ny, spec.normal[2] = nz;
    spec.masters = select_edge(make_rectangle({1.0, size_y, 0.125}), edge);
    return spec;
}

State random_motion(const Model& model) {
    State state = make_rest_state(model);
    RandomPerturbation p;
    p.velocity = 0.02;
    p.angular_velocity = 0.1;
    add_random_perturbation(model, state, p);
    // The initial velocities must satisfy the constraints too.
    project_velocities(model, state);
    finish_state_edit(model, state);
    return state;
}

} // namespace

TEST_CASE("a symmetry plane holds u.n = 0 and keeps directors in the plane", "[supports]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const PartialSupportSpec symmetry = on_edge(PartialKind::symmetry, Edge::x_max, 1, 0, 0);
        const Model model = plate_with({symmetry}, rotations);
        State state = random_motion(model);
        const double dt = 0.5 * stable_time_step(model);
        const double initial = energies(model, state).total();
        for (int n = 0; n < 500; ++n)
            step(model, state, dt);
        for (int i : symmetry.masters) {
            CHECK(std::fabs(state.position[3 * i] - model.reference_position[3 * i]) < 1e-14);
            CHECK(std::fabs(state.director[3 * i]) <
                  (rotations == Rotations::finite ? 1e-14 : 1e-3));
        }
        CHECK(energies(model, state).total() == Approx(initial).epsilon(0.05));
    }
}

TEST_CASE("a diaphragm holds the in-plane displacement and leaves the normal one free",
          "[supports]") {
    const PartialSupportSpec diaphragm = on_edge(PartialKind::diaphragm, Edge::x_min, 1, 0, 0);
    const Model model = plate_with({diaphragm}, Rotations::finite);
    State state = make_rest_state(model);
    const double v[3] = {0.05, 0.05, 0.05};
    set_uniform_velocity(model, state, v);
    project_velocities(model, state);
    finish_state_edit(model, state);
    const double dt = 0.5 * stable_time_step(model);
    for (int n = 0; n < 300; ++n)
        step(model, state, dt);
    double moved_x = 0;
    for (int i : diaphragm.masters) {
        CHECK(std::fabs(state.position[3 * i + 1] - model.reference_position[3 * i + 1]) < 1e-14);
        CHECK(std::fabs(state.position[3 * i + 2] - model.reference_position[3 * i + 2]) < 1e-14);
        moved_x =
            std::max(moved_x, std::fabs(state.position[3 * i] - model.reference_position[3 * i]));
    }
    CHECK(moved_x > 1e-3);
}

TEST_CASE("a half cantilever with a symmetry plane matches the full one",
          "[supports][validation]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model full = plate_with({}, rotations, 1.0, true);
        const PartialSupportSpec symmetry =
            on_edge(PartialKind::symmetry, Edge::y_max, 0, 1, 0, 0.5);
        const Model half = plate_with({symmetry}, rotations, 0.5, true);
        const double dt = 0.9 * std::min(stable_time_step(full), stable_time_step(half));
        State a = make_rest_state(full), b = make_rest_state(half);
        set_cantilever_mode(full, a, 0, 1, 0.01);
        set_cantilever_mode(half, b, 0, 1, 0.01);
        const double tip_full[3] = {1, 0.5, 0}, tip_half[3] = {1, 0.5, 0};
        const int ia = nearest_master(full, tip_full), ib = nearest_master(half, tip_half);
        double worst = 0, largest = 0;
        for (int n = 0; n < 400; ++n) {
            step(full, a, dt);
            step(half, b, dt);
            const double ua = a.position[3 * ia + 2], ub = b.position[3 * ib + 2];
            worst = std::max(worst, std::fabs(ua - ub));
            largest = std::max(largest, std::fabs(ua));
        }
        INFO((rotations == Rotations::small ? "small" : "finite") << ": " << worst / largest);
        // The boundary stencil on the plane is one-sided: agreement to discretisation error.
        CHECK(worst < 0.01 * largest);
        CHECK(energies(half, b).total() == Approx(0.5 * energies(full, a).total()).epsilon(0.01));
    }
}

TEST_CASE("invalid partial supports are rejected", "[supports]") {
    PartialSupportSpec empty;
    CHECK_THROWS_AS(plate_with({empty}, Rotations::finite), std::invalid_argument);
    PartialSupportSpec zero = on_edge(PartialKind::symmetry, Edge::x_max, 0, 0, 0);
    CHECK_THROWS_AS(plate_with({zero}, Rotations::finite), std::invalid_argument);
}
