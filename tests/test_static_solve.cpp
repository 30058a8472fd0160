// Dynamic relaxation with fictitious masses reaches equilibrium: the residual is below
// tolerance, the response is linear in a small load and matches beam theory, the strain
// energy is half the work of the loads (Clapeyron), symmetry planes reproduce the full model.
#include "engine/static_solve.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

namespace {

struct StaticAnswer {
    StaticResult result;
    double tip = 0, strain = 0, half_work = 0;
};

struct StripSpec {
    double length = 10, width = 10, spacing = 1, thickness = 2;
    Material material{1.0e6, 0.4, 1000.0};
    double load = 10; // N/m along the free edge
    Rotations rotations = Rotations::small;
    bool half_width_with_symmetry = false;
    int load_steps = 1;
};

StaticAnswer solve_tip_load(const StripSpec& spec) {
    const double width = spec.half_width_with_symmetry ? spec.width / 2 : spec.width;
    const ShellGeometry g = make_rectangle({spec.length, width, spec.spacing});
    ModelSettings settings;
    settings.thickness = spec.thickness;
    settings.material = spec.material;
    settings.rotations = spec.rotations;
    settings.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        settings.support[i] = Support::clamp;
    if (spec.half_width_with_symmetry) {
        PartialSupportSpec symmetry;
        symmetry.kind = PartialKind::symmetry;
        symmetry.normal[0] = 0, symmetry.normal[1] = 1, symmetry.normal[2] = 0;
        symmetry.masters = select_edge(g, Edge::y_max);
        settings.partial_supports = {symmetry};
    }
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = spec.load;
    tip.masters = select_edge(g, Edge::x_max);
    tip.ramp = {0.0, 5.0}; // a static solve takes the final value
    settings.loads = {tip};
    const Model model = build_model(g, settings);
    State state = make_rest_state(model);
    StaticSettings relax;
    relax.tolerance = 1e-6;
    relax.load_steps = spec.load_steps;
    StaticAnswer answer;
    answer.result = relax_to_static(model, state, relax);
    const double point[3] = {spec.length, spec.width / 2, 0};
    const int i = nearest_master(model, point);
    answer.tip = state.position[3 * i + 2] - model.reference_position[3 * i + 2];
    answer.strain = energies(model, state).strain();
    for (int k = 0; k < 3 * model.masters; ++k)
        answer.half_work +=
            0.5 * state.external_force[k] * (state.position[k] - model.reference_position[k]);
    return answer;
}

} // namespace

TEST_CASE("dynamic relaxation reaches the static equilibrium of a loaded cantilever", "[static]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        StripSpec spec;
        spec.rotations = rotations;
        const StaticAnswer one = solve_tip_load(spec);
        spec.load = 20;
        const StaticAnswer two = solve_tip_load(spec);
        REQUIRE(one.result.converged);
        CHECK(one.result.residual < 1e-6);
        CHECK(one.result.resets > 0);
        CHECK(one.result.mass_increases == 0);                    // the mass bound is stable
        CHECK(one.strain == Approx(one.half_work).epsilon(1e-4)); // Clapeyron's theorem
        CHECK(two.tip == Approx(2.0 * one.tip).epsilon(1e-3));    // linear at this small load
        CHECK(one.tip > 0);
    }
}

TEST_CASE("a thin strip relaxes to the Timoshenko beam deflection", "[static]") {
    // L 10, b 1, h 0.1, E 1.2e6, nu 0: w = P L^3 / (3 E I) + P L / (k_s G b h) = 0.033335 m for
    // P = 0.01 N; the fictitious masses make this 100:1 slender strip converge in ~1e4 steps.
    StripSpec spec;
    spec.width = 1;
    spec.spacing = 0.5;
    spec.thickness = 0.1;
    spec.material = {1.2e6, 0.0, 1000.0};
    spec.load = 0.01;
    const double inertia = spec.thickness * spec.thickness * spec.thickness / 12;
    const double beam = spec.load * 1000 / (3 * 1.2e6 * inertia) +
                        spec.load * 10 / (5.0 / 6.0 * 0.6e6 * spec.thickness);
    const StaticAnswer answer = solve_tip_load(spec);
    REQUIRE(answer.result.converged);
    CHECK(answer.tip == Approx(beam).epsilon(0.005));
    CHECK(answer.result.steps < 40000);
}

TEST_CASE("a half model with a symmetry plane relaxes to the full model's deflection", "[static]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        StripSpec spec;
        spec.rotations = rotations;
        const StaticAnswer full = solve_tip_load(spec);
        spec.half_width_with_symmetry = true;
        const StaticAnswer half = solve_tip_load(spec);
        REQUIRE(half.result.converged);
        // The one-sided stencil on the plane: agreement to discretisation error.
        CHECK(half.tip == Approx(full.tip).epsilon(0.01));
        CHECK(half.strain == Approx(0.5 * full.strain).epsilon(0.02));
    }
}

TEST_CASE("load steps reach the same equilibrium as one step", "[static]") {
    StripSpec spec;
    spec.rotations = Rotations::finite;
    spec.load = 2000; // large deflection
    const StaticAnswer one = solve_tip_load(spec);
    spec.load_steps = 3;
    const StaticAnswer three = solve_tip_load(spec);
    REQUIRE(one.result.converged);
    REQUIRE(three.result.converged);
    CHECK(one.tip > 0.5); // 5 % of the span: geometrically nonlinear
    CHECK(three.tip == Approx(one.tip).epsilon(1e-4));
}

TEST_CASE("the static solve rejects a bad tolerance, step budget or load step count", "[static]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    CHECK_THROWS_AS(relax_to_static(model, state, StaticSettings{0.0, 10, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(relax_to_static(model, state, StaticSettings{1e-6, 0, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(relax_to_static(model, state, StaticSettings{1e-6, 10, 0}),
                    std::invalid_argument);
    // A state already in equilibrium converges at once.
    const StaticResult rest = relax_to_static(model, state, StaticSettings{1e-6, 10, 1});
    CHECK(rest.converged);
    CHECK(rest.steps == 0);
    CHECK(rest.residual == 0.0);
}

TEST_CASE("a relaxation whose residual stops falling stops as stalled", "[static]") {
    // 1e-14 of the load is below the round-off floor of the forces: the residual settles
    // there, and the solve stops long before its budget of steps.
    StripSpec spec;
    spec.length = 2, spec.width = 1, spec.spacing = 0.25, spec.thickness = 0.25;
    const ShellGeometry g = make_rectangle({spec.length, spec.width, spec.spacing});
    ModelSettings strip;
    strip.thickness = spec.thickness;
    strip.material = spec.material;
    strip.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        strip.support[i] = Support::clamp;
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = spec.load;
    tip.masters = select_edge(g, Edge::x_max);
    strip.loads = {tip};
    const Model model = build_model(g, strip);
    State state = make_rest_state(model);
    StaticSettings settings;
    settings.tolerance = 1e-14;
    settings.max_steps = 5000000;
    const StaticResult result = relax_to_static(model, state, settings);
    CHECK_FALSE(result.converged);
    CHECK(result.stalled);
    CHECK(result.steps < settings.max_steps / 5);
    CHECK(result.residual < 1e-8); // it did relax, to the floor
}
