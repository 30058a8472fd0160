// Prescribed motion: a strip pulled at one end reacts with its static axial stiffness, a
// moving pin carries a free plate rigidly, paths have no drift, the reaction's work keeps
// the energy balance, and bad specs are rejected.
#include "engine/prescribed_motion.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <cstring>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;

namespace {

constexpr double young = 1.0e6, thickness = 0.05, width = 0.25, length = 1.0;

ShellGeometry strip_geometry() {
    return make_rectangle({length, width, 0.125});
}

// Pinned at x = 0, the x = L edge pulled along x at `speed` after a 0.5 s ramp (nu = 0, so
// the free edges contract freely and the axial stiffness is E h b / L).
Model pulled_strip(double speed, double stop = -1.0, bool hold = false) {
    const ShellGeometry g = strip_geometry();
    ModelSettings settings;
    settings.thickness = thickness;
    settings.material = {young, 0.0, 1000.0};
    settings.rotations = Rotations::finite;
    settings.rotary_inertia_scaling = true;
    settings.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        settings.support[i] = Support::pin;
    PrescribedMotionSpec pull;
    pull.masters = select_edge(g, Edge::x_max);
    pull.velocity[0] = speed;
    pull.ramp = {0.0, 0.5};
    pull.stop = stop;
    pull.hold_director = hold;
    settings.prescribed = {pull};
    return build_model(g, settings);
}

} // namespace

TEST_CASE("the travel of a prescribed path is the integral of its velocity factor",
          "[prescribed]") {
    PrescribedMotionSpec spec;
    spec.ramp = {1.0, 2.0};
    spec.stop = 5.0;
    CHECK(spec.travel(0.5) == 0.0);
    CHECK(spec.travel(2.0) == Approx(0.25)); // (1 s)^2 / (2 * 2 s)
    CHECK(spec.travel(4.0) == Approx(2.0));  // 1 s of ramp (area 1) then 1 s at full speed
    CHECK(spec.travel(9.0) == Approx(3.0));  // stopped at 5 s
    CHECK(spec.speed(2.0) == Approx(0.5));
    CHECK(spec.speed(5.0) == 0.0);
    spec.ramp = {0.0, 0.0};
    spec.stop = -1.0;
    CHECK(spec.travel(3.0) == Approx(3.0));
}

TEST_CASE("a slowly pulled strip reacts with its axial stiffness E h b / L, energy balanced",
          "[prescribed]") {
    const double speed = 1e-3;
    const Model model = pulled_strip(speed);
    State state = make_rest_state(model);
    const double dt = 0.9 * stable_time_step(model);
    double worst = 0.0;
    while (state.time < 1.5) {
        step(model, state, dt);
        const Energies e = energies(model, state);
        worst = std::max(worst, std::fabs(e.balance()));
    }
    const double stretch = speed * model.prescribed[0].travel(state.time);
    double reaction[3];
    prescribed_reaction(model, state, 0, reaction);
    CHECK(reaction[0] == Approx(young * thickness * width / length * stretch).epsilon(0.01));
    CHECK(std::fabs(reaction[1]) < 1e-6 * reaction[0]);
    CHECK(std::fabs(reaction[2]) < 1e-6 * reaction[0]);
    const Energies e = energies(model, state);
    CHECK(e.strain() == Approx(0.5 * reaction[0] * stretch).epsilon(0.01));
    CHECK(e.external_work == Approx(e.total()).epsilon(1e-3));
    CHECK(worst < 1e-4 * e.external_work);
    // The pulled masters are exactly on their path, whatever the number of steps.
    for (int i : model.prescribed[0].masters)
        CHECK(state.position[3 * i] == model.reference_position[3 * i] + stretch);
}

TEST_CASE("a prescribed path stops without drift, and a moving clamp holds its director",
          "[prescribed]") {
    const Model model = pulled_strip(1e-3, 0.8, true);
    State state = make_rest_state(model);
    const double dt = 0.9 * stable_time_step(model);
    for (int n = 0; n < 400; ++n)
        step(model, state, dt);
    const double stretch = 1e-3 * model.prescribed[0].travel(0.8);
    for (int i : model.prescribed[0].masters) {
        CHECK(state.position[3 * i] == model.reference_position[3 * i] + stretch);
        CHECK(state.velocity[3 * i] == 0.0);
        CHECK(std::memcmp(&state.director[3 * i], &model.reference_director[3 * i],
                          3 * sizeof(double)) == 0);
        CHECK(model.inverse_rotary_inertia[i] == 0.0);
    }
    CHECK(std::fabs(energies(model, state).balance()) < 1e-4 * state.external_work);
}

TEST_CASE("a moving pin carries a free plate along rigidly", "[prescribed]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const ShellGeometry g = make_rectangle({1.0, 1.0, 0.125});
        ModelSettings settings;
        settings.thickness = 0.05;
        settings.material = {1.0e6, 0.3, 1000.0};
        settings.rotations = rotations;
        const double velocity[3] = {0.2, -0.1, 0.3};
        PrescribedMotionSpec pin;
        const double corner[3] = {0, 0, 0};
        pin.masters = {0};
        std::copy_n(velocity, 3, pin.velocity);
        settings.prescribed = {pin};
        const Model model = build_model(g, settings);
        CHECK(nearest_master(model, corner) == 0);
        State state = make_rest_state(model);
        set_uniform_velocity(model, state, velocity);
        const double kinetic = energies(model, state).kinetic();
        const double dt = 0.9 * stable_time_step(model);
        for (int n = 0; n < 1000; ++n)
            step(model, state, dt);
        const Energies e = energies(model, state);
        CHECK(e.strain() < 1e-20 * kinetic);
        CHECK(e.kinetic() == Approx(kinetic).epsilon(1e-12));
        CHECK(std::fabs(e.balance() - kinetic) < 1e-12 * kinetic);
        const int far = nearest_master(model, std::array<double, 3>{1, 1, 0}.data());
        for (int k = 0; k < 3; ++k)
            CHECK(state.position[3 * far + k] - model.reference_position[3 * far + k] ==
                  Approx(velocity[k] * state.time).epsilon(1e-9));
    }
}

TEST_CASE("prescribed runs are bit-identical on 1 and 2 threads", "[prescribed][determinism]") {
    const Model model = pulled_strip(1e-2);
    const double dt = 0.9 * stable_time_step(model);
    const auto run = [&](int threads) {
        omp_set_num_threads(threads);
        State state = make_rest_state(model);
        for (int n = 0; n < 300; ++n)
            step(model, state, dt);
        return state;
    };
    const State one = run(1), two = run(2);
    omp_set_num_threads(omp_get_num_procs());
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.velocity, two.velocity));
    CHECK(one.external_work == two.external_work);
}

TEST_CASE("prescribed motion costs nothing without it and rejects bad specs", "[prescribed]") {
    const ShellGeometry g = strip_geometry();
    ModelSettings settings;
    settings.thickness = thickness;
    settings.material = {young, 0.3, 1000.0};
    CHECK(build_model(g, settings).bare_kernel());
    CHECK_FALSE(pulled_strip(1e-3).bare_kernel());
    const auto message = [&](PrescribedMotionSpec spec, std::vector<Support> support = {}) {
        ModelSettings bad = settings;
        bad.support = support;
        bad.prescribed = {spec};
        try {
            build_model(g, bad);
        } catch (const std::invalid_argument& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    PrescribedMotionSpec good;
    good.masters = {3};
    CHECK(message(good) == "no error");
    PrescribedMotionSpec spec = good;
    spec.masters.clear();
    CHECK_THAT(message(spec), Catch::Contains("selects no master"));
    spec.masters = {g.masters()};
    CHECK_THAT(message(spec), Catch::Contains("out of range"));
    spec.masters = {-1};
    CHECK_THAT(message(spec), Catch::Contains("out of range"));
    spec = good;
    spec.ramp = {2.0, 1.0};
    spec.stop = 1.0;
    CHECK_THAT(message(spec), Catch::Contains("stop"));
    spec.ramp = {-1.0, 0.0};
    spec.stop = -1.0;
    CHECK_THAT(message(spec), Catch::Contains("ramp"));
    std::vector<Support> clamped(g.masters(), Support::free);
    clamped[3] = Support::clamp;
    CHECK_THAT(message(good, clamped), Catch::Contains("clamped"));
    ModelSettings twice = settings;
    twice.prescribed = {good, good};
    CHECK_THROWS_AS(build_model(g, twice), std::invalid_argument);
}
