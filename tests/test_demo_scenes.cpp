// The shipped demo scenes: each loads, builds and steps at a coarse spacing without trouble
// (finite state, energy balance held), so a key or setting they use cannot silently break.
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "engine/diagnostics.hpp"
#include "engine/integrator.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace hmps;

namespace {

bool finite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

} // namespace

TEST_CASE("every demo scene loads, builds and steps at a coarse spacing", "[demos]") {
    // Coarse spacings keep each run to a few hundred masters; the cantilever and the free
    // plate are that small at their own spacing, and the free plate's white-noise start is
    // where a step too close to the stable limit shows first as energy drift.
    const std::pair<std::string, std::string> demos[] = {
        {"cantilever", "shell.spacing=0.333"},
        {"free_plate", "shell.spacing=0.25"},
        {"cloth_drape", "shell.spacing=0.1"},
        {"cloth_hang", "shell.spacing=0.1"},
        {"curved_roof", "shell.spacing=5"},
        {"hemisphere_ring", "shell.spacing=0.25"},
    };
    for (const auto& [name, coarse] : demos) {
        INFO(name);
        const Scene scene =
            load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/" + name + ".toml", {coarse});
        CHECK(scene.name == name);
        Setup setup = build_setup(scene);
        REQUIRE(setup.dt > 0.0);
        const double start = energies(setup.model, setup.state).balance();
        double largest = std::fabs(energies(setup.model, setup.state).total());
        for (int n = 0; n < 50; ++n) {
            step(setup.model, setup.state, setup.dt);
            const Energies e = energies(setup.model, setup.state);
            largest = std::max({largest, e.total(), std::fabs(setup.state.external_work)});
        }
        CHECK(finite(setup.state.position));
        CHECK(finite(setup.state.velocity));
        CHECK(finite(setup.state.director));
        CHECK(largest > 0.0);
        CHECK(std::fabs(energies(setup.model, setup.state).balance() - start) < 0.05 * largest);
    }
}

TEST_CASE("the demos use the pulse and the delayed damping", "[demos]") {
    const std::string dir = std::string(HMPS_SOURCE_DIR) + "/scenes/";
    const Scene bell = load_scene(dir + "hemisphere_ring.toml");
    REQUIRE(bell.loads.size() == 1);
    CHECK(std::isfinite(bell.loads[0].ramp.end)); // a strike, not a standing load
    const Scene roof = load_scene(dir + "curved_roof.toml");
    CHECK(roof.damping.start > 0.0); // rings undamped first
    CHECK(roof.damping.any());
}
