// A [solid] scene's run (app/solid_run.hpp): the records, the energy check, the one-line
// failure message and determinism, on a small block built from a scene file.
#include "app_test_support.hpp"
#include "physics_support.hpp"

#include "app/errors.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "app/solid_run.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

// A 4 x 2 x 1 m block, 0.5 m spacing, clamped at x = 0, started in the cantilever mode.
const std::string block_scene = R"(
[scene]
duration = 1.0
[solid]
size = [4.0, 2.0, 1.0]
spacing = 0.5
[material]
young = 1.0e6
poisson = 0.3
density = 1000.0
[[constraint]]
type = "clamp"
face = "x-"
[initial]
type = "cantilever_mode"
amplitude = 0.01
[[probe]]
name = "tip"
at = [4.0, 1.0, 0.5]
)";

SolidRun make_run(const std::vector<std::string>& overrides = {}) {
    ScratchDirectory directory;
    write_text(directory.file("block.toml"), block_scene);
    const Scene scene = load_scene(directory.file("block.toml"), overrides);
    SolidSetup setup = build_solid_setup(scene);
    RunSettings settings;
    settings.dt = setup.dt;
    settings.output_interval = 0.05;
    settings.check_interval = scene.check_interval;
    settings.energy_growth = scene.energy_growth;
    settings.safety = scene.safety;
    return SolidRun(std::move(setup.model), std::move(setup.state), std::move(setup.probes),
                    settings);
}

} // namespace

TEST_CASE("a solid run records every step's probe and a sample per interval, energy conserved",
          "[solid][run]") {
    SolidRun run = make_run();
    REQUIRE(run.probes().size() == 1);
    CHECK(run.probes()[0].reference[0] == 4.0);
    CHECK(run.probes()[0].reference[2] == 0.5);
    CHECK(run.initial_energy() > 0.0);
    run.advance_to(1.0);
    const long long steps = run.steps_to_reach(1.0);
    CHECK(run.state().step == steps);
    CHECK(run.step_times().size() == static_cast<std::size_t>(steps + 1));
    CHECK(run.probe_history(0).displacement_z.size() == run.step_times().size());
    CHECK(run.timeseries().rows() == 21); // t = 0 and every 0.05 s up to 1 s
    const auto& columns = run.timeseries().columns;
    for (const char* column : {"time", "kinetic", "strain", "total", "energy_rel_error", "linear_z",
                               "angular_x", "tip_ux", "tip_uy", "tip_uz"})
        CHECK(std::find(columns.begin(), columns.end(), column) != columns.end());
    // Leapfrog at 0.9 of the stable step: the energy oscillates by well under a percent.
    CHECK(run.max_energy_error() < 5e-3);
    CHECK(run.max_energy_error() > 0.0);
    // The tip rises during the first quarter period (about 0.1 s for this short block).
    CHECK(run.probe_history(0).displacement_z[5] > 0.0);
}

TEST_CASE("an unstable solid step stops with one line naming step, master and time.safety",
          "[solid][run][errors]") {
    SolidRun run = make_run({"time.safety=1.5"});
    std::string message;
    try {
        run.advance_to(1.0);
        FAIL("no NumericalFailure");
    } catch (const NumericalFailure& failure) {
        message = failure.what();
    }
    INFO(message);
    CHECK(message.find('\n') == std::string::npos);
    CHECK_THAT(message, Contains("step ") && Contains("t = ") && Contains("master ") &&
                            Contains("lower time.safety (now 1.5)"));
    CHECK(run.state().step < run.steps_to_reach(1.0));
    // The failing state is the last sample.
    const Timeseries& t = run.timeseries();
    CHECK(t.row(t.rows() - 1)[0] == run.state().time);
}

TEST_CASE("a solid run is bit-identical on 1 and 2 threads", "[solid][run][threads]") {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    SolidRun one = make_run();
    one.advance_to(0.5);
    omp_set_num_threads(2);
    SolidRun two = make_run();
    two.advance_to(0.5);
    omp_set_num_threads(threads);
    CHECK(same_bits(one.state().position, two.state().position));
    CHECK(same_bits(one.state().velocity, two.state().velocity));
    CHECK(same_bits(one.timeseries().values, two.timeseries().values));
}
