// Scene -> engine setup and the run loop: step counts, sampling, incremental advancing and the
// numerical failure checks.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/run.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"

#include "engine/diagnostics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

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
                      Contains("energy balance drifted") && Contains("time.safety (now 0.9;"));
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

namespace {

const std::string material_and_model = R"(
[material]
young = 1.0e7
poisson = 0.3
density = 1000.0
)";

// The scene written to a scratch directory (with any extra files), loaded and set up.
struct SceneFiles {
    ScratchDirectory directory;
    std::string path;
    SceneFiles(const std::string& text,
               const std::vector<std::pair<std::string, std::string>>& extra_files = {}) {
        path = directory.file("scene.toml");
        write_text(path, text);
        for (const auto& [name, content] : extra_files)
            write_text(directory.file(name), content);
    }
};

double largest_displacement(const Run& run) {
    double largest = 0.0;
    for (int i = 0; i < run.model().masters; ++i) {
        double u[3];
        displacement(run.model(), run.state(), i, u);
        largest = std::max(largest, std::hypot(u[0], u[1], u[2]));
    }
    return largest;
}

// A shell at rest in its reference configuration feels no force: 50 steps leave it there.
void check_stays_at_rest(const Scene& scene) {
    Setup setup = build_setup(scene);
    REQUIRE(setup.model.masters > 10);
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes),
            settings_for(setup, 1.0));
    run.advance_steps(50);
    CHECK(largest_displacement(run) < 1e-12);
    CHECK(std::isfinite(run.energy_error(energies(run.model(), run.state()))));
}

// A plate in the x-y plane as a 3 x 2 grid of unit quads, written with every OBJ corner form.
const std::string plate_obj = R"(# a 3 x 2 plate
o plate
v 0 0 0
v 1 0 0
v 2 0 0
v 3 0 0
v 0 1 0
v 1 1 0
v 2 1 0
v 3 1 0
v 0 2 0
v 1 2 0
v 2 2 0
v 3 2 0
vt 0 0
vn 0 0 1
f 1 2 6 5
f 2/1 3/1 7/1 6/1
f 3//1 4//1 8//1 7//1
f 5/1/1 6/1/1 10/1/1 9/1/1
f -7 -6 -2 -3
f 7 8 12 11
)";

} // namespace

TEST_CASE("curved and mesh shells at rest stay at rest", "[run][geometry]") {
    SECTION("a closed cylinder") {
        const SceneFiles files("[shell]\ngeometry = \"cylinder\"\nradius = 1.0\nlength = 2.0\n"
                               "spacing = 0.4\nthickness = 0.02\n" +
                               material_and_model);
        const Scene scene = load_scene(files.path);
        CHECK(scene.shell.angle == Approx(2 * std::numbers::pi));
        check_stays_at_rest(scene);
    }
    SECTION("a hemisphere, rotated and moved") {
        const SceneFiles files("[shell]\ngeometry = \"hemisphere\"\nradius = 1.0\nspacing = 0.3\n"
                               "thickness = 0.02\ntranslate = [0, 0, 5]\nrotate_axis = [1, 0, 0]\n"
                               "rotate_angle = 180\n" +
                               material_and_model);
        const Scene scene = load_scene(files.path);
        const Setup setup = build_setup(scene);
        // Turned upside down about x and lifted: the pole is at z = 5 - 1, the rim at z = 5.
        double lowest = 1e9, highest = -1e9;
        for (int i = 0; i < setup.model.masters; ++i) {
            lowest = std::min(lowest, setup.model.reference_position[3 * i + 2]);
            highest = std::max(highest, setup.model.reference_position[3 * i + 2]);
        }
        CHECK(lowest == Approx(4.0));
        CHECK(highest == Approx(5.0));
        CHECK(setup.model.rotary_inertia_scaled); // auto: h < spacing
        check_stays_at_rest(scene);
    }
    SECTION("a quarter sphere cap with a hole") {
        const SceneFiles files("[shell]\ngeometry = \"sphere_cap\"\nradius = 1.0\nextent = 60\n"
                               "hole = 20\nazimuth = 90\nspacing = 0.15\nthickness = 0.02\n" +
                               material_and_model);
        check_stays_at_rest(load_scene(files.path));
    }
    SECTION("an OBJ mesh relative to the scene file, scaled, with a probe at a 3-D point") {
        const SceneFiles files("[shell]\ngeometry = \"mesh\"\nfile = \"plate.obj\"\nscale = 0.5\n"
                               "thickness = 0.01\n" +
                                   material_and_model +
                                   "[[probe]]\nname = \"corner\"\nat = [1.5, 1.0, 0.0]\n",
                               {{"plate.obj", plate_obj}});
        const Scene scene = load_scene(files.path);
        const Setup setup = build_setup(scene);
        CHECK(setup.model.masters == 12);
        CHECK(setup.model.surface_triangles.size() == 3 * 12); // 6 quads, 2 triangles each
        CHECK(setup.model.spacing == Approx(0.5));
        CHECK(setup.model.total_area() == Approx(1.5 * 1.0));
        CHECK(setup.probes[0].reference[0] == Approx(1.5));
        CHECK(setup.probes[0].reference[1] == Approx(1.0));
        check_stays_at_rest(scene);
    }
}

TEST_CASE("loads, partial supports and prescribed motion reach the model settings", "[run]") {
    const SceneFiles files(R"(
[shell]
size = [2.0, 1.0]
spacing = 0.25
thickness = 0.05
[material]
young = 1.0e7
poisson = 0.3
density = 1000.0
[[constraint]]
type = "symmetry"
plane = { point = [0, 0, 0], normal = [0, 1, 0] }
[[constraint]]
type = "pin"
at = [2.0, 1.0]
[[load]]
type = "gravity"
acceleration = [0, 0, -9.81]
ramp = { start = 0.1, duration = 0.2 }
[[load]]
type = "line"
edge = "x+"
force = [0, 0, 2.0]
[[load]]
type = "point"
box = { min = [0.9, 0.4, -1], max = [1.1, 0.6, 1] }
force = [1, 0, 0]
[[load]]
type = "moment"
edge = "x+"
moment = [0, 3.0, 0]
)");
    const Scene scene = load_scene(files.path);
    REQUIRE(scene.loads.size() == 4);
    CHECK(scene.loads[0].ramp.start == 0.1);
    CHECK(scene.constraints[0].normal[1] == 1.0); // from plane.normal
    const Setup setup = build_setup(scene);
    REQUIRE(setup.model.loads.size() == 4);
    CHECK(setup.model.loads[1].masters.size() == 5); // the x+ edge
    double line_length = 0.0;
    for (double w : setup.model.loads[1].weights)
        line_length += w;
    CHECK(line_length == Approx(1.0)); // N/m over the 1 m edge
    CHECK(setup.model.loads[2].masters.size() == 1);
    // The end moment is shared by tributary length: the corners carry half a middle share.
    const Load& moment = setup.model.loads[3];
    CHECK(moment.kind == LoadKind::moment);
    REQUIRE(moment.masters.size() == 5);
    double share = 0.0;
    for (double w : moment.weights)
        share += w;
    CHECK(share == Approx(1.0));
    CHECK(moment.weights.front() == Approx(0.125));
    CHECK(moment.weights[2] == Approx(0.25));
    CHECK(setup.model.projections.size() == 9); // the y = 0 row
    int pinned = 0;
    for (int i = 0; i < setup.model.masters; ++i)
        pinned += setup.model.support[i] == Support::pin;
    CHECK(pinned == 1);
    CHECK(setup.model.support[setup.model.masters - 1] == Support::pin); // corner (2, 1)
}

TEST_CASE("a sudden load on a plate at rest is no energy alarm; an unstable step is",
          "[run][energy]") {
    const SceneFiles files(R"(
[scene]
duration = 0.05
[shell]
size = [2.0, 1.0]
spacing = 0.2
thickness = 0.1
[material]
young = 1.0e9
poisson = 0.3
density = 1000.0
[[constraint]]
type = "clamp"
edge = "x-"
[[load]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
)");
    {
        Run run = make_run(load_scene(files.path), 0.01);
        CHECK(run.initial_energy() == 0.0);
        run.advance_to(0.05);
        CHECK(run.state().external_work > 0.0);
        CHECK(run.max_energy_error() < 0.01);
        CHECK(run.energy_scale() == Approx(run.state().external_work).epsilon(0.5));
    }
    Scene unstable = load_scene(files.path, {"time.safety=1.5"});
    Setup setup = build_setup(unstable);
    RunSettings settings = settings_for(setup, 0.01);
    settings.safety = unstable.safety;
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
    CHECK_THROWS_WITH(run.advance_to(0.05), Contains("time.safety (now 1.5)"));
}

TEST_CASE("a start in the highest modes runs below the leapfrog's nonlinear resonance and fails "
          "above it, naming the limit",
          "[run][stability]") {
    // The seed's cantilever (961 masters) with every degree of freedom perturbed by a few
    // percent of strain: the highest modes carry the energy and modulate each other's
    // stiffness. The leapfrog is linearly stable to omega dt = 2 (safety 1), but its
    // third-order resonance at omega dt = sqrt 3 (safety 0.866) makes such a start grow
    // (bench/stability: failing from 0.86 up at this spacing, running at 0.84 for 30 s).
    std::string text = read_text(std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml");
    const std::size_t initial = text.find("[initial]");
    REQUIRE(initial != std::string::npos);
    text = text.substr(0, initial) + R"([initial]
type = "random"
seed = 3
displacement = 0.01
velocity = 0.1
rotation = 0.01
angular_velocity = 0.1
)" + text.substr(text.find("[[probe]]"));
    const SceneFiles files(text);
    const auto run_with_safety = [&](double safety) {
        const Scene scene = load_scene(files.path, {"time.safety=" + std::to_string(safety)});
        Setup setup = build_setup(scene);
        RunSettings settings = settings_for(setup, 1.0);
        settings.safety = scene.safety;
        settings.energy_growth = 1.0; // the synchronous energy of excited top modes swings
        return Run(std::move(setup.model), std::move(setup.state), std::move(setup.probes),
                   settings);
    };
    Run below = run_with_safety(0.8);
    below.advance_steps(3000);
    CHECK(below.max_energy_error() < 1.0);
    Run above = run_with_safety(0.9);
    CHECK_THROWS_WITH(above.advance_steps(3000),
                      (Contains("energy balance drifted") || Contains("the step is unstable")) &&
                          Contains("time.safety (now 0.9") && Contains("at most 0.86"));
    CHECK(above.state().step < 500);
}

TEST_CASE("a thin sheet hung from two corners swings with balanced energy", "[run][hourglass]") {
    // cloth_hang in small: 0.3 mm cotton, 21 x 21 masters, pinned at two corners. Without the
    // director hourglass control its directors fan out in the checkerboard next to the pins
    // and the leapfrog breaks down at t = 0.088 s (energy drift 9.7 %).
    const SceneFiles files(R"(
[shell]
size = [0.5, 0.5]
spacing = 0.025
thickness = 3.0e-4
[material]
young = 0.8e6
poisson = 0.24
density = 470.0
[[load]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
[[constraint]]
type = "pin"
at = [0.0, 0.5]
[[constraint]]
type = "pin"
at = [0.5, 0.5]
)");
    const auto run_for = [&](const std::vector<std::string>& overrides) {
        const Scene scene = load_scene(files.path, overrides);
        Setup setup = build_setup(scene);
        RunSettings settings = settings_for(setup, 0.01);
        settings.safety = scene.safety;
        return Run(std::move(setup.model), std::move(setup.state), std::move(setup.probes),
                   settings);
    };
    Run run = run_for({"model.director_hourglass=\"auto\""});
    CHECK(run.model().director_hourglass); // "auto": h < dx
    run.advance_to(0.4);
    CHECK(run.max_energy_error() < 1e-3); // measured: 2.9e-5
    CHECK(run.state().external_work > 0.01);

    // Off by default. With the seed's stencil shear the directors fan out in the checkerboard
    // next to the pins and the run breaks down, and the failure names the key that would help;
    // the bond shear (default) carries the sheet without it.
    Run stencil = run_for({"model.transverse_shear=\"stencil\""});
    CHECK_FALSE(stencil.model().director_hourglass);
    CHECK_THROWS_WITH(stencil.advance_to(0.4), Contains("energy balance drifted") &&
                                                   Contains("model.director_hourglass = true"));
    Run uncontrolled = run_for({});
    CHECK_FALSE(uncontrolled.model().director_hourglass);
    uncontrolled.advance_to(0.4);
    CHECK(uncontrolled.max_energy_error() < 1e-3);
}

TEST_CASE("a static solve of a thick cantilever matches Timoshenko beam theory", "[run][static]") {
    // Clamped at x = 0, a line load q along the free edge: P = q W at the tip of a beam of
    // length L, depth h, width W, nu = 0 (no plate effect): w = P L^3/(3EI) + P L/(k G A).
    const double length = 2.0, width = 0.4, h = 0.4, young = 1e7, q = 25.0;
    const SceneFiles files(replaced(static_beam_scene, "force = [0.0, 0.0, -25.0]\n",
                                    "force = [0.0, 0.0, -25.0]\nramp = { duration = 0.1 }\n"));
    const Scene scene = load_scene(files.path);
    Setup setup = build_setup(scene);
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes),
            settings_for(setup, 1.0));
    const StaticResult result = run.solve_static(
        {.tolerance = scene.static_tolerance, .max_steps = scene.static_max_iterations},
        scene.static_method);
    REQUIRE(result.converged);
    CHECK(run.state().time >= 0.1); // the ramp finished
    const double load = q * width, inertia = width * h * h * h / 12.0;
    const double shear = 5.0 / 6.0 * young / 2.0 * width * h;
    const double expected =
        load * length * length * length / (3.0 * young * inertia) + load * length / shear;
    double u[3];
    displacement(run.model(), run.state(), run.probes()[0].master, u);
    CHECK(-u[2] == Approx(expected).epsilon(0.03));
}
