// Newton's method on the exact forces reaches the equilibrium dynamic relaxation reaches, in a
// few iterations; the linear response K0 u = f is beam theory, obeys Clapeyron's theorem and
// does not depend on the director model; supports, symmetry planes and threads change nothing
// they should not; a load no support can carry and a residual at its round-off floor stop the
// solve with the reason.
#include "engine/newton_static.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

namespace {

const double sze_tip[3] = {10, 0.5, 0};

double tip_component(const Model& model, const State& state, int component) {
    double u[3];
    displacement(model, state, nearest_master(model, sze_tip), u);
    return u[component];
}

// A clamped strip (L 4, b 1, h 0.1, E 1e7, nu 0.3) under a tip line load, optionally the
// half y <= 0.5 with a symmetry plane on y = 0.5.
Model tip_loaded_strip(Rotations rotations, bool half_with_symmetry) {
    const ShellGeometry g = make_rectangle({4.0, half_with_symmetry ? 0.5 : 1.0, 0.25});
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1.0e7, 0.3, 1.0};
    settings.rotations = rotations;
    settings.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        settings.support[i] = Support::clamp;
    if (half_with_symmetry) {
        PartialSupportSpec symmetry;
        symmetry.normal[0] = 0, symmetry.normal[1] = 1, symmetry.normal[2] = 0;
        symmetry.masters = select_edge(g, Edge::y_max);
        settings.partial_supports = {symmetry};
    }
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = -1.0; // N/m
    tip.masters = select_edge(g, Edge::x_max);
    settings.loads = {tip};
    return build_model(g, settings);
}

double strain_energy(const Model& model, const State& state) {
    const Energies e = energies(model, state);
    return e.membrane + e.shear + e.bending;
}

} // namespace

TEST_CASE("Newton reaches the Sze strip's large-deflection equilibrium that relaxation reaches",
          "[newton][static]") {
    // Reference (Sze, Liu & Lo 2004): w = 6.698, -u = 3.286 at P = 4; this discretisation
    // at spacing 0.5 gives -0.6 % and -1.3 % by either method.
    const Model model = sze_strip_model(0.5);
    State newton = make_rest_state(model), relaxed = make_rest_state(model);
    StaticSettings settings;
    settings.load_steps = 4;
    const StaticResult by_newton = newton_to_static(model, newton, settings);
    const StaticResult by_relaxation = relax_to_static(model, relaxed, settings);
    REQUIRE(by_newton.converged);
    REQUIRE(by_relaxation.converged);
    CHECK(by_newton.residual < settings.tolerance);
    CHECK(static_residual(model, newton) == Approx(by_newton.residual));
    CHECK(by_newton.steps < 80); // relaxation: ~60 000 steps
    CHECK_FALSE(by_newton.stalled);
    const double w = tip_component(model, newton, 2), u = -tip_component(model, newton, 0);
    CHECK(w == Approx(6.698).epsilon(0.02));
    CHECK(u == Approx(3.286).epsilon(0.02));
    // Both solve the same equations: they agree to the relaxation's tolerance.
    CHECK(w == Approx(tip_component(model, relaxed, 2)).epsilon(1e-4));
    CHECK(u == Approx(-tip_component(model, relaxed, 0)).epsilon(1e-4));
    for (double v : newton.velocity)
        CHECK(v == 0.0);
}

TEST_CASE("the linear response of the Sze strip is beam theory, twice the nonlinear one",
          "[newton][static][linear]") {
    // P L^3 / (3 EI) + P L / (k G A) = 13.337 at P = 4; the nonlinear deflection is 6.698.
    const Model model = sze_strip_model(0.5);
    State state = make_rest_state(model);
    const StaticResult result = linear_static_response(model, state, StaticSettings{});
    REQUIRE(result.converged);
    CHECK(result.steps == 1);
    CHECK(result.residual < 1e-8);
    const double EI = 1.2e6 * 0.1 * 0.1 * 0.1 / 12, kGA = 5.0 / 6.0 * 0.6e6 * 0.1;
    const double beam = 4.0 * 1000 / (3 * EI) + 4.0 * 10 / kGA;
    CHECK(tip_component(model, state, 2) == Approx(beam).epsilon(0.01));
    CHECK(std::fabs(tip_component(model, state, 0)) < 1e-6 * beam); // no shortening
    for (double v : state.velocity)
        CHECK(v == 0.0);
}

TEST_CASE("the linear response is the small-load limit of the nonlinear one",
          "[newton][static][linear]") {
    const Model model = tip_loaded_strip(Rotations::finite, false);
    State linear = make_rest_state(model), small_load = make_rest_state(model);
    REQUIRE(linear_static_response(model, linear, StaticSettings{}).converged);
    StaticSettings settings;
    settings.tolerance = 1e-5; // the round-off floor of the forces is ~2e-6 of so small a load
    settings.load_scale = 1e-3;
    const StaticResult result = newton_to_static(model, small_load, settings);
    INFO("residual " << result.residual << " after " << result.steps);
    REQUIRE(result.converged);
    const double point[3] = {4, 0.5, 0};
    const int tip = nearest_master(model, point);
    double u_linear[3], u_small[3];
    displacement(model, linear, tip, u_linear);
    displacement(model, small_load, tip, u_small);
    // The nonlinear correction is relative O(load): 1e-3 of a deflection of ~1/60 of L.
    CHECK(1e3 * u_small[2] == Approx(u_linear[2]).epsilon(1e-4));
}

TEST_CASE("the linear response obeys Clapeyron and is the same for both director models",
          "[newton][static][linear]") {
    const Model finite = tip_loaded_strip(Rotations::finite, false);
    const Model small = tip_loaded_strip(Rotations::small, false);
    State a = make_rest_state(finite), b = make_rest_state(small);
    // A thousandth of the load, so that the energy of the moved state is its quadratic part:
    // the membrane stretch of a pure deflection adds a quartic term, relative (EA/EI) w'^2,
    // 14 % at the full load of this thin strip.
    StaticSettings settings;
    settings.load_scale = 1e-3;
    REQUIRE(linear_static_response(finite, a, settings).converged);
    REQUIRE(linear_static_response(small, b, settings).converged);
    const double point[3] = {4, 0.5, 0};
    const int tip = nearest_master(finite, point);
    double ua[3], ub[3];
    displacement(finite, a, tip, ua);
    displacement(small, b, tip, ub);
    CHECK(ua[2] == Approx(ub[2]).epsilon(1e-6));
    // Clapeyron: the strain energy is half the work of the loads on the linear displacements.
    double work = 0;
    for (int i = 0; i < finite.masters; ++i)
        for (int k = 0; k < 3; ++k)
            work += settings.load_scale * a.external_force[3 * i + k] *
                    (a.position[3 * i + k] - finite.reference_position[3 * i + k]);
    CHECK(strain_energy(finite, a) == Approx(0.5 * work).epsilon(1e-5));
}

TEST_CASE("a symmetry plane holds its masters and halves the model", "[newton][static][supports]") {
    const Model full = tip_loaded_strip(Rotations::finite, false);
    const Model half = tip_loaded_strip(Rotations::finite, true);
    State a = make_rest_state(full), b = make_rest_state(half);
    StaticSettings settings;
    settings.load_scale = 200.0; // a tip deflection of ~L / 3: geometrically nonlinear
    settings.load_steps = 2;
    REQUIRE(newton_to_static(full, a, settings).converged);
    REQUIRE(newton_to_static(half, b, settings).converged);
    const double point[3] = {4, 0.5, 0};
    double ua[3], ub[3];
    displacement(full, a, nearest_master(full, point), ua);
    displacement(half, b, nearest_master(half, point), ub);
    CHECK(-ua[2] > 1.0);
    // The half model's stencils at the plane are one-sided, so it is a slightly different
    // discretisation of the same strip.
    CHECK(ub[2] == Approx(ua[2]).epsilon(1e-3));
    CHECK(ub[0] == Approx(ua[0]).epsilon(1e-3));
    // The plane y = 0.5 holds its masters in it and their directors parallel to it.
    for (int i : select_edge(make_rectangle({4.0, 0.5, 0.25}), Edge::y_max)) {
        CHECK(std::fabs(b.position[3 * i + 1] - 0.5) < 1e-12);
        CHECK(std::fabs(b.director[3 * i + 1]) < 1e-12);
    }
}

TEST_CASE("a Newton solve is bit-identical for any thread count", "[newton][static][threads]") {
    const Model model = sze_strip_model(0.5);
    StaticSettings settings;
    settings.load_steps = 4;
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    State one = make_rest_state(model);
    newton_to_static(model, one, settings);
    omp_set_num_threads(2);
    State two = make_rest_state(model);
    newton_to_static(model, two, settings);
    omp_set_num_threads(threads);
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.director, two.director));
}

TEST_CASE("a load no support can carry stops the Newton solve as stalled", "[newton][static]") {
    // A free plate under gravity has no equilibrium: every increment fails and is halved.
    PlateSpec spec;
    spec.size_x = spec.size_y = 0.5;
    spec.rotations = Rotations::finite;
    const ShellGeometry g = make_rectangle({spec.size_x, spec.size_y, spec.spacing});
    ModelSettings settings;
    settings.thickness = spec.thickness;
    settings.material = spec.material;
    settings.rotations = Rotations::finite;
    LoadSpec gravity;
    gravity.vector[2] = -9.81;
    settings.loads = {gravity};
    const Model model = build_model(g, settings);
    State state = make_rest_state(model);
    const StaticResult result = newton_to_static(model, state, StaticSettings{});
    CHECK_FALSE(result.converged);
    CHECK(result.stalled);
    CHECK_FALSE(result.round_off_floor);
    CHECK(result.load_cuts == 12);
}

TEST_CASE("a residual at its round-off floor stops the Newton solve", "[newton][static]") {
    // The strip moved 1e5 m from the origin: its forces carry round-off of ~1e-16 of the
    // coordinates over the spacing, far above a tolerance of 1e-14 of the load.
    const ShellGeometry g = make_rectangle({4.0, 1.0, 0.25});
    ShellGeometry far = g;
    for (std::size_t k = 0; k < far.position.size(); k += 3)
        far.position[k] += 1e5;
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1.0e7, 0.3, 1.0};
    settings.rotations = Rotations::finite;
    settings.support.assign(far.masters(), Support::free);
    for (int i : select_edge(far, Edge::x_min))
        settings.support[i] = Support::clamp;
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = -1.0;
    tip.masters = select_edge(far, Edge::x_max);
    settings.loads = {tip};
    const Model model = build_model(far, settings);
    State state = make_rest_state(model);
    StaticSettings tight;
    tight.tolerance = 1e-14;
    const StaticResult result = newton_to_static(model, state, tight);
    CHECK_FALSE(result.converged);
    CHECK(result.round_off_floor);
    CHECK(result.load_cuts == 0);
    CHECK(result.residual < 1e-3); // it did solve, to the floor (measured 1.1e-4)
}

TEST_CASE("the Newton solve rejects bad settings and self-contact", "[newton][static][errors]") {
    const Model model = sze_strip_model(1.0);
    State state = make_rest_state(model);
    CHECK_THROWS_AS(newton_to_static(model, state, StaticSettings{0.0, 10, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(newton_to_static(model, state, StaticSettings{1e-6, 0, 1}),
                    std::invalid_argument);
    CHECK_THROWS_AS(newton_to_static(model, state, StaticSettings{1e-6, 10, 0}),
                    std::invalid_argument);
    CHECK_THROWS_AS(linear_static_response(model, state, StaticSettings{-1.0, 10, 1}),
                    std::invalid_argument);

    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.25});
    ModelSettings settings;
    settings.thickness = 0.01;
    settings.material = {1.0e6, 0.3, 100.0};
    settings.rotations = Rotations::finite;
    settings.self_contact.enabled = true;
    const Model touching = build_model(g, settings);
    State rest = make_rest_state(touching);
    CHECK_THROWS_WITH(newton_to_static(touching, rest, StaticSettings{}),
                      Catch::Contains("self-contact") && Catch::Contains("relaxation"));
}
