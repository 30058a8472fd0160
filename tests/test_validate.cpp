// validate(model, state): the shipped scenes pass, built and after steps; a copy corrupted in
// one way (a NaN, a wrong size, an out-of-range index, a non-unit director, broken offsets)
// is reported, naming what is wrong.
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "engine/integrator.hpp"
#include "engine/validate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace hmps;

namespace {

Setup shipped(const std::string& file, const std::vector<std::string>& overrides = {}) {
    return build_setup(load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/" + file, overrides));
}

// The cloth: finite rotations, damping, obstacles and self-contact, at a coarse spacing.
Setup cloth() {
    return shipped("cloth_drape.toml", {"shell.spacing=0.1"});
}

} // namespace

TEST_CASE("validate passes every shipped shell scene, built and after 50 steps", "[validate]") {
    const std::pair<const char*, std::vector<std::string>> scenes[] = {
        {"cantilever.toml", {}},
        {"free_plate.toml", {}},
        {"cloth_drape.toml", {"shell.spacing=0.1"}},
        {"cloth_hang.toml", {"shell.spacing=0.1"}},
        {"curved_roof.toml", {"shell.spacing=5"}},
        {"hemisphere_ring.toml", {"shell.spacing=0.25"}},
        {"benchmarks/pinched_hemisphere.toml", {}},
        {"benchmarks/scordelis_lo.toml", {}},
    };
    for (const auto& [file, overrides] : scenes) {
        INFO(file);
        Setup setup = shipped(file, overrides);
        CHECK(validate(setup.model, setup.state) == "");
        advance(setup.model, setup.state, setup.dt, 50);
        CHECK(validate(setup.model, setup.state) == "");
    }
}

TEST_CASE("validate reports a non-finite value, naming the array and the index", "[validate]") {
    Setup setup = cloth();
    State state = setup.state;
    state.position[7] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(validate(setup.model, state),
               Catch::Matchers::StartsWith("state.position[7] is nan; expected a finite value"));
    state = setup.state;
    state.velocity[0] = std::numeric_limits<double>::infinity();
    CHECK_THAT(validate(setup.model, state),
               Catch::Matchers::StartsWith("state.velocity[0] is inf"));
    Model model = setup.model;
    model.slave_area[3] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(validate(model, setup.state), Catch::Matchers::StartsWith("model.slave_area[3]"));
}

TEST_CASE("validate reports an array of the wrong size", "[validate]") {
    Setup setup = cloth();
    State state = setup.state;
    state.velocity.pop_back();
    CHECK(validate(setup.model, state) ==
          "state.velocity has " + std::to_string(3 * setup.model.masters - 1) +
              " values; expected " + std::to_string(3 * setup.model.masters) + " (3 per master)");
    state = setup.state;
    state.slave_work.push_back(0.0);
    CHECK_THAT(validate(setup.model, state), Catch::Matchers::StartsWith("state.slave_work has"));
    Model model = setup.model;
    model.metric0.resize(3 * (model.slaves - 1));
    CHECK_THAT(validate(model, setup.state), Catch::Matchers::StartsWith("model.metric0 has"));
}

TEST_CASE("validate reports an out-of-range index in the stencils and gather lists", "[validate]") {
    Setup setup = cloth();
    Model model = setup.model;
    model.stencil_master[5] = model.masters;
    CHECK(validate(model, setup.state) ==
          "model.stencil_master[5] = " + std::to_string(model.masters) +
              " is out of range; expected a master index in [0, " + std::to_string(model.masters) +
              ")");
    model = setup.model;
    model.gather_entry[2] = -1;
    CHECK_THAT(validate(model, setup.state),
               Catch::Matchers::StartsWith("model.gather_entry[2] = -1 is out of range"));
    model = setup.model;
    model.gather_slave.back() = model.slaves;
    CHECK_THAT(validate(model, setup.state), Catch::Matchers::StartsWith("model.gather_slave["));
    model = setup.model;
    model.stencil_offset[4] = model.stencil_offset[3] - 1;
    CHECK(validate(model, setup.state) == "model.stencil_offset falls at 4 (" +
                                              std::to_string(model.stencil_offset[3]) + " then " +
                                              std::to_string(model.stencil_offset[4]) + ")");
    model = setup.model;
    model.loads[0].masters = {model.masters + 3};
    model.loads[0].weights = {1.0};
    CHECK_THAT(
        validate(model, setup.state),
        Catch::Matchers::StartsWith("a load's masters[0] = " + std::to_string(model.masters + 3)));
}

TEST_CASE("validate reports a director off the unit sphere in the finite-rotation model",
          "[validate]") {
    Setup setup = cloth();
    REQUIRE(setup.model.rotations == Rotations::finite);
    State state = setup.state;
    for (int k = 0; k < 3; ++k)
        state.director[3 * 4 + k] *= 1.001;
    CHECK_THAT(validate(setup.model, state),
               Catch::Matchers::StartsWith("state.director of master 4 has length 1.001"));
    // The small-rotation model keeps theta, not unit directors, as its state: only sizes.
    Setup plate = shipped("cantilever.toml");
    REQUIRE(plate.model.rotations == Rotations::small);
    State small = plate.state;
    small.theta.pop_back();
    CHECK_THAT(validate(plate.model, small), Catch::Matchers::StartsWith("state.theta has"));
}
