// The simulation thread of `hmps serve` (app/simulation_host.hpp) on a coarse cantilever:
// commands in order, exact steps, pause, live edits and restarts through the thread, pacing
// and re-sync on a fake clock, the movie's schedule and its bounded queue, the grab, failures
// and a prompt stop.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/session.hpp"
#include "app/simulation_host.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

using namespace hmps;
using namespace hmps::serve;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

Session coarse_session(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(), "shell.spacing=1");
    return Session(cantilever_path, overrides, 1.0);
}

// A clock the test moves by hand.
struct FakeClock {
    std::atomic<double> now{0.0};
    SimulationHost::Clock clock() {
        return [this] { return now.load(); };
    }
};

long long steps_of(SimulationHost& host) {
    long long steps = 0;
    host.call([&](Session& session) { steps = session.steps(); }).get();
    return steps;
}

// Polls (through the thread) until the session reaches the step; false after 20 s.
bool reaches(SimulationHost& host, long long step) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < give_up) {
        if (steps_of(host) >= step) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

// Waits for a movie frame; nullptr after 20 s.
std::shared_ptr<const DisplaySnapshot> wait_movie_frame(SimulationHost& host) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < give_up) {
        if (auto frame = host.next_movie_frame()) return frame;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return nullptr;
}

// A surface triangle at the master, weights 1/3.
PointerSpring spring_at(const Model& model, int master, std::array<double, 3> target) {
    for (std::size_t t = 0; t < model.surface_triangles.size(); t += 3)
        for (int c = 0; c < 3; ++c)
            if (model.surface_triangles[t + c] == master)
                return {{model.surface_triangles[t], model.surface_triangles[t + 1],
                         model.surface_triangles[t + 2]},
                        {1.0 / 3, 1.0 / 3, 1.0 / 3},
                        target,
                        1.0};
    throw std::logic_error("no triangle at the master");
}

} // namespace

TEST_CASE("the host applies commands in order and steps exactly", "[serve][simulation_host]") {
    Session session = coarse_session();
    std::atomic<int> published{0};
    SimulationHost host(session, [&] { ++published; });
    REQUIRE(host.latest());
    CHECK(host.latest()->state.step == 0);
    CHECK_FALSE(host.latest()->running);
    host.start();
    std::vector<long long> seen;
    host.step(5);
    auto first = host.call([&](Session& s) { seen.push_back(s.steps()); });
    host.step(7);
    auto second = host.call([&](Session& s) { seen.push_back(s.steps()); });
    host.step(1);
    auto third = host.call([&](Session& s) { seen.push_back(s.steps()); });
    third.get();
    first.get();
    second.get();
    CHECK(seen == std::vector<long long>{5, 12, 13});
    // A paused host steps no more.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK(steps_of(host) == 13);
    CHECK(host.latest()->state.step == 13);
    CHECK(host.latest()->info.step == 13);
    CHECK(published > 3);
    // An exception from call() reaches its future.
    auto failing = host.call([](Session&) { throw std::runtime_error("from call"); });
    CHECK_THROWS_WITH(failing.get(), "from call");
    host.stop();
    CHECK(session.steps() == 13); // the session is the caller's again
}

TEST_CASE("live edits, rebuilds and restarts through the host", "[serve][simulation_host]") {
    Session session = coarse_session();
    SimulationHost host(session);
    host.start();
    host.step(20);
    State before;
    host.call([&](Session& s) { before = s.state(); }).get();
    const std::shared_ptr<const Model> model_before = host.latest()->model;
    SECTION("a live key keeps the motion bit for bit and the model pointer changes") {
        CHECK(host.set("damping.mass", "0.5").get() == "");
        State after;
        host.call([&](Session& s) { after = s.state(); }).get();
        CHECK(after.position == before.position);
        CHECK(after.velocity == before.velocity);
        CHECK(after.step == 20);
        const auto snapshot = host.latest();
        CHECK(snapshot->model != model_before);
        CHECK(snapshot->model->options.damping.mass == 0.5);
        // Without a change the model is shared, not copied.
        host.step(1);
        CHECK(steps_of(host) == 21);
        CHECK(host.latest()->model == snapshot->model);
    }
    SECTION("a rebuild-keep-state key keeps the state") {
        CHECK(host.set("material.young", "2e6").get() == "");
        State after;
        host.call([&](Session& s) { after = s.state(); }).get();
        CHECK(after.position == before.position);
        CHECK(after.velocity == before.velocity);
        CHECK(host.latest()->model->material.young == 2e6);
    }
    SECTION("a restart key starts over at t = 0") {
        CHECK(host.set("shell.spacing", "2").get() == "");
        CHECK(steps_of(host) == 0);
        CHECK(host.latest()->state.time == 0.0);
        CHECK(host.latest()->model->masters == 6 * 6);
    }
    SECTION("an invalid value gets the scene reader's message and changes nothing") {
        std::string expected;
        Session twin = coarse_session();
        try {
            twin.set("damping.mass", "-1");
        } catch (const InputError& error) {
            expected = error.what();
        }
        REQUIRE_FALSE(expected.empty());
        CHECK(host.set("damping.mass", "-1").get() == expected);
        CHECK(host.set("damping.mas", "1").get() != "");
        CHECK(steps_of(host) == 20);
        CHECK(host.latest()->model == model_before);
    }
    SECTION("reset goes back to t = 0, paused") {
        host.resume();
        host.reset();
        CHECK(steps_of(host) == 0);
        CHECK_FALSE(host.latest()->running);
    }
}

TEST_CASE("running, simulated time follows the clock times the time scale; pause holds it",
          "[serve][simulation_host]") {
    Session session = coarse_session();
    FakeClock fake;
    SimulationHost host(session, {}, fake.clock());
    const double dt = session.settings().dt;
    const auto step_at = [&](double time) { return session.record().steps_to_reach(time); };
    // steps_to_reach only reads the schedule, which the paced steps do not change.
    host.set_time_scale(2.0);
    host.start();
    host.resume();
    steps_of(host); // resumed before the clock moves
    // 1/16 s of wall time at a time (exact in binary, and never 0.1 s behind): 0.125 s of
    // simulated time each.
    for (int k = 1; k <= 8; ++k) {
        fake.now = fake.now + 0.0625;
        REQUIRE(reaches(host, step_at(0.125 * k)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    const long long paced = steps_of(host);
    CHECK(paced == step_at(1.0)); // the first step at or after 2 x 0.5 s
    CHECK(paced * dt == Approx(1.0).margin(dt));

    SECTION("pause holds the time") {
        host.pause();
        CHECK(steps_of(host) == paced);
        fake.now = fake.now + 0.05;
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        CHECK(steps_of(host) == paced);
        CHECK_FALSE(host.latest()->running);
        CHECK(host.latest()->achieved_speed == 0.0);
    }
    SECTION("more than 0.1 s behind, it re-syncs instead of catching up") {
        fake.now = fake.now + 1.0; // a stall of 1 s
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        CHECK(steps_of(host) == paced); // the lost second is not stepped
        double time = 0;
        host.call([&](Session& s) { time = s.time(); }).get();
        fake.now = fake.now + 0.0625;
        REQUIRE(reaches(host, paced + 1));
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        CHECK(steps_of(host) == paced + steps_to_reach(0.125, dt)); // 2 x 1/16 s from there
        CHECK(host.latest()->time_scale == 2.0);
    }
}

TEST_CASE("the achieved speed is simulated time over wall time", "[serve][simulation_host]") {
    Session session = coarse_session();
    FakeClock fake;
    SimulationHost host(session, {}, fake.clock());
    host.start();
    host.resume();
    steps_of(host); // resumed before the clock moves
    // 1/16 s of wall time at a time, each reached before the next: speed 1.
    for (int k = 1; k <= 16; ++k) {
        fake.now = fake.now + 0.0625;
        REQUIRE(reaches(host, session.record().steps_to_reach(0.0625 * k)));
    }
    fake.now = fake.now + 1.0 / 30; // a publish after this chunk (60 Hz at most)
    host.request_snapshot();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double speed = host.latest()->achieved_speed;
    INFO("achieved speed " << speed);
    CHECK(speed > 0.5);
    CHECK(speed < 1.5);
}

TEST_CASE("recording stops at every movie frame time and throttles the simulation",
          "[serve][simulation_host]") {
    Session session = coarse_session();
    const double dt = session.settings().dt;
    SimulationHost host(session);
    host.start();
    host.step(3); // the movie starts at the time it is asked for
    const double interval = 0.5 / 10.0;
    host.start_recording(10.0, 0.5); // a frame every 0.05 s of simulated time
    const auto frame_0 = wait_movie_frame(host);
    REQUIRE(frame_0);
    CHECK(frame_0->state.step == 3);
    const double start = frame_0->state.time;
    const long long end_step = 3 + 40;
    // Frame k: the first step at or after start + k interval, up to the last step.
    std::vector<long long> expected;
    for (long long k = 1;; ++k) {
        const long long step = steps_to_reach(start + static_cast<double>(k) * interval, dt);
        if (step > end_step) break;
        expected.push_back(step);
    }
    INFO("dt " << dt << " s, " << expected.size() << " frames expected");
    REQUIRE(expected.size() > 5);
    host.step(40);
    // Nobody takes frames: the host waits with 4 queued, short of the step command's end.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto blocked = host.latest();
    CHECK(blocked->recorded_frames == 5); // frame 0 and the 4 queued
    CHECK(blocked->recording);
    CHECK(blocked->state.step <= expected[4]);
    std::vector<long long> frame_steps;
    while (frame_steps.size() < expected.size()) {
        const auto frame = wait_movie_frame(host);
        REQUIRE(frame);
        frame_steps.push_back(frame->state.step);
    }
    CHECK(frame_steps == expected);
    CHECK(steps_of(host) == end_step);
    CHECK_FALSE(host.next_movie_frame());
    host.stop_recording();
    host.step(10);
    CHECK(steps_of(host) == end_step + 10);
    CHECK_FALSE(host.next_movie_frame());
    CHECK_FALSE(host.latest()->recording);
}

TEST_CASE("a paused recording records nothing new", "[serve][simulation_host]") {
    Session session = coarse_session();
    SimulationHost host(session);
    host.start();
    host.start_recording(30.0, 1.0);
    REQUIRE(wait_movie_frame(host));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK_FALSE(host.next_movie_frame());
    CHECK(steps_of(host) == 0);
}

TEST_CASE("a grab through the host pulls the probe and shows its line",
          "[serve][simulation_host]") {
    Session session = coarse_session();
    const int tip = session.run().probes()[0].master;
    const double tip_z = session.state().position[3 * tip + 2];
    std::array<double, 3> target = {10.0, 5.0, tip_z + 2.0};
    const PointerSpring spring = spring_at(session.run().model(), tip, target);
    SimulationHost host(session);
    host.start();
    host.grab(spring);
    host.step(100);
    REQUIRE(steps_of(host) == 100);
    auto snapshot = host.latest();
    REQUIRE(snapshot->grab);
    CHECK(snapshot->grab->target == target);
    const double pulled = snapshot->state.position[3 * tip + 2] - tip_z;
    INFO("tip pulled up by " << pulled << " m");
    CHECK(pulled > 0.05);
    CHECK(snapshot->grab->point[2] > tip_z + 0.05);
    // A new target moves it; a release ends it.
    target[2] = tip_z - 2.0;
    host.move_grab(target);
    host.step(200);
    REQUIRE(steps_of(host) == 300);
    snapshot = host.latest();
    REQUIRE(snapshot->grab);
    CHECK(snapshot->grab->target == target);
    CHECK(snapshot->state.position[3 * tip + 2] < tip_z + pulled);
    host.set_grab_stiffness(2.0);
    double stiffness = 0;
    host.call([&](Session& s) { stiffness = s.run().pointer_spring()->spring.stiffness; }).get();
    CHECK(stiffness == 2.0);
    host.release_grab();
    host.step(1);
    REQUIRE(steps_of(host) == 301);
    CHECK_FALSE(host.latest()->grab);
    bool held = true;
    host.call([&](Session& s) { held = s.run().pointer_spring().has_value(); }).get();
    CHECK_FALSE(held);
    // A pick that does not fit the model is ignored.
    PointerSpring stale = spring;
    stale.masters[0] = 100000;
    host.grab(stale);
    host.step(1);
    REQUIRE(steps_of(host) == 302);
    CHECK_FALSE(host.latest()->grab);
}

TEST_CASE("a numerical failure stops the host with the failing state on show",
          "[serve][simulation_host][errors]") {
    Session session = coarse_session({"model.theta_max=0.01", "initial.amplitude=1"});
    SimulationHost host(session);
    host.start();
    host.step(100000);
    std::string failure;
    host.call([&](Session& s) { failure = s.failure(); }).get();
    CHECK_THAT(failure, Contains("model.theta_max"));
    const auto snapshot = host.latest();
    CHECK(snapshot->failure == failure);
    CHECK(snapshot->state.step < 100000);
    host.resume();
    host.step(5); // refused, without stepping
    CHECK(steps_of(host) == snapshot->state.step);
    host.reset();
    CHECK(steps_of(host) == 0);
    INFO("after reset: " << host.latest()->failure << " at step " << host.latest()->state.step);
    CHECK(host.latest()->failure.empty());
}

TEST_CASE("stop() joins within a chunk, even in the middle of a long step command",
          "[serve][simulation_host]") {
    Session session = coarse_session();
    SimulationHost host(session);
    host.start();
    host.step(1'000'000'000);
    auto never = host.call([](Session&) {});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto start = std::chrono::steady_clock::now();
    host.stop();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("SimulationHost::stop() took %.2f ms\n", 1e3 * seconds);
    CHECK(session.steps() > 0);
    CHECK(session.steps() < 1'000'000'000);
    CHECK_THROWS_AS(never.get(), std::future_error); // dropped, not hanging
    CHECK_NOTHROW(session.step(1));                  // the caller's again
}
