// Scene -> engine setup and the run loop: step counts, sampling, incremental advancing and the
// numerical failure checks.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/run.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

Scene coarse_cantilever(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(), "shell.spacing=1");
    return load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml", overrides);
}

RunSettings settings_for(const Setup& setup, double output_interval) {
    RunSettings settings;
    settings.dt = setup.dt;
    settings.output_interval = output_interval;
    return settings;
}

Run make_run(const Scene& scene, double output_interval) {
    Setup setup = build_setup(scene);
    const RunSettings settings = settings_for(setup, output_interval);
    return Run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
}

} // namespace

TEST_CASE("the setup follows the scene: lattice, supports, probes and step", "[run]") {
    const Scene scene = coarse_cantilever();
    const Setup setup = build_setup(scene);
    CHECK(setup.model.masters == 121);
    CHECK(setup.model.spacing == Approx(1.0));
    CHECK(setup.lattice.cells_x == 10);
    CHECK(setup.lattice.cells_y == 10);
    CHECK(setup.dt == Approx(scene.safety * setup.dt_stable));
    int clamped = 0;
    for (int i = 0; i < setup.model.masters; ++i) {
        const bool on_clamped_edge = setup.model.reference_position[3 * i] == 0.0;
        CHECK((setup.model.support[i] == Support::clamp) == on_clamped_edge);
        clamped += on_clamped_edge;
    }
    CHECK(clamped == 11);
    REQUIRE(setup.probes.size() == 1);
    CHECK(setup.probes[0].reference[0] == 10.0);
    CHECK(setup.probes[0].reference[1] == 5.0);
    // The cantilever mode: the tip moves up at the amplitude, the clamped edge stays.
    const int tip = setup.probes[0].master;
    CHECK(setup.state.velocity[3 * tip + 2] == Approx(0.01));
}

TEST_CASE("later constraints override earlier ones on the masters they select", "[run]") {
    const Scene scene =
        coarse_cantilever({"constraint[1].type=free", "constraint[1].box={min=[0,5], max=[0,10]}",
                           "constraint[2].type=pin", "constraint[2].edge=x+"});
    const Model model = build_setup(scene).model;
    int clamped = 0, released = 0, pinned = 0;
    for (int i = 0; i < model.masters; ++i) {
        const double x = model.reference_position[3 * i], y = model.reference_position[3 * i + 1];
        if (x == 0.0 && y < 5.0) clamped += model.support[i] == Support::clamp;
        if (x == 0.0 && y >= 5.0) released += model.support[i] == Support::free;
        if (x == 10.0) pinned += model.support[i] == Support::pin;
    }
    CHECK(clamped == 5);
    CHECK(released == 6); // y = 5 .. 10, the box bounds included
    CHECK(pinned == 11);
}

TEST_CASE("the step count reaches the end time without a whole extra step", "[run]") {
    const Scene scene = coarse_cantilever();
    Run run = make_run(scene, 0.1);
    const double dt = run.settings().dt;
    CHECK(run.steps_to_reach(0.0) == 0);
    CHECK(run.steps_to_reach(10 * dt) == 10); // a whole number of steps gains none by round-off
    CHECK(run.steps_to_reach(10.5 * dt) == 11);
    run.advance_to(1.0);
    CHECK(run.state().step == static_cast<long long>(std::ceil(1.0 / dt - 1e-9)));
    CHECK(run.state().time >= 1.0 - 1e-12);
    CHECK(run.state().time < 1.0 + dt);
    CHECK(run.step_times().size() == static_cast<std::size_t>(run.state().step) + 1);
    CHECK(run.probe_history(0).displacement_z.size() == run.step_times().size());
}

TEST_CASE("advancing in pieces gives the same run as advancing at once", "[run]") {
    const Scene scene = coarse_cantilever();
    Run whole = make_run(scene, 0.05);
    Run pieces = make_run(scene, 0.05);
    whole.advance_to(1.0);
    for (double t = 0.013; t < 1.0; t += 0.013)
        pieces.advance_to(t);
    pieces.advance_to(1.0);
    CHECK(pieces.state().step == whole.state().step);
    CHECK(pieces.state().position == whole.state().position);
    CHECK(pieces.timeseries().values == whole.timeseries().values);
}

TEST_CASE("samples are taken at t = 0 and at the first step of each output interval", "[run]") {
    const Scene scene = coarse_cantilever();
    Run run = make_run(scene, 0.1);
    run.advance_to(1.0);
    const Timeseries& series = run.timeseries();
    REQUIRE(series.columns.size() == 18 + 3);
    CHECK(series.columns[17] == "dissipated");
    CHECK(series.columns.back() == "tip_uz");
    REQUIRE(series.rows() == 11);
    const double dt = run.settings().dt;
    for (std::size_t r = 0; r < series.rows(); ++r) {
        const double time = series.row(r)[0];
        CHECK(time >= 0.1 * static_cast<double>(r) - 1e-9);
        CHECK(time < 0.1 * static_cast<double>(r) + dt);
    }
    CHECK(series.row(0)[7] == 0.0);                          // energy_rel_error at t = 0
    CHECK(series.row(0)[6] == Approx(run.initial_energy())); // total
    CHECK(run.max_energy_error() < 0.01);
}

TEST_CASE("passing the small-rotation bound is a numerical failure naming the fix", "[run]") {
    const Scene scene = coarse_cantilever({"model.theta_max=0.01", "initial.amplitude=1"});
    Run run = make_run(scene, 0.5);
    std::string message;
    try {
        run.advance_to(2.0);
    } catch (const NumericalFailure& failure) {
        message = failure.what();
    }
    INFO(message);
    CHECK_THAT(message, Contains("step " + std::to_string(run.state().step)));
    CHECK_THAT(message, Contains("master") && Contains("model.theta_max = 0.01"));
    CHECK_THAT(message, Contains("model.rotations = \"finite\""));
    CHECK(message.find('\n') == std::string::npos);
    CHECK(run.state().time < 2.0);
    // The failing state is the timeseries' last row.
    const Timeseries& series = run.timeseries();
    CHECK(series.row(series.rows() - 1)[0] == run.state().time);
    CHECK(series.row(series.rows() - 1)[14] > 0.01); // max_rotation
}

TEST_CASE("energy drift beyond the limit is a numerical failure naming time.safety", "[run]") {
    const Scene scene = coarse_cantilever();
    Setup setup = build_setup(scene);
    RunSettings settings = settings_for(setup, 0.5);
    settings.energy_growth = 1e-9; // far below the scheme's O(dt^2) energy error
    settings.safety = scene.safety;
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
    CHECK_THROWS_WITH(run.advance_to(1.0),
                      Contains("energy balance drifted") && Contains("time.safety (now 0.9)"));
    CHECK(run.state().step == settings.check_interval); // found at the first check
}

TEST_CASE("a non-finite state is a numerical failure before the first step", "[run]") {
    const Scene scene = coarse_cantilever();
    Setup setup = build_setup(scene);
    const int tip = setup.probes[0].master;
    setup.state.velocity[3 * tip] = std::numeric_limits<double>::quiet_NaN();
    const RunSettings settings = settings_for(setup, 0.5);
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
    CHECK_THROWS_WITH(run.advance_to(1.0), Contains("non-finite") &&
                                               Contains("master " + std::to_string(tip)) &&
                                               Contains("lower time.safety"));
    CHECK(run.state().step == 0);
}
