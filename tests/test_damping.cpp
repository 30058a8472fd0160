// Damping: decay rates against the damped-oscillator predictions (mass: amplitude
// ~ exp(-mass t / 2); Kelvin-Voigt: modal damping ratio omega tau / 2), objectivity of the
// strain-rate term, the energy balance with dissipated work, and the settings' checks.
#include "engine/damping.hpp"
#include "engine/kernel.hpp"
#include "engine/loads.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace hmps;
using namespace hmps::test;

namespace {

// 1 m x 0.25 m cantilever strip clamped at x = 0 (9 x 3 masters); first period ~3.93 s.
constexpr double strip_period = 3.93;

Model strip(DampingSettings damping, Rotations rotations = Rotations::finite, bool clamped = true,
            std::vector<LoadSpec> loads = {}) {
    const ShellGeometry g = make_rectangle({1.0, 0.25, 0.125});
    ModelSettings settings;
    settings.thickness = 0.05;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.rotations = rotations;
    settings.rotary_inertia_scaling = true;
    if (clamped) {
        settings.support.assign(g.masters(), Support::free);
        for (int i : select_edge(g, Edge::x_min))
            settings.support[i] = Support::clamp;
    }
    settings.damping = damping;
    settings.loads = std::move(loads);
    return build_model(g, settings);
}

// Largest |balance - balance at t = 0| over a run, relative to the largest total energy, and
// whether state.dissipated never decreased.
struct BalanceRun {
    double error = 0.0;
    bool monotonic = true;
    double dissipated = 0.0; // relative to the largest total energy
};

BalanceRun run_balance(const Model& model, State state, double dt, double duration) {
    const double start = energies(model, state).balance();
    double largest_total = energies(model, state).total(), worst = 0.0;
    BalanceRun run;
    double previous = state.dissipated;
    while (state.time < duration) {
        step(model, state, dt);
        const Energies e = energies(model, state);
        largest_total = std::max(largest_total, e.total());
        worst = std::max(worst, std::fabs(e.balance() - start));
        run.monotonic = run.monotonic && state.dissipated >= previous;
        previous = state.dissipated;
    }
    run.error = worst / largest_total;
    run.dissipated = state.dissipated / largest_total;
    return run;
}

// Tip deflection maxima, one per window of the first period, after a first-mode start.
struct Decay {
    double rate = 0.0;   // ln(A_first / A_last) / elapsed (1/s)
    double period = 0.0; // mean spacing of the maxima (s)
};

Decay measure_decay(const Model& model, int periods) {
    State state = make_rest_state(model);
    set_cantilever_mode(model, state, 0.0, 1.0, 1e-3);
    const double dt = 0.9 * stable_time_step(model);
    const double tip_point[3] = {1.0, 0.125, 0.0};
    const int tip = nearest_master(model, tip_point);
    std::vector<double> time(periods, 0.0), amplitude(periods, -1.0);
    while (state.time < periods * strip_period) {
        step(model, state, dt);
        const int window = static_cast<int>(state.time / strip_period);
        const double deflection = state.position[3 * tip + 2];
        if (window < periods && deflection > amplitude[window])
            amplitude[window] = deflection, time[window] = state.time;
    }
    const double elapsed = time.back() - time.front();
    return {std::log(amplitude.front() / amplitude.back()) / elapsed, elapsed / (periods - 1)};
}

} // namespace

TEST_CASE("mass damping decays a vibration as exp(-mass t / 2)", "[damping]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const double mass = 0.05;
        const Decay decay = measure_decay(strip({mass, 0.0}, rotations), 9);
        CHECK(decay.rate == Approx(mass / 2).epsilon(0.01));
    }
}

TEST_CASE("strain-rate damping gives the modal damping ratio omega tau / 2", "[damping]") {
    const double tau = 0.005;
    const Decay decay = measure_decay(strip({0.0, tau}), 9);
    // Peaks of a damped mode fall by exp(-zeta omega_n T_d) per damped period T_d.
    const double delta = decay.rate * decay.period;
    const double zeta = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
    const double omega = 2 * M_PI / decay.period / std::sqrt(1 - zeta * zeta);
    CHECK(zeta == Approx(omega * tau / 2).epsilon(0.02));
    CHECK(zeta > 0.003); // the test is not vacuous: the amplitude falls by a fifth over the run
}

TEST_CASE("strain-rate damping leaves rigid motion undamped", "[damping]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model model = strip({0.0, 0.01}, rotations, false);
        // Viscous work and largest force of a step of 1 ms from the rest configuration.
        const auto viscous = [&](State& state) {
            std::copy(model.reference_position.begin(), model.reference_position.end(),
                      state.previous_position.begin());
            std::copy(model.reference_director.begin(), model.reference_director.end(),
                      state.previous_director.begin());
            viscous_slave_pass(model, state, 1e-3);
            kernel::gather_pass(model, state, 0.0);
            double largest = 0;
            for (double f : state.force)
                largest = std::max(largest, std::fabs(f));
            return std::make_pair(state.dissipated, largest);
        };
        // A rigid step: a rotation by 0.2 rad about a tilted axis and a translation.
        State rigid = make_rest_state(model);
        const double axis[3] = {0.3, -0.5, 0.8}, center[3] = {0.4, 0.1, 0.0};
        set_rigid_rotation(model, rigid, axis, 0.2, center);
        for (int i = 0; i < model.masters; ++i)
            rigid.position[3 * i] += 0.05;
        // A step of the same size that stretches along x by 1e-3 instead.
        State stretched = make_rest_state(model);
        for (int i = 0; i < model.masters; ++i)
            stretched.position[3 * i] *= 1.001;
        const auto [rigid_work, rigid_force] = viscous(rigid);
        const auto [stretch_work, stretch_force] = viscous(stretched);
        CHECK(stretch_work > 0);
        CHECK(rigid_work < 1e-20 * stretch_work);
        CHECK(rigid_force < 1e-9 * stretch_force);
    }
}

TEST_CASE("strain-rate damping does not slow a free strip in rigid motion", "[damping]") {
    const Model model = strip({0.0, 0.01}, Rotations::finite, false);
    const double dt = 0.9 * stable_time_step(model);
    SECTION("translation: no strain increment at all") {
        State state = make_rest_state(model);
        const double velocity[3] = {0.3, -0.2, 0.5};
        set_uniform_velocity(model, state, velocity);
        const double kinetic = energies(model, state).kinetic();
        for (int n = 0; n < 2000; ++n)
            step(model, state, dt);
        CHECK(state.dissipated < 1e-20 * kinetic);
        CHECK(energies(model, state).kinetic() == Approx(kinetic).epsilon(1e-12));
    }
    SECTION("rotation: only the centrifugal stretch is damped, of fourth order in the spin") {
        // A spurious rate from the rotation itself would dissipate a share of the kinetic
        // energy of order spin^0; the centrifugal stretch one of order spin^2.
        const auto dissipated_share = [&](double scale) {
            State state = make_rest_state(model);
            const double omega[3] = {0.1 * scale, 0.2 * scale, 0.3 * scale};
            const double center[3] = {0.5, 0.125, 0.0};
            set_rigid_spin(model, state, omega, center);
            const double kinetic = energies(model, state).kinetic();
            for (int n = 0; n < 2000; ++n)
                step(model, state, dt);
            return state.dissipated / kinetic;
        };
        const double fast = dissipated_share(1.0), slow = dissipated_share(0.5);
        CHECK(fast < 1e-4);
        CHECK(slow == Approx(fast / 4).epsilon(0.05));
    }
}

TEST_CASE("with damping the energy balance holds to O(dt^2) and dissipated only grows",
          "[damping]") {
    // A smoothly ramped tip load, so no mode is excited with omega dt of order one.
    LoadSpec tip;
    tip.kind = LoadKind::line;
    tip.vector[2] = 1e-3;
    tip.masters = select_edge(make_rectangle({1.0, 0.25, 0.125}), Edge::x_max);
    tip.ramp = {0.0, 1.0};
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model model = strip({0.1, 0.005}, rotations, true, {tip});
        const State rest = make_rest_state(model);
        const double dt = 0.8 * stable_time_step(model);
        const BalanceRun coarse = run_balance(model, rest, dt, 1.5 * strip_period);
        const BalanceRun fine = run_balance(model, rest, dt / 2, 1.5 * strip_period);
        CHECK(coarse.dissipated > 0.1); // damping took a real share of the work
        CHECK(coarse.error < 3e-7);
        CHECK(fine.error < coarse.error / 3); // second order
        CHECK(coarse.monotonic);
        CHECK(fine.monotonic);
    }
}

TEST_CASE("a vibration loses its energy to dissipated, monotonically", "[damping]") {
    for (DampingSettings damping : {DampingSettings{0.2, 0.0}, DampingSettings{0.0, 0.005}}) {
        const Model model = strip(damping);
        State state = make_rest_state(model);
        set_cantilever_mode(model, state, 0.0, 1.0, 1e-3);
        const BalanceRun run =
            run_balance(model, state, 0.2 * stable_time_step(model), strip_period);
        CHECK(run.monotonic);
        CHECK(run.dissipated > 0.05);
        CHECK(run.error < 2e-3); // high modes of the start, damped at omega dt ~ 1, dominate
    }
}

TEST_CASE("damped runs are bit-identical on 1 and 2 threads", "[damping][determinism]") {
    const Model model = strip({0.1, 0.005});
    const double dt = 0.9 * stable_time_step(model);
    const auto run = [&](int threads) {
        omp_set_num_threads(threads);
        State state = make_rest_state(model);
        RandomPerturbation perturbation;
        perturbation.velocity = 1e-3;
        perturbation.angular_velocity = 1e-3;
        add_random_perturbation(model, state, perturbation);
        for (int n = 0; n < 300; ++n)
            step(model, state, dt);
        return state;
    };
    const State one = run(1), two = run(2);
    omp_set_num_threads(omp_get_num_procs());
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.velocity, two.velocity));
    CHECK(one.dissipated == two.dissipated);
}

TEST_CASE("the viscous pass's kept start measures give the bits of evaluating the start "
          "configuration again, through an edit between steps",
          "[damping]") {
    const Model model = strip({0.0, 0.005});
    const double dt = 0.9 * stable_time_step(model);
    // forget: drop the kept measures before every step, so each step evaluates its start.
    const auto run = [&](bool forget) {
        State state = make_rest_state(model);
        RandomPerturbation perturbation;
        perturbation.velocity = 1e-3;
        perturbation.angular_velocity = 1e-3;
        add_random_perturbation(model, state, perturbation);
        for (int n = 0; n < 200; ++n) {
            if (n == 100) { // an edit between steps: the tip masters moved up
                for (int i = 0; i < model.masters; ++i)
                    if (model.reference_position[3 * i] > 0.9) state.position[3 * i + 2] += 1e-4;
                finish_state_edit(model, state);
            }
            if (forget) state.previous_strain_valid = false;
            step(model, state, dt);
        }
        return state;
    };
    const State kept = run(false), evaluated = run(true);
    CHECK(kept.previous_strain_valid);
    CHECK(same_bits(kept.position, evaluated.position));
    CHECK(same_bits(kept.velocity, evaluated.velocity));
    CHECK(kept.dissipated == evaluated.dissipated);
    CHECK(kept.dissipated > 0.0);
}

TEST_CASE("damping from damping.start on: undamped bit for bit before, decaying after",
          "[damping]") {
    const double start = 1.0;
    const Model undamped = strip({});
    const Model damped = strip({0.2, 0.005, start});
    REQUIRE(undamped.bare_kernel());
    const double dt = 0.2 * stable_time_step(damped); // small enough for a 2e-3 balance
    State a = make_rest_state(undamped), b = make_rest_state(damped);
    set_cantilever_mode(undamped, a, 0.0, 1.0, 1e-3);
    set_cantilever_mode(damped, b, 0.0, 1.0, 1e-3);
    while (b.time + dt < start) {
        step(undamped, a, dt);
        step(damped, b, dt);
    }
    CHECK(same_bits(a.position, b.position));
    CHECK(same_bits(a.velocity, b.velocity));
    CHECK(same_bits(a.director, b.director));
    CHECK(b.dissipated == 0.0);
    const double initial = energies(undamped, a).total();
    while (b.time < start + strip_period) {
        step(undamped, a, dt);
        step(damped, b, dt);
    }
    const Energies e = energies(damped, b);
    CHECK(energies(undamped, a).total() == Approx(initial).epsilon(1e-3));
    CHECK(e.total() < 0.6 * initial); // mass damping alone: exp(-0.2 x 3.93) = 0.46
    CHECK(e.total() + b.dissipated == Approx(initial).epsilon(2e-3));
}

TEST_CASE("strain-rate damping lowers the stable step, and runs are stable below it", "[damping]") {
    const Model undamped = strip({0.0, 0.0});
    const Model damped = strip({0.0, 0.005});
    const double dt0 = stable_time_step(undamped), dt = stable_time_step(damped);
    const double zeta = 0.005 / dt0;
    CHECK(dt == Approx(dt0 * (std::sqrt(1 + zeta * zeta) - zeta)));
    CHECK(dt < 0.5 * dt0);
    const auto grows = [&](double step_size) {
        State state = make_rest_state(damped);
        RandomPerturbation perturbation;
        perturbation.velocity = 1e-3;
        add_random_perturbation(damped, state, perturbation);
        const double start = energies(damped, state).total();
        for (int n = 0; n < 3000; ++n)
            step(damped, state, step_size);
        return !(energies(damped, state).total() <= start); // a blow-up may end in NaN
    };
    CHECK_FALSE(grows(0.95 * dt));
    CHECK(grows(0.9 * dt0)); // the undamped limit is unstable with this damping
}

TEST_CASE("damping is off by default, keeps the bare kernel, and rejects bad values", "[damping]") {
    CHECK(strip({}).bare_kernel());
    CHECK_FALSE(strip({0.1, 0.0}).bare_kernel());
    CHECK_FALSE(strip({0.0, 0.1}).bare_kernel());
    CHECK(make_rest_state(strip({})).previous_position.empty()); // no viscous arrays
    const auto message = [](DampingSettings damping) {
        try {
            strip(damping);
        } catch (const std::invalid_argument& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(message({-0.1, 0.0}), Catch::Contains("damping.mass"));
    CHECK_THAT(message({NAN, 0.0}), Catch::Contains("damping.mass"));
    CHECK_THAT(message({0.0, -1.0}), Catch::Contains("damping.strain_rate"));
    CHECK_THAT(message({0.0, INFINITY}), Catch::Contains("damping.strain_rate"));
    CHECK_THAT(message({0.1, 0.0, -1.0}), Catch::Contains("damping.start"));
    CHECK_THAT(message({0.1, 0.0, INFINITY}), Catch::Contains("damping.start"));
}
