// Rest states and the edit contract of finish_state_edit().
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::test;

TEST_CASE("the rest state has no energy and no force", "[state]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        PlateSpec spec;
        spec.rotations = rotations;
        const Model model = plate_model(spec);
        const State state = make_rest_state(model);
        CHECK(energies(model, state).total() == 0.0);
        for (double f : state.force)
            CHECK(std::fabs(f) < 1e-9);
        for (double g : state.director_force)
            CHECK(std::fabs(g) < 1e-9);
        CHECK(state.theta.size() == (rotations == Rotations::small ? 2u * model.masters : 0u));
        CHECK(state.angular_velocity.size() ==
              (rotations == Rotations::finite ? 3u * model.masters : 0u));
    }
}

TEST_CASE("editing a state keeps fixed degrees of freedom fixed", "[state]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        PlateSpec spec;
        spec.rotations = rotations;
        spec.clamp_x_min = true;
        const Model model = plate_model(spec);
        State state = make_rest_state(model);
        RandomPerturbation p;
        p.displacement = 0.01, p.velocity = 0.1, p.rotation = 0.01, p.angular_velocity = 0.1;
        add_random_perturbation(model, state, p);
        for (int i = 0; i < model.masters; ++i) {
            if (model.support[i] != Support::clamp) continue;
            for (int k = 0; k < 3; ++k) {
                CHECK(state.position[3 * i + k] == model.reference_position[3 * i + k]);
                CHECK(state.velocity[3 * i + k] == 0.0);
                CHECK(state.director[3 * i + k] ==
                      Approx(model.reference_director[3 * i + k]).margin(1e-15));
            }
        }
        CHECK(energies(model, state).strain() > 0.0); // forces were recomputed
    }
}
