// Dynamic relaxation reaches equilibrium: the residual is below tolerance, the response is
// linear in a small load, and the strain energy is half the work of the loads (Clapeyron).
#include "engine/static_solve.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace hmps;
using namespace hmps::test;

namespace {

struct StaticAnswer {
    RelaxationResult result;
    double tip = 0, strain = 0, half_work = 0;
};

StaticAnswer solve_tip_load(double load, Rotations rotations) {
    const ShellGeometry g = make_rectangle({10, 10, 1.0});
    ModelSettings settings;
    settings.thickness = 2.0;
    settings.material = {1.0e6, 0.4, 1000.0};
    settings.rotations = rotations;
    settings.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        settings.support[i] = Support::clamp;
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = load; // N/m along the free edge
    tip.masters = select_edge(g, Edge::x_max);
    settings.loads = {tip};
    const Model model = build_model(g, settings);
    State state = make_rest_state(model);
    RelaxationSettings relax;
    relax.tolerance = 1e-6;
    StaticAnswer answer;
    answer.result = relax_to_static(model, state, relax);
    const double point[3] = {10, 5, 0};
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
        const StaticAnswer one = solve_tip_load(10.0, rotations);
        const StaticAnswer two = solve_tip_load(20.0, rotations);
        REQUIRE(one.result.converged);
        CHECK(one.result.residual < 1e-6);
        CHECK(one.result.resets > 0);
        CHECK(one.strain == Approx(one.half_work).epsilon(1e-4)); // Clapeyron's theorem
        CHECK(two.tip == Approx(2.0 * one.tip).epsilon(1e-3));    // linear at this small load
        CHECK(one.tip > 0);
    }
}

TEST_CASE("the static solve rejects a bad step or tolerance", "[static]") {
    PlateSpec spec;
    const Model model = plate_model(spec);
    State state = make_rest_state(model);
    CHECK_THROWS_AS(relax_to_static(model, state, RelaxationSettings{0.0, 10, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(relax_to_static(model, state, RelaxationSettings{1e-6, 0, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(relax_to_static(model, state, RelaxationSettings{1e-6, 10, 0}),
                    std::invalid_argument);
    // A state already in equilibrium converges at once.
    const RelaxationResult rest = relax_to_static(model, state, RelaxationSettings{1e-6, 10, 1});
    CHECK(rest.converged);
    CHECK(rest.residual == 0.0);
}
