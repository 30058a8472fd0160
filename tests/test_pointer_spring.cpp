// The grab's pointer spring (engine/pointer_spring.hpp, design/SERVE.md §4.8) on the seed's
// cantilever at a coarse spacing: its constants, the cap, fixed masters, the energy balance
// with a moving target, and a run that never held one or let it go.
#include "app_test_support.hpp"

#include "app/run.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"

#include "engine/diagnostics.hpp"
#include "engine/integrator.hpp"
#include "engine/pointer_spring.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

Run coarse_cantilever_run(std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.begin(), "shell.spacing=1");
    Setup setup = build_setup(
        load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml", overrides));
    RunSettings settings;
    settings.dt = setup.dt;
    settings.output_interval = 0.1;
    return Run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
}

// A surface triangle with the given master as a corner, its centroid the attachment point.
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

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// |kinetic + strain - external work + dissipated - its value at t = 0| over the run's energy
// scale (the largest of the initial energy and the work terms).
double balance_error(const Run& run) {
    const Energies e = energies(run.model(), run.state());
    return run.energy_error(e);
}

} // namespace

TEST_CASE("the pointer spring's constants: omega dt = 0.05 on the attached mass, critically "
          "damped, the cap",
          "[pointer_spring]") {
    const Run run = coarse_cantilever_run();
    const Model& model = run.model();
    const int tip = run.probes()[0].master;
    PointerSpring spring = spring_at(model, tip, {0, 0, 0});
    const double dt = run.settings().dt;
    const PointerSpringConstants constants = pointer_spring_constants(model, spring, dt);
    double mass = 0;
    for (int m = 0; m < 3; ++m)
        mass += model.mass[spring.masters[m]] / 3;
    CHECK(constants.mass == Approx(mass).epsilon(1e-14));
    CHECK(std::sqrt(constants.stiffness / constants.mass) * dt == Approx(0.05).epsilon(1e-12));
    CHECK(constants.damping == Approx(2 * std::sqrt(constants.stiffness * mass)).epsilon(1e-12));
    // 20 m_a g is more than E h / (1 - nu^2) dx / 10 = 1e6 2 / 0.84 1 / 10 here...
    const double membrane_cap = 0.1 * 2.0e6 / (1 - 0.16) * 1.0;
    CHECK(20 * 9.81 * mass > membrane_cap);
    CHECK(constants.max_force == Approx(20 * 9.81 * mass).epsilon(1e-12));
    // ...and less in a sheet 100 times lighter.
    const Run light = coarse_cantilever_run({"material.density=10"});
    CHECK(pointer_spring_constants(light.model(), spring, light.settings().dt).max_force ==
          Approx(membrane_cap).epsilon(1e-12));
    spring.stiffness = 4;
    CHECK(pointer_spring_constants(model, spring, dt).stiffness ==
          Approx(4 * constants.stiffness).epsilon(1e-14));
    CHECK(pointer_spring_constants(model, spring, dt).damping ==
          Approx(2 * constants.damping).epsilon(1e-14));
}

TEST_CASE("a far target pulls with the capped force, shared as w F by the free masters",
          "[pointer_spring]") {
    const Run run = coarse_cantilever_run();
    const Model& model = run.model();
    const double dt = run.settings().dt;
    // A triangle on the clamped edge x = 0: its clamped corners get nothing.
    int clamped = -1;
    for (int i = 0; i < model.masters && clamped < 0; ++i)
        if (model.support[i] == Support::clamp) clamped = i;
    REQUIRE(clamped >= 0);
    PointerSpring spring = spring_at(model, clamped, {0, 0, 1.0e6});
    spring.weights = {0.5, 0.3, 0.2};
    State state = make_rest_state(model);
    const State before = state;
    HeldPointerSpring held = hold_pointer_spring(state, spring);
    apply_pointer_spring(model, state, held, dt);
    const PointerSpringConstants constants = pointer_spring_constants(model, spring, dt);
    CHECK(std::hypot(held.force[0], held.force[1], held.force[2]) ==
          Approx(constants.max_force).epsilon(1e-12));
    CHECK(held.force[2] > 0.999 * constants.max_force); // towards the target, above
    int free_corners = 0;
    for (int m = 0; m < 3; ++m) {
        const int i = spring.masters[m];
        for (int c = 0; c < 3; ++c) {
            const double added = state.force[3 * i + c] - before.force[3 * i + c];
            if (model.support[i] == Support::free)
                CHECK(added == Approx(spring.weights[m] * held.force[c]).margin(1e-9));
            else
                CHECK(added == 0.0);
        }
        free_corners += model.support[i] == Support::free;
    }
    CHECK(free_corners >= 1);
    CHECK(free_corners < 3);
    // At rest no work is done; withdrawing restores the forces.
    CHECK(state.external_work == 0.0);
    withdraw_pointer_spring(model, state, held);
    for (std::size_t k = 0; k < state.force.size(); ++k)
        CHECK(state.force[k] == Approx(before.force[k]).margin(1e-9));
    CHECK(held.force == std::array<double, 3>{});
}

TEST_CASE("a pointer spring that does not fit the model is refused", "[pointer_spring][errors]") {
    const Run run = coarse_cantilever_run();
    const Model& model = run.model();
    const PointerSpring good = spring_at(model, run.probes()[0].master, {10, 5, 0});
    CHECK_NOTHROW(check_pointer_spring(model, good));
    const auto message = [&](auto edit) {
        PointerSpring spring = good;
        edit(spring);
        try {
            check_pointer_spring(model, spring);
        } catch (const std::invalid_argument& error) {
            return std::string(error.what());
        }
        return std::string("accepted");
    };
    CHECK_THAT(message([&](PointerSpring& s) { s.masters[1] = model.masters; }),
               Contains("out of range"));
    CHECK_THAT(message([](PointerSpring& s) { s.masters[2] = s.masters[0]; }),
               Contains("given twice"));
    CHECK_THAT(message([](PointerSpring& s) { s.weights = {0.5, 0.5, 0.5}; }), Contains("sum to"));
    CHECK_THAT(message([](PointerSpring& s) { s.weights = {1.5, -0.5, 0}; }), Contains(">= 0"));
    CHECK_THAT(message([](PointerSpring& s) { s.target[0] = NAN; }), Contains("not finite"));
    CHECK_THAT(message([](PointerSpring& s) { s.stiffness = 0; }), Contains("stiffness"));
    std::array<int, 3> clamped{};
    int found = 0;
    for (int i = 0; i < model.masters && found < 3; ++i)
        if (model.support[i] == Support::clamp) clamped[found++] = i;
    CHECK_THAT(message([&](PointerSpring& s) { s.masters = clamped; }), Contains("fixed"));
    Run other = coarse_cantilever_run();
    PointerSpring bad = good;
    bad.masters[0] = -1;
    CHECK_THROWS_AS(other.set_pointer_spring(bad), std::invalid_argument);
    CHECK_FALSE(other.pointer_spring());
}

TEST_CASE("a grab pulling the tip up with a moving target keeps the energy balance",
          "[pointer_spring][conservation]") {
    Run run = coarse_cantilever_run();
    const int tip = run.probes()[0].master;
    const double dt = run.settings().dt;
    PointerSpring spring = spring_at(run.model(), tip, {});
    const std::array<double, 3> start = attachment_point(run.state(), spring);
    // The target rises at 0.5 m/s for 2 s, then stays; the spring follows it and the
    // cantilever bends up under it.
    const auto target_at = [&](double t) {
        return std::array<double, 3>{start[0], start[1], start[2] + 0.5 * std::min(t, 2.0)};
    };
    spring.target = target_at(0);
    run.set_pointer_spring(spring);
    while (run.state().time < 4.0) {
        spring.target = target_at(run.state().time);
        run.set_pointer_spring(spring);
        run.advance_steps(1);
    }
    const std::array<double, 3> held_at = attachment_point(run.state(), spring);
    INFO("attachment z " << held_at[2] << " m, target z " << spring.target[2] << " m");
    CHECK(held_at[2] > start[2] + 0.1);                                       // pulled up...
    CHECK(distance(held_at, spring.target) < distance(start, spring.target)); // ...towards it
    CHECK(run.state().external_work > 0.0);
    // The tolerance of the run tests' energy checks (test_run.cpp), on every check and
    // sample of the run and at its end.
    CHECK(run.max_energy_error() < 0.01);
    CHECK(balance_error(run) < 0.01);
    INFO("dt " << dt);

    SECTION("released, the run goes on without it: no more work, the balance kept") {
        run.set_pointer_spring(std::nullopt);
        CHECK_FALSE(run.pointer_spring());
        const double work = run.state().external_work;
        run.advance_to(6.0);
        CHECK(run.state().external_work == work);
        CHECK(run.max_energy_error() < 0.01);
        CHECK(balance_error(run) < 0.01);
    }
}

TEST_CASE("the energy balance error of a held spring falls as dt^2",
          "[pointer_spring][conservation]") {
    // Engine level: the same cantilever and spring at two steps; the largest balance error
    // over 1 s of pulling, relative to the work done.
    const Run run = coarse_cantilever_run();
    const Model& model = run.model();
    const auto worst_error = [&](double dt) {
        State state = make_rest_state(model);
        PointerSpring spring = spring_at(model, run.probes()[0].master, {});
        spring.target = attachment_point(state, spring);
        spring.target[2] += 0.3;
        // The same physical spring at both steps: the factor undoes k's 1/dt^2.
        spring.stiffness = std::pow(dt / run.settings().dt, 2);
        HeldPointerSpring held = hold_pointer_spring(state, spring);
        const double initial = energies(model, state).balance();
        double worst = 0, largest_work = 0;
        for (int n = 0; n < static_cast<int>(1.0 / dt); ++n) {
            step(model, state, dt, &held);
            worst = std::max(worst, std::fabs(energies(model, state).balance() - initial));
            largest_work = std::max(largest_work, std::fabs(state.external_work));
        }
        REQUIRE(largest_work > 0);
        return worst / largest_work;
    };
    const double coarse = worst_error(run.settings().dt),
                 fine = worst_error(0.5 * run.settings().dt);
    INFO("relative balance error " << coarse << " at dt, " << fine << " at dt/2");
    CHECK(coarse < 0.01);
    CHECK(coarse / fine == Approx(4.0).epsilon(0.3));
}

TEST_CASE("a run that never holds a spring, or lets it go before a step, keeps its bits",
          "[pointer_spring][determinism]") {
    Run plain = coarse_cantilever_run();
    Run touched = coarse_cantilever_run();
    const PointerSpring spring = spring_at(touched.model(), touched.probes()[0].master, {10, 5, 3});
    touched.set_pointer_spring(spring);
    touched.set_pointer_spring(std::nullopt);
    plain.advance_to(1.0);
    touched.advance_to(1.0);
    check_same_state(plain.state(), touched.state());
    CHECK(plain.timeseries().values == touched.timeseries().values);
}

TEST_CASE("a sudden 2 m pull, on a sheet at rest or moving, keeps the balance at every step",
          "[pointer_spring][conservation]") {
    // The worst case for the balance: no initial energy and no work yet when the force
    // appears. The spring's held energy widens the check's scale (RunRecord).
    for (const char* start : {"initial.amplitude=0", "initial.amplitude=0.01"}) {
        Run run = coarse_cantilever_run({start});
        PointerSpring spring = spring_at(run.model(), run.probes()[0].master, {});
        spring.target = attachment_point(run.state(), spring);
        spring.target[2] += 2.0;
        run.set_pointer_spring(spring);
        double worst = 0;
        for (int n = 0; n < 200; ++n) {
            run.advance_steps(1);
            worst = std::max(worst, balance_error(run));
        }
        INFO(start << ": worst balance error " << worst);
        CHECK(worst < 0.01);
        CHECK(run.max_energy_error() < 0.01);
    }
}
