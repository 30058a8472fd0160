// Initial conditions of the 3-D particle solid (engine/solid_initial.hpp).
#include "engine/solid_diagnostics.hpp"
#include "engine/solid_initial.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using namespace hmps;

namespace {

SolidModel plate(std::vector<BlockFace> clamped) {
    SolidSpec spec;
    spec.size[0] = 4.0;
    spec.size[1] = 2.0;
    spec.size[2] = 1.0;
    spec.spacing = 0.5;
    spec.material = {1.0e6, 0.3, 1000.0};
    spec.clamped = std::move(clamped);
    return build_solid_model(spec);
}

} // namespace

TEST_CASE("a uniform velocity moves every free master and carries momentum M v",
          "[solid][initial]") {
    const SolidModel free_block = plate({});
    SolidState state = make_solid_rest_state(free_block);
    const double v[3] = {0.5, -1.0, 2.0};
    set_solid_uniform_velocity(free_block, state, v);
    const Momenta p = solid_momenta(free_block, state);
    for (int a = 0; a < 3; ++a)
        CHECK(p.linear[a] == Approx(free_block.total_mass() * v[a]).epsilon(1e-12));
    const double speed2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    CHECK(solid_energies(free_block, state).kinetic ==
          Approx(0.5 * free_block.total_mass() * speed2).epsilon(1e-12));

    const SolidModel clamped = plate({BlockFace::x_min});
    SolidState held = make_solid_rest_state(clamped);
    set_solid_uniform_velocity(clamped, held, v);
    for (int i = 0; i < clamped.masters; ++i)
        CHECK(held.velocity[3 * i + 2] == (clamped.fixed[i] ? 0.0 : 2.0));
}

TEST_CASE("the cantilever mode is V0 at the tip, zero at the clamp, the same through the "
          "thickness",
          "[solid][initial]") {
    const SolidModel model = plate({BlockFace::x_min});
    SolidState state = make_solid_rest_state(model);
    set_solid_cantilever_mode(model, state, 0.0, 4.0, 0.01);
    for (int k = 0; k < model.counts[2]; ++k)
        for (int j = 0; j < model.counts[1]; ++j) {
            CHECK(state.velocity[3 * model.index(0, j, k) + 2] == 0.0);
            CHECK(state.velocity[3 * model.index(model.counts[0] - 1, j, k) + 2] ==
                  Approx(0.01).epsilon(1e-12));
            // Monotone rise along x, as the first mode.
            for (int i = 1; i < model.counts[0]; ++i)
                CHECK(state.velocity[3 * model.index(i, j, k) + 2] >
                      state.velocity[3 * model.index(i - 1, j, k) + 2]);
        }
    // f(L/2)/f(L) of the first Euler-Bernoulli mode: 0.3395 (kL = 1.875104).
    CHECK(state.velocity[3 * model.index(4, 0, 0) + 2] == Approx(0.01 * 0.33952).epsilon(1e-3));
    CHECK_THROWS_AS(set_solid_cantilever_mode(model, state, 0.0, 0.0, 0.01), std::invalid_argument);
}
