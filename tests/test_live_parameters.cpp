// Steering a run: Session::get/set by each key's effect (parameters.hpp), the live changes
// between two steps (app/live_parameters.hpp), changes.jsonl and its bit-identical replay.
#include "app_test_support.hpp"

#include "app/changes_log.hpp"
#include "app/errors.hpp"
#include "app/parameters.hpp"
#include "app/session.hpp"

#include "engine/diagnostics.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// Every kind of load, an obstacle the plate rests in, friction, both dampings and
// self-contact: a scene in which every live key acts. 9 x 5 masters, ~60 steps. The plane
// sits 4e-5 m inside the skin, where the penalty carries the plate's weight.
const std::string steered_scene = R"(
[scene]
name = "steered"
duration = 0.05
[shell]
size = [1.0, 0.5]
spacing = 0.125
thickness = 0.04
[material]
young = 1.0e7
poisson = 0.3
density = 1000.0
[model]
director_hourglass = true
[damping]
mass = 0.5
strain_rate = 1.0e-4
[contact]
friction = 0.3
stiffness = 1.0e7
[self_contact]
enabled = true
[[obstacle]]
type = "plane"
point = [0.0, 0.0, -0.01996]
normal = [0.0, 0.0, 1.0]
[[load]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
[[load]]
type = "surface"
traction = [5.0, 0.0, 0.0]
ramp = { start = 0.0, duration = 0.01 }
[[load]]
type = "pressure"
pressure = -10.0
[[load]]
type = "point"
at = [1.0, 0.25]
force = [0.0, 0.0, 1.0]
[[load]]
type = "line"
edge = "x+"
force = [0.0, 1.0, 0.0]
[[load]]
type = "moment"
edge = "x-"
moment = [0.0, 0.1, 0.0]
ramp = { start = 0.0, duration = 0.0, end = 1.0 }
)";

// A cantilever plate under gravity alone.
const std::string hanging_scene = R"(
[scene]
duration = 1.0
[shell]
size = [1.0, 0.2]
spacing = 0.1
thickness = 0.02
[material]
young = 1.0e7
poisson = 0.3
density = 1000.0
[[constraint]]
type = "clamp"
edge = "x-"
[[load]]
type = "gravity"
acceleration = [0.0, 0.0, -9.81]
)";

// A new value for each live key of the registry, in the steered scene.
struct LiveChange {
    std::string key, value;
};
const std::vector<LiveChange> live_changes = {
    {"scene.duration", "0.08"},
    {"model.theta_max", "0.5"},
    {"time.safety", "0.5"},
    {"checks.energy_growth", "0.4"},
    {"checks.interval", "3"},
    {"output.interval", "0.002"},
    {"damping.mass", "5.0"},
    {"damping.strain_rate", "1.0e-3"},
    {"damping.start", "1.0"},
    {"contact.stiffness", "2.0e7"},
    {"contact.friction", "0.0"},
    {"contact.distance", "0.03"},
    {"self_contact.distance", "0.05"},
    {"self_contact.stiffness", "1.0e8"},
    {"load[0].acceleration", "[0.0, 0.0, -19.62]"},
    {"load[0].ramp", "{ start = 1.0, duration = 0.0 }"},
    {"load[1].traction", "[10.0, 0.0, 0.0]"},
    {"load[1].ramp.start", "1.0"},
    {"load[1].ramp.duration", "0.02"},
    {"load[2].pressure", "-20.0"},
    {"load[3].force", "[0.0, 0.0, 2.0]"},
    {"load[4].force", "[0.0, 2.0, 0.0]"},
    {"load[5].moment", "[0.0, 0.2, 0.0]"},
    {"load[5].ramp.end", "0.002"},
};

// The registry path a live change covers: "load.ramp.start" for "load[1].ramp.start".
std::string registry_path(const std::string& key) {
    const std::size_t bracket = key.find('[');
    if (bracket == std::string::npos) return key;
    return key.substr(0, bracket) + key.substr(key.find(']') + 1);
}

// Everything a change can act on: the state, the run's settings and the per-step scalars.
std::vector<double> fingerprint(const Session& session) {
    const State& s = session.state();
    const RunSettings& settings = session.settings();
    const Model& model = session.run().model();
    std::vector<double> values = s.position;
    for (const std::vector<double>* part : {&s.velocity, &s.director, &s.angular_velocity})
        values.insert(values.end(), part->begin(), part->end());
    values.insert(values.end(),
                  {s.external_work, s.dissipated, settings.dt, settings.output_interval,
                   static_cast<double>(settings.check_interval), settings.energy_growth,
                   model.options.small_rotation_bound, model.contact.self.distance,
                   model.contact.self.stiffness, session.end_time()});
    return values;
}

double external_force_z(const State& state) {
    double sum = 0.0;
    for (std::size_t k = 2; k < state.external_force.size(); k += 3)
        sum += state.external_force[k];
    return sum;
}

double energy_error(const Session& session) {
    return session.run().energy_error(energies(session.run().model(), session.state()));
}

} // namespace

TEST_CASE("the live changes of the test cover every live key of the registry", "[live]") {
    std::set<std::string> covered;
    for (const LiveChange& change : live_changes)
        covered.insert(registry_path(change.key));
    for (const KeyTable* table : {&scene_key_table(), &constraint_key_table(), &load_key_table(),
                                  &obstacle_key_table(), &probe_key_table()})
        for (const KeySpec& spec : table->keys) {
            if (spec.effect != Effect::live) continue;
            const std::string path = table->array.empty()
                                         ? std::string(spec.path)
                                         : std::string(table->array) + "." + std::string(spec.path);
            INFO(path);
            CHECK(covered.count(path) == 1);
        }
}

TEST_CASE("every live key takes effect at the next step, without a reset", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    for (const LiveChange& change : live_changes) {
        INFO(change.key << " = " << change.value);
        Session steered(scene), unchanged(scene);
        REQUIRE(steered.effect_of(change.key) == Effect::live);
        steered.step(5);
        unchanged.step(5);
        const std::vector<double> before = fingerprint(steered);
        const std::size_t rows = steered.run().timeseries().rows();
        steered.set(change.key, change.value);
        // No reset: the same step, time and records.
        CHECK(steered.steps() == 5);
        CHECK(steered.time() == unchanged.time());
        CHECK(steered.run().timeseries().rows() == rows);
        CHECK(steered.changes().size() == 1);
        steered.step(1);
        unchanged.step(1);
        CHECK(steered.steps() == 6);
        CHECK(steered.time() == steered.run().step_times().back());
        const bool acted = fingerprint(steered) != fingerprint(unchanged);
        const bool changed = fingerprint(steered) != before;
        CHECK(acted);
        CHECK(changed);
        // The run goes on, checked (energy balance included) every checks.interval steps.
        CHECK_NOTHROW(steered.step(30));
        CHECK(steered.failure().empty());
    }
}

TEST_CASE("a live gravity change doubles the external force at the next step and keeps the "
          "energy balance",
          "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    Session session(scene);
    const double weight = -9.81 * session.run().model().total_mass();
    session.step(100);
    CHECK(external_force_z(session.state()) == Approx(weight).epsilon(1e-12));
    const double work = session.state().external_work;
    session.set("load[0].acceleration", "[0.0, 0.0, -19.62]");
    CHECK(session.state().external_work == work); // no potential: nothing to book
    session.step(1);
    CHECK(external_force_z(session.state()) == Approx(2.0 * weight).epsilon(1e-12));
    CHECK_THAT(session.get("load[0].acceleration"), Contains("-19.62"));
    session.step(400);
    CHECK_NOTHROW(session.check());
    // The balance holds as well as that of the run without the change does.
    Session reference(scene);
    reference.step(501);
    INFO("error " << energy_error(session) << ", without the change " << energy_error(reference));
    CHECK(energy_error(session) < 2e-3);
    CHECK(energy_error(session) < 10.0 * energy_error(reference) + 1e-6);
}

TEST_CASE("a live damping change dissipates from the next step on and keeps the energy balance",
          "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    Session session(scene);
    session.step(100);
    CHECK(session.state().dissipated == 0.0);
    session.set("damping.mass", "2.0");
    CHECK(session.get("damping.mass") == "2.0");
    session.step(1);
    const double first = session.state().dissipated;
    CHECK(first > 0.0);
    session.step(400);
    CHECK(session.state().dissipated > first);
    CHECK_NOTHROW(session.check());
    CHECK(energy_error(session) < 2e-3);
}

TEST_CASE("a live contact stiffness change books its energy jump as external work", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    Session session(scene);
    session.step(10);
    const Energies before = energies(session.run().model(), session.state());
    REQUIRE(before.contact > 0.0);
    session.set("contact.stiffness", "1.0e8");
    const Energies after = energies(session.run().model(), session.state());
    CHECK(after.contact != before.contact);
    CHECK(after.external_work - before.external_work ==
          Approx(after.contact - before.contact).epsilon(1e-9));
    // The balance (kinetic + strain + contact - external work + dissipated) does not jump.
    CHECK(after.balance() == Approx(before.balance()).margin(1e-12 * after.contact));
    CHECK(session.run().settings().dt < session.run().step_times()[1]); // the step shrank
}

TEST_CASE("a time.safety change retimes the run: time, end and samples stay right", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    Session session(scene, {"output.interval=0.01"}, 0.2);
    const double dt = session.settings().dt;
    session.step(37);
    const double t = session.time();
    session.set("time.safety", "0.45");
    const double new_dt = session.settings().dt;
    CHECK(new_dt == Approx(0.5 * dt).epsilon(1e-12));
    session.step(3);
    CHECK(session.time() == Approx(t + 3 * new_dt).epsilon(1e-12));
    session.advance_to(0.2);
    CHECK(session.time() >= 0.2 - 1e-9 * new_dt);
    CHECK(session.time() < 0.2 + new_dt);
    // Every sample is the first step end at or after its multiple of the interval.
    const Timeseries& timeseries = session.run().timeseries();
    for (std::size_t row = 1; row < timeseries.rows(); ++row) {
        const double sample = timeseries.row(row)[0];
        const double step = sample < t + 1e-12 ? dt : new_dt;
        INFO("row " << row << " at " << sample);
        CHECK(sample >= 0.01 * static_cast<double>(row) - 1e-6 * step);
        CHECK(sample < 0.01 * static_cast<double>(row) + step);
    }
    CHECK(timeseries.rows() == 21);
}

TEST_CASE("a material change rebuilds the model and carries the state over", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    Session session(scene);
    session.step(100);
    const State before = session.state();
    const double dt = session.settings().dt;
    REQUIRE(session.effect_of("material.young") == Effect::rebuild_keep_state);
    session.set("material.young", "4.0e7");
    const State& after = session.state();
    CHECK(after.step == before.step);
    CHECK(after.time == before.time);
    CHECK(after.position == before.position);
    CHECK(after.velocity == before.velocity);
    CHECK(after.director == before.director);
    CHECK(after.angular_velocity == before.angular_velocity);
    CHECK(session.run().model().material.young == 4.0e7);
    CHECK(session.settings().dt == Approx(0.5 * dt).epsilon(0.02)); // c ~ sqrt(E)
    CHECK(session.run().timeseries().rows() > 1);                   // records kept
    session.step(400);
    CHECK_NOTHROW(session.check());
    CHECK(energy_error(session) < 2e-3);
}

TEST_CASE("get returns the current value of a key as TOML text", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    Session session(scene);
    CHECK(session.get("damping.mass") == "0.5");
    CHECK(session.get("time.safety") == "0.90000000000000002"); // the registry default
    CHECK(session.get("checks.interval") == "10");
    CHECK(session.get("self_contact.enabled") == "true");
    CHECK(session.get("model.rotary_inertia_scaling") == "\"auto\"");
    CHECK(session.get("shell.translate") == "[0.0, 0.0, 0.0]");
    CHECK(session.get("shell.geometry") == "\"rectangle\""); // unbound: the default
    CHECK(session.get("load[2].pressure") == "-10.0");       // unbound: the file
    CHECK(session.get("contact.stiffness") == "10000000.0");
    CHECK(session.get("contact.distance").empty()); // derived, not given: none
    CHECK(session.get("camera.target").empty());
    session.set("damping.mass", "2.5");
    session.set("load[2].pressure", "-12.5");
    CHECK(session.get("damping.mass") == "2.5");
    CHECK(session.get("load[2].pressure") == "-12.5");
    CHECK_THROWS_WITH(session.get("damping.mas"), Contains("did you mean damping.mass"));
}

TEST_CASE("an invalid set throws the reader's message and changes nothing", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    Session session(scene);
    session.step(5);
    const State before = session.state();
    const double dt = session.settings().dt;
    // The same message as --set gives on the command line.
    std::string command_line_error;
    try {
        load_scene(scene, {"damping.mass=-1"});
    } catch (const InputError& error) {
        command_line_error = error.what();
    }
    REQUIRE_FALSE(command_line_error.empty());
    CHECK_THROWS_WITH(session.set("damping.mass", "-1"), command_line_error);
    CHECK_THROWS_AS(session.set("load[0].force", "[1, 2, 3]"), InputError); // not for gravity
    CHECK_THROWS_AS(session.set("load[1].ramp.end", "0.001"), InputError);  // before the ramp
    CHECK_THROWS_AS(session.set("time.safety", "3"), InputError);
    check_same_state(session.state(), before);
    CHECK(session.settings().dt == dt);
    CHECK(session.get("damping.mass") == "0.5");
    CHECK(session.changes().empty());
    session.step(1);
    CHECK(session.steps() == 6);
}

TEST_CASE("keys take the effect the registry gives them, and a [solid] scene restarts", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    Session session(scene);
    CHECK(session.effect_of("render.field") == Effect::display);
    CHECK(session.effect_of("camera.azimuth") == Effect::display);
    CHECK(session.effect_of("damping.mass") == Effect::live);
    CHECK(session.effect_of("material.density") == Effect::rebuild_keep_state);
    CHECK(session.effect_of("shell.spacing") == Effect::restart);
    CHECK(session.effect_of("load[0].type") == Effect::restart);
    CHECK(session.effect_of("load[6].acceleration") == Effect::restart); // a new entry
    Session solid(std::string(HMPS_SOURCE_DIR) + "/scenes/thick_block.toml");
    CHECK(solid.effect_of("render.field") == Effect::display);
    CHECK(solid.effect_of("checks.interval") == Effect::restart);
    CHECK(solid.effect_of("material.young") == Effect::restart);
    solid.step(3);
    solid.set("checks.interval", "5");
    CHECK(solid.steps() == 0);
    CHECK(solid.settings().check_interval == 5);
}

TEST_CASE("a steered run replayed from its changes.jsonl is the same bit for bit", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("steered.toml");
    write_text(scene, steered_scene);
    const std::string first = directory.file("first"), second = directory.file("second");
    State final_state;
    {
        Session steered(scene);
        steered.advance_to(0.005);
        steered.set("load[0].acceleration", "[0.0, 0.0, -19.62]");
        steered.set("render.field", "von_mises");
        steered.step(7);
        steered.set("damping.mass", "3.0");
        steered.set("time.safety", "0.6");
        steered.step(11);
        steered.set("material.young", "2.0e7");
        steered.step(4);
        steered.set("contact.friction", "0.1");
        steered.set("load[1].ramp.start", "0.03");
        steered.advance_to(steered.end_time());
        std::filesystem::create_directories(first);
        steered.write_run_outputs(first);
        final_state = steered.state();
        CHECK(steered.changes().size() == 7);
    }
    const std::vector<ParameterChange> changes = read_changes(first + "/changes.jsonl");
    REQUIRE(changes.size() == 7);
    CHECK(changes[0].key == "load[0].acceleration");
    CHECK(changes[4].effect == Effect::rebuild_keep_state);
    Session replayed(scene);
    replayed.replay(changes, first + "/changes.jsonl");
    replayed.advance_to(replayed.end_time()); // one call: it stops at each change's step
    std::filesystem::create_directories(second);
    replayed.write_run_outputs(second);
    check_same_state(replayed.state(), final_state);
    CHECK(read_text(second + "/timeseries.csv") == read_text(first + "/timeseries.csv"));
    CHECK(read_text(second + "/changes.jsonl") == read_text(first + "/changes.jsonl"));

    // The command line, on one thread and on three, makes the same run.
    for (const char* threads : {"1", "3"}) {
        INFO("--threads " << threads);
        const std::string third = directory.file(std::string("third") + threads);
        const CommandResult result = run_hmps({"run", scene, "--replay", first + "/changes.jsonl",
                                               "--threads", threads, "--out", third, "-q"});
        INFO(result.err);
        REQUIRE(result.exit_code == 0);
        CHECK(read_text(third + "/timeseries.csv") == read_text(first + "/timeseries.csv"));
        CHECK(read_text(third + "/changes.jsonl") == read_text(first + "/changes.jsonl"));
    }
}
TEST_CASE("a reset is logged and replayed", "[live]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    Session steered(scene, {}, 0.05);
    steered.step(20);
    steered.set("load[0].acceleration", "[0.0, 0.0, -5.0]");
    steered.step(10);
    steered.reset();
    steered.step(15);
    steered.set("damping.mass", "1.0");
    steered.advance_to(0.05);
    REQUIRE(steered.changes().size() == 3);
    CHECK(steered.changes()[1].reset);
    CHECK_THAT(changes_jsonl(steered.changes()), Contains("\"action\": \"reset\""));
    const std::string log = directory.file("changes.jsonl");
    write_text(log, changes_jsonl(steered.changes()));
    Session replayed(scene, {}, 0.05);
    replayed.replay(read_changes(log), log);
    replayed.advance_to(0.05);
    check_same_state(replayed.state(), steered.state());
    CHECK(changes_jsonl(replayed.changes()) == changes_jsonl(steered.changes()));
}

TEST_CASE("a bad changes file is refused with file:line", "[live][errors]") {
    ScratchDirectory directory;
    const std::string scene = directory.file("hanging.toml");
    write_text(scene, hanging_scene);
    const std::string log = directory.file("changes.jsonl");
    const std::string good = "{\"step\": 3, \"time\": 0.1, \"key\": \"damping.mass\", "
                             "\"value\": \"1.0\", \"effect\": \"live\"}\n";
    const auto error_of = [&](const std::string& text) {
        write_text(log, text);
        try {
            read_changes(log);
        } catch (const InputError& error) {
            return std::string(error.what());
        }
        return std::string();
    };
    CHECK_THAT(error_of(good + "{\"step\": 3, \"key\": \"damping.mass\"\n"),
               StartsWith(log + ":2: expected ',' or '}'"));
    CHECK_THAT(error_of("not json\n"), StartsWith(log + ":1: expected '{'"));
    CHECK_THAT(error_of("{\"step\": 1, \"key\": \"a\", \"value\": \"1\", \"colour\": \"red\"}"),
               StartsWith(log + ":1: unknown member \"colour\""));
    CHECK_THAT(error_of("{\"step\": 1, \"value\": \"1\"}"),
               StartsWith(log + ":1: missing \"key\""));
    CHECK_THAT(error_of("{\"step\": -1, \"key\": \"a\", \"value\": \"1\"}"),
               StartsWith(log + ":1: \"step\": -1 is not a step count"));
    CHECK_THAT(error_of("{\"step\": 1.5, \"key\": \"a\", \"value\": \"1\"}"),
               StartsWith(log + ":1: \"step\": 1.5 is not a step count"));
    CHECK_THAT(error_of("{\"step\": 1, \"key\": \"a\", \"value\": 1}"),
               StartsWith(log + ":1: \"value\" must be a string"));
    CHECK_THAT(error_of("{\"step\": 1, \"key\": \"a\", \"value\": \"1\", \"effect\": \"soon\"}"),
               StartsWith(log + ":1: \"effect\": \"soon\" is not one of"));
    CHECK_THAT(error_of(good + "\n{\"step\": 2, \"key\": \"damping.mass\", \"value\": \"2\"}"),
               StartsWith(log + ":3: step 2 comes before the previous change's 3"));
    CHECK_THAT(error_of("{\"step\": 1, \"action\": \"undo\"}"),
               StartsWith(log + ":1: \"action\": \"undo\" is not \"reset\""));
    CHECK(error_of("").empty()); // no changes
    CHECK_THROWS_WITH(
        read_changes(directory.file("missing.jsonl")),
        StartsWith(directory.file("missing.jsonl") + ": cannot read the changes file"));

    // A change the scene refuses names the line too, when the replay reaches it.
    write_text(log, good + "{\"step\": 5, \"key\": \"damping.mass\", \"value\": \"-2\"}\n");
    Session session(scene);
    session.replay(read_changes(log), log);
    CHECK_THROWS_WITH(session.step(10), StartsWith(log + ":2: ") && Contains("damping.mass") &&
                                            Contains("out of range"));
    CHECK(session.steps() == 5);
    CHECK(session.get("damping.mass") == "1.0");

    const CommandResult result =
        run_hmps({"run", scene, "--replay", log, "--out", directory.file("out"), "-q"});
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.err, StartsWith("hmps: error: " + log + ":2: "));
}
