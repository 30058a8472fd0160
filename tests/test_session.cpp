// The session that front ends drive: stepping, playback, reset, parameter and camera changes,
// sticky numerical failures, frames and outputs. A coarse cantilever keeps it fast.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/session.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

Session coarse_session(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(), "shell.spacing=1");
    return Session(cantilever_path, overrides, 1.0);
}

} // namespace

TEST_CASE("a session starts at t = 0, paused, with the run's end time", "[session]") {
    Session session = coarse_session();
    CHECK(session.state().step == 0);
    CHECK(session.state().time == 0.0);
    CHECK_FALSE(session.running());
    CHECK(session.end_time() == 1.0);
    CHECK(session.run().model().masters == 121);
    CHECK(session.run().timeseries().rows() == 1);
    CHECK(Session(cantilever_path).end_time() == 20.0); // scene.duration without an until
}

TEST_CASE("step(n) takes exactly n steps and advance_to() reaches the time", "[session]") {
    Session session = coarse_session();
    const double dt = session.run().settings().dt;
    session.step(5);
    CHECK(session.state().step == 5);
    CHECK(session.state().time == Approx(5 * dt));
    session.step();
    CHECK(session.state().step == 6);
    session.advance_to(0.5);
    CHECK(session.state().time >= 0.5 - 1e-12);
    CHECK(session.state().time < 0.5 + dt);
    CHECK(session.stepping_seconds() > 0.0);
}

TEST_CASE("ticks advance time only while started, at render.time_scale", "[session]") {
    Session session = coarse_session({"render.time_scale=2"});
    session.tick(0.1);
    CHECK(session.state().step == 0); // paused
    session.start();
    CHECK(session.running());
    session.tick(0.1);
    const double dt = session.run().settings().dt;
    CHECK(session.state().time >= 0.2 - 1e-12);
    CHECK(session.state().time < 0.2 + dt);
    session.pause();
    const long long steps = session.state().step;
    session.tick(0.1);
    CHECK(session.state().step == steps);
    // Stepping by hand works while paused.
    session.step(3);
    CHECK(session.state().step == steps + 3);
}

TEST_CASE("reset returns to the t = 0 state bit for bit, and the run repeats exactly",
          "[session]") {
    Session session = coarse_session();
    const State initial = session.state();
    session.step(20);
    const State after_twenty = session.state();
    session.start();
    session.reset();
    CHECK_FALSE(session.running());
    check_same_state(session.state(), initial);
    CHECK(session.run().timeseries().rows() == 1);
    CHECK(session.stepping_seconds() == 0.0);
    session.step(20);
    check_same_state(session.state(), after_twenty);
}

TEST_CASE("set rebuilds the run for a physics key", "[session]") {
    Session session = coarse_session();
    session.step(4);
    session.set("shell.spacing", "0.5");
    CHECK(session.run().model().masters == 21 * 21);
    CHECK(session.state().step == 0);
    CHECK(session.scene().spacing == 0.5);
    // The same key set again replaces its earlier value.
    session.set("shell.spacing", "2");
    CHECK(session.run().model().masters == 6 * 6);
    CHECK(std::count(session.overrides().begin(), session.overrides().end(), "shell.spacing=2") ==
          1);
    CHECK(session.overrides().size() == 1);
}

TEST_CASE("an invalid parameter throws and changes nothing", "[session][errors]") {
    Session session = coarse_session();
    session.step(4);
    try {
        session.set("shell.spacing", "-1");
        FAIL("no InputError");
    } catch (const InputError& error) {
        CHECK_THAT(error.what(), Contains("--set shell.spacing") && Contains("allowed"));
    }
    CHECK_THROWS_AS(session.set("shell.spacng", "1"), InputError);
    CHECK(session.state().step == 4);
    CHECK(session.run().model().masters == 121);
    CHECK(session.overrides() == std::vector<std::string>{"shell.spacing=1"});
}

TEST_CASE("render and camera parameters change live, without a reset", "[session][render]") {
    Session session = coarse_session();
    session.step(4);
    const State before = session.state();
    session.set("render.field", "von_mises");
    session.set("camera.azimuth", "10");
    CHECK(session.scene().render.draw.colour_field == Field::von_mises);
    CHECK(session.scene().render.camera.azimuth == 10.0);
    check_same_state(session.state(), before);

    render::Camera camera = session.scene().render.camera;
    camera.elevation = 60.0;
    session.set_camera(camera);
    CHECK(session.scene().render.camera.elevation == 60.0);
    check_same_state(session.state(), before);
    // The chosen view survives other parameters, a physics change included; a camera key
    // derives the camera from the scene again.
    session.set("render.width", "640");
    CHECK(session.scene().render.camera.elevation == 60.0);
    session.set("shell.thickness", "1");
    CHECK(session.scene().render.camera.elevation == 60.0);
    CHECK(session.state().step == 0);
    session.set("camera.distance", "30");
    CHECK(session.scene().render.camera.elevation == 30.0);
    CHECK(session.scene().render.camera.azimuth == 10.0);
}

TEST_CASE("a numerical failure sticks until reset", "[session][errors]") {
    Session session = coarse_session({"model.theta_max=0.01", "initial.amplitude=1"});
    std::string message;
    try {
        session.advance_to(1.0);
        FAIL("no NumericalFailure");
    } catch (const NumericalFailure& failure) {
        message = failure.what();
    }
    CHECK_THAT(message, Contains("model.theta_max"));
    CHECK(session.failure() == message);
    const long long failed_at = session.state().step;
    CHECK_THROWS_WITH(session.step(1), message);
    CHECK(session.state().step == failed_at);
    CHECK_FALSE(session.summary().ok);
    session.reset();
    CHECK(session.failure().empty());
    CHECK_NOTHROW(session.step(1));
}

TEST_CASE("frame() draws the current state at the render size", "[session][render]") {
    Session session = coarse_session({"render.width=96", "render.height=64", "render.samples=1"});
    session.step(10);
    const render::Image image = session.frame();
    CHECK(image.width == 96);
    CHECK(image.height == 64);
    REQUIRE(image.rgb.size() == 96u * 64u * 3u);
    CHECK(std::any_of(image.rgb.begin(), image.rgb.end(), [](std::uint8_t v) { return v < 128; }));
    // A live size change resizes the renderer.
    session.set("render.width", "48");
    const render::Image smaller = session.frame();
    CHECK(smaller.width == 48);
    CHECK(smaller.height == 64);
    CHECK(session.state().step == 10);
}

TEST_CASE("the session writes the run's timeseries and summary", "[session]") {
    ScratchDirectory directory;
    Session session = coarse_session();
    session.advance_to(session.end_time());
    session.write_run_outputs(directory.path());
    const Json summary = parse_json(read_text(directory.file("summary.json")));
    CHECK(summary["status"].string == "ok");
    CHECK(summary["steps"].number == session.state().step);
    CHECK(summary["duration"].number == 1.0);
    CHECK_THAT(read_text(directory.file("timeseries.csv")), Contains("tip_uz"));
}

namespace {

const std::string thick_block_path = std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml";

// scenes/thick_block.toml at 3 layers (363 masters) to 0.5 s.
Session coarse_block(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(), "solid.spacing=1.0");
    return Session(thick_block_path, overrides, 0.5);
}

void check_same_solid_state(const SolidState& a, const SolidState& b) {
    CHECK(a.time == b.time);
    CHECK(a.step == b.step);
    CHECK(a.position == b.position);
    CHECK(a.velocity == b.velocity);
    CHECK(a.force == b.force);
}

} // namespace

TEST_CASE("a session on a [solid] scene steps, resets and reports a SolidRun", "[session][solid]") {
    Session session = coarse_block();
    REQUIRE(session.solid());
    CHECK(session.solid_run().model().masters == 363);
    CHECK_THROWS_AS(session.run(), std::logic_error);
    CHECK_THROWS_AS(coarse_session().solid_run(), std::logic_error);
    CHECK_FALSE(coarse_session().solid());

    const double dt = session.settings().dt;
    CHECK(dt == session.solid_run().settings().dt);
    session.step(5);
    CHECK(session.steps() == 5);
    CHECK(session.time() == Approx(5 * dt));
    session.advance_to(0.25);
    CHECK(session.time() >= 0.25 - 1e-12);
    CHECK(session.time() < 0.25 + dt);
    CHECK_NOTHROW(session.check());
    const SolidState stepped = session.solid_run().state();

    // The same run again after a reset, bit for bit; a render key changes no state.
    session.reset();
    CHECK(session.steps() == 0);
    session.advance_to(0.25);
    check_same_solid_state(session.solid_run().state(), stepped);
    session.set("render.field", "\"displacement\"");
    CHECK(session.steps() == stepped.step);
    // Any other key rebuilds the run from the scene.
    session.set("initial.amplitude", "0.02");
    CHECK(session.steps() == 0);
    CHECK_THROWS_AS(session.set("render.field", "\"von_mises\""), InputError);
}

TEST_CASE("a [solid] session draws frames and writes the solid run's outputs",
          "[session][solid][render]") {
    ScratchDirectory directory;
    Session session = coarse_block({"render.width=96", "render.height=64", "render.samples=1"});
    session.step(3);
    const render::Image image = session.frame();
    CHECK(image.width == 96);
    CHECK(image.height == 64);
    CHECK(std::any_of(image.rgb.begin(), image.rgb.end(), [](std::uint8_t v) { return v < 128; }));
    CHECK(session.steps() == 3);

    CHECK(session.vtk_extension() == std::string(".vtu"));
    CHECK_THAT(session.vtk_text(), Contains("<VTKFile type=\"UnstructuredGrid\""));
    CHECK(coarse_session().vtk_extension() == std::string(".vtp"));

    session.advance_to(session.end_time());
    session.write_run_outputs(directory.path());
    const Json summary = parse_json(read_text(directory.file("summary.json")));
    CHECK(summary["status"].string == "ok");
    CHECK(summary["geometry"].string == "block");
    CHECK(summary["steps"].number == session.steps());
    CHECK(summary["duration"].number == 0.5);
    const std::string timeseries = read_text(directory.file("timeseries.csv"));
    CHECK_THAT(timeseries, Contains("strain") && Contains("tip_uz"));
}

TEST_CASE("new run settings take effect at the next step; the samples follow the new interval",
          "[session]") {
    Session session = coarse_session();
    const RunSettings before = session.settings();
    session.advance_to(0.3);
    const std::size_t rows = session.record().timeseries().rows();
    RunSettings settings = before;
    settings.output_interval = 0.2;
    settings.check_interval = 3;
    session.set_settings(settings);
    CHECK(session.settings().output_interval == 0.2);
    CHECK(session.settings().check_interval == 3);
    session.advance_to(0.75);
    const Timeseries& series = session.record().timeseries();
    // Samples at the first steps at or after the multiples of 0.2 past the change, 0.4 and
    // 0.6, none between.
    REQUIRE(series.rows() == rows + 2);
    for (std::size_t k = 1; k <= 2; ++k) {
        const double time = series.row(rows + k - 1)[0];
        CHECK(time >= 0.2 * static_cast<double>(k + 1) - 1e-12);
        CHECK(time < 0.2 * static_cast<double>(k + 1) + before.dt);
    }
    // A model on another lattice is refused; the solid run has no shell model to change.
    Session finer = coarse_session({"shell.spacing=0.5"});
    CHECK_THROWS_AS(session.mutable_run().change(
                        [&](Model& model, State&, RunSettings&) { model = finer.run().model(); }),
                    std::logic_error);
    CHECK_THROWS_AS(Session(std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml",
                            {"solid.spacing=1.0"}, 0.5)
                        .mutable_run(),
                    std::logic_error);
}
