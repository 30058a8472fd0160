// Standard shell benchmarks solved statically, the fast ones: each states its reference and
// the tolerance this discretisation meets at the given spacing (measured convergence tables
// for the slower ones are in the static-solve report, to become scenes/benchmarks/).
#include "engine/static_solve.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("Sze, Liu & Lo cantilever strip under end shear P = 4", "[validation][static]") {
    // L 10, b 1, h 0.1, E 1.2e6, nu 0, clamped at x = 0, a vertical line load of total P = 4 on
    // the free edge (it stays vertical). Reference (Sze, Liu & Lo 2004): w = 6.698, -u = 3.286
    // at the tip. Finite rotations, 4 load steps, spacing 0.5: w -0.6 %, u -1.3 %.
    const Model model = sze_strip_model(0.5);
    State state = make_rest_state(model);
    StaticSettings relax;
    relax.tolerance = 1e-6;
    relax.load_steps = 4;
    const StaticResult result = relax_to_static(model, state, relax);
    REQUIRE(result.converged);
    const double tip[3] = {10, 0.5, 0};
    double u[3];
    displacement(model, state, nearest_master(model, tip), u);
    CHECK(u[2] == Approx(6.698).epsilon(0.02));
    CHECK(-u[0] == Approx(3.286).epsilon(0.02));
}
