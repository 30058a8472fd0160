// Kick-drift-kick leapfrog: conservation, second order in dt, the stable step, and results
// independent of the thread count (docs/formulation.md §5-6).
#include "physics_support.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <cstring>

using namespace hmps;
using namespace hmps::test;

namespace {

Model free_plate(Rotations rotations) {
    PlateSpec spec;
    spec.size_x = 1.0, spec.size_y = 0.75, spec.spacing = 0.125, spec.thickness = 0.1;
    spec.rotations = rotations;
    return plate_model(spec);
}

State randomly_moving(const Model& model) {
    State state = make_rest_state(model);
    RandomPerturbation p;
    p.seed = 42;
    p.displacement = 1e-3;
    p.velocity = 0.05;
    p.rotation = 1e-3;
    p.angular_velocity = 0.05 / model.spacing;
    add_random_perturbation(model, state, p);
    return state;
}

double vector_distance(const double* a, const double* b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

// Largest |E(t) - E(0)| / E(0) over a run of the given physical duration.
double max_energy_error(const Model& model, double safety, double duration) {
    State state = randomly_moving(model);
    const double dt = safety * stable_time_step(model);
    const double initial = energies(model, state).total();
    double worst = 0;
    const int steps = static_cast<int>(std::lround(duration / dt));
    for (int n = 0; n < steps; ++n) {
        step(model, state, dt);
        worst = std::max(worst, std::fabs(energies(model, state).total() - initial) / initial);
    }
    return worst;
}

} // namespace

TEST_CASE("momenta are conserved to round-off on a free plate", "[integrator][conservation]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model model = free_plate(rotations);
        State state = randomly_moving(model);
        const Momenta before = momenta(model, state);
        double linear_scale = 0, angular_scale = 0;
        for (int i = 0; i < model.masters; ++i) {
            const double speed = std::sqrt(std::pow(state.velocity[3 * i], 2) +
                                           std::pow(state.velocity[3 * i + 1], 2) +
                                           std::pow(state.velocity[3 * i + 2], 2));
            linear_scale += model.mass[i] * speed;
            angular_scale +=
                model.mass[i] * speed * 1.5 + model.rotary_inertia[i] * 0.05 / model.spacing;
        }
        const double dt = 0.9 * stable_time_step(model);
        for (int n = 0; n < 2000; ++n)
            step(model, state, dt);
        const Momenta after = momenta(model, state);
        INFO((rotations == Rotations::small ? "small" : "finite"));
        CHECK(vector_distance(before.linear, after.linear) < 1e-12 * linear_scale);
        if (rotations == Rotations::finite) {
            CHECK(vector_distance(before.angular, after.angular) < 1e-12 * angular_scale);
        } else {
            // theta lives in the plate's tangent frame: only rotation about the normal is a
            // symmetry.
            CHECK(std::fabs(before.angular[2] - after.angular[2]) < 1e-12 * angular_scale);
        }
    }
}

TEST_CASE("energy error is bounded and second order in dt", "[integrator][conservation]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model model = free_plate(rotations);
        const double duration = 400 * stable_time_step(model);
        const double coarse = max_energy_error(model, 0.25, duration);
        const double fine = max_energy_error(model, 0.125, duration);
        INFO((rotations == Rotations::small ? "small" : "finite")
             << ": " << coarse << " -> " << fine);
        // A white-noise state puts energy in the highest modes, where omega dt is largest.
        CHECK(coarse < 0.02);
        CHECK(coarse / fine == Approx(4.0).epsilon(0.2));
    }
}

TEST_CASE("energy error does not drift over a long run", "[integrator][conservation]") {
    const Model model = free_plate(Rotations::finite);
    const double dt = 0.9 * stable_time_step(model);
    State state = randomly_moving(model);
    const double initial = energies(model, state).total();
    double first_half = 0, second_half = 0;
    const int steps = 20000;
    for (int n = 0; n < steps; ++n) {
        step(model, state, dt);
        const double error = std::fabs(energies(model, state).total() - initial) / initial;
        (n < steps / 2 ? first_half : second_half) =
            std::max(n < steps / 2 ? first_half : second_half, error);
    }
    // The white-noise state swings by omega^2 dt^2 / 8 in its top modes at safety 0.9; what
    // matters is that the swing is bounded: no drift from the first half to the second.
    CHECK(first_half < 0.25);
    CHECK(second_half < 1.5 * first_half);
}

TEST_CASE("the stable step estimate matches 2/omega_max of the linearised cantilever",
          "[integrator][time-step]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 10.0, spec.spacing = 1.0, spec.thickness = 2.0;
    spec.material = {1.0e6, 0.4, 1000.0};
    spec.clamp_x_min = true;
    const Model model = plate_model(spec);
    // Clamped masters carry zero inverse mass: drop their rows from the free system.
    const Eigen::MatrixXd K = rest_stiffness(model);
    const int n = model.masters;
    std::vector<int> free_dofs;
    std::vector<double> inverse_sqrt_mass;
    for (int a = 0; a < 5 * n; ++a) {
        const int i = a < 3 * n ? a / 3 : (a - 3 * n) / 2;
        if (model.support[i] != Support::free) continue;
        free_dofs.push_back(a);
        inverse_sqrt_mass.push_back(1.0 /
                                    std::sqrt(a < 3 * n ? model.mass[i] : model.rotary_inertia[i]));
    }
    const int m = static_cast<int>(free_dofs.size());
    Eigen::MatrixXd scaled(m, m);
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
            scaled(a, b) =
                inverse_sqrt_mass[a] * K(free_dofs[a], free_dofs[b]) * inverse_sqrt_mass[b];
    const double omega_max =
        std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled, Eigen::EigenvaluesOnly)
                      .eigenvalues()
                      .maxCoeff());
    const double wave_speed = std::sqrt(1.0e6 / (1000.0 * (1 - 0.16)));
    const double measured = 2.0 / omega_max;
    CHECK(measured / (spec.spacing / wave_speed) == Approx(1.06).epsilon(0.05));
    CHECK(stable_time_step(model) == Approx(measured).epsilon(0.05));
}

TEST_CASE("the rotation limit governs thin plates and matches 2/omega_max",
          "[integrator][time-step]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 7 * 0.125, spec.thickness = 0.01; // h << dx
    const Model model = plate_model(spec);
    const double omega_max = std::sqrt(squared_frequencies(model).maxCoeff());
    const double wave_speed = std::sqrt(spec.material.young / (spec.material.density * (1 - 0.09)));
    REQUIRE(stable_time_step(model) < 0.5 * 1.06 * spec.spacing / wave_speed);
    CHECK(stable_time_step(model) == Approx(2.0 / omega_max).epsilon(0.05));
}

TEST_CASE("Lanczos finds omega_max where the formula of §6 is too optimistic",
          "[integrator][time-step]") {
    // h = dx: the membrane and director-rotation limits meet and couple, and
    // min(1.06 dx/c, 2/omega_rot) overestimates the stable step by about 12 %.
    PlateSpec spec;
    spec.size_x = spec.size_y = 9 * 0.125, spec.thickness = 0.125;
    spec.material = {1.0e6, 0.4, 1000.0};
    const Model model = plate_model(spec);
    const double omega_max = std::sqrt(squared_frequencies(model).maxCoeff());
    CHECK(highest_frequency(model) == Approx(omega_max).epsilon(1e-4));
    CHECK(formula_time_step(model) * omega_max / 2 > 1.08);
    CHECK(stable_time_step(model) == Approx(2.0 / omega_max).epsilon(1e-4));
}

TEST_CASE("the highest frequency about a configuration: rest to the bit, objective, stiffened "
          "by a stretch",
          "[integrator][time-step]") {
    // h = 2.4 dx: the membrane modes are the fastest (with h = dx the bond shear's
    // deflection-and-tilt modes are, which a stretch barely stiffens).
    PlateSpec spec;
    spec.size_x = spec.size_y = 9 * 0.125, spec.thickness = 0.3;
    spec.material = {1.0e6, 0.4, 1000.0};
    spec.rotations = Rotations::finite;
    spec.clamp_x_min = true;
    const Model model = plate_model(spec);
    const double at_rest = highest_frequency(model);
    CHECK(highest_frequency(model, make_rest_state(model)) == at_rest);
    CHECK(stable_time_step(model, make_rest_state(model)) == stable_time_step(model));

    // A rigid rotation of the whole configuration (the clamp with it) changes no frequency:
    // the directors' tilt plane turns with them.
    State turned = make_rest_state(model);
    const double axis[3] = {0.6, 0.0, 0.8};
    for (int i = 0; i < model.masters; ++i) {
        vec3::rotate(&turned.position[3 * i], axis, 0.7);
        vec3::rotate(&turned.director[3 * i], axis, 0.7);
    }
    CHECK(highest_frequency(model, turned) == Approx(at_rest).epsilon(1e-4));

    // Stretched by 5 % along x: the Green strain's tangent modulus along the stretch is
    // E (3 lambda^2 - 1) / 2 / (1 - nu^2)-like, about 16 % stiffer, so the membrane modes rise.
    State stretched = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i)
        stretched.position[3 * i] *= 1.05;
    const double stiffened = highest_frequency(model, stretched);
    INFO("omega at rest " << at_rest << ", stretched " << stiffened);
    CHECK(stiffened > 1.02 * at_rest); // measured 1.029: the in-plane checkerboard on top
    CHECK(stable_time_step(model, stretched) < stable_time_step(model));
}

TEST_CASE("a step above the stable limit grows, one below it does not", "[integrator][time-step]") {
    const Model model = free_plate(Rotations::small);
    const Eigen::VectorXd w2 = squared_frequencies(model);
    const double limit = 2.0 / std::sqrt(w2.maxCoeff());
    const auto growth = [&](double dt) {
        State state = randomly_moving(model);
        const double initial = energies(model, state).total();
        for (int n = 0; n < 3000; ++n)
            step(model, state, dt);
        return energies(model, state).total() / initial;
    };
    // Below the leapfrog's nonlinear resonance at omega dt = sqrt 3 (0.87 of the limit, §6),
    // which this random start meets from 0.95 on: its top mode is a corner master's deflection
    // and tilt, whose bond shear is nonlinear in both.
    CHECK(growth(0.85 * limit) < 1.1);
    const double unstable = growth(1.05 * limit); // may have overflowed to NaN: also growth
    CHECK_FALSE(unstable < 1e3);
}

TEST_CASE("a checkerboard perturbation does not grow", "[integrator][zero-modes]") {
    PlateSpec spec;
    spec.size_x = spec.size_y = 15 * 0.125;
    spec.thickness = 0.1;
    const Model model = plate_model(spec);
    const double dt = 0.9 * stable_time_step(model);
    const int steps = 4000;
    const double speed = 1e-3;
    // A spurious zero mode would let the pattern drift as speed * t; stiff modes oscillate.
    for (int component : {0, 1, 2}) {
        State state = make_rest_state(model);
        for (int i = 0; i < model.masters; ++i) {
            const int ix =
                static_cast<int>(std::lround(model.reference_position[3 * i] / model.spacing));
            const int iy =
                static_cast<int>(std::lround(model.reference_position[3 * i + 1] / model.spacing));
            state.velocity[3 * i + component] = ((ix + iy) % 2 ? speed : -speed);
        }
        finish_state_edit(model, state);
        double first_half = 0, second_half = 0;
        for (int n = 0; n < steps; ++n) {
            step(model, state, dt);
            double largest = 0;
            for (int i = 0; i < model.masters; ++i)
                largest = std::max(largest, std::fabs(state.position[3 * i + component] -
                                                      model.reference_position[3 * i + component]));
            (n < steps / 2 ? first_half : second_half) =
                std::max(n < steps / 2 ? first_half : second_half, largest);
        }
        INFO("component " << component);
        CHECK(second_half < 1.5 * first_half);
        CHECK(second_half < 0.01 * speed * steps * dt);
    }
}

TEST_CASE("finite directors stay unit and their angular velocity perpendicular", "[integrator]") {
    const Model model = free_plate(Rotations::finite);
    State state = randomly_moving(model);
    const double dt = 0.9 * stable_time_step(model);
    for (int n = 0; n < 2000; ++n)
        step(model, state, dt);
    double worst_length = 0, worst_along = 0;
    for (int i = 0; i < model.masters; ++i) {
        const double* d = &state.director[3 * i];
        const double* w = &state.angular_velocity[3 * i];
        worst_length = std::max(worst_length,
                                std::fabs(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - 1));
        worst_along = std::max(worst_along, std::fabs(d[0] * w[0] + d[1] * w[1] + d[2] * w[2]));
    }
    CHECK(worst_length < 1e-12);
    CHECK(worst_along < 1e-10 * (0.05 / model.spacing));
}

TEST_CASE("results are bit-identical on 1 and 2 threads", "[integrator][determinism]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const Model model = free_plate(rotations);
        const double dt = 0.9 * stable_time_step(model);
        const auto run = [&](int threads) {
            omp_set_num_threads(threads);
            State state = randomly_moving(model);
            for (int n = 0; n < 500; ++n)
                step(model, state, dt);
            return state;
        };
        const State one = run(1), two = run(2);
        omp_set_num_threads(omp_get_num_procs());
        const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
            // memcmp takes no null pointer, which an empty vector's data() may be.
            return a.size() == b.size() &&
                   (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
        };
        CHECK(same(one.position, two.position));
        CHECK(same(one.velocity, two.velocity));
        CHECK(same(one.director, two.director));
        CHECK(same(one.angular_velocity, two.angular_velocity));
        CHECK(same(one.theta_rate, two.theta_rate));
        CHECK(same(one.slave_energy, two.slave_energy));
    }
}

TEST_CASE("advance is step after step to the bit on any threads, and reports the watched "
          "positions after every step",
          "[integrator][determinism]") {
    Model damped = free_plate(Rotations::finite);
    damped.options.damping.mass = 0.3; // not a bare kernel: advance() steps one by one
    REQUIRE_FALSE(damped.bare_kernel());
    for (const Model& model :
         {free_plate(Rotations::small), free_plate(Rotations::finite), damped}) {
        const double dt = 0.9 * stable_time_step(model);
        const std::vector<int> watched = {model.masters - 1, 0, model.masters / 2};
        State stepped = randomly_moving(model);
        std::vector<double> expected;
        for (int n = 0; n < 23; ++n) {
            step(model, stepped, dt);
            for (int i : watched)
                expected.insert(expected.end(), &stepped.position[3 * i],
                                &stepped.position[3 * i + 3]);
        }
        for (int threads : {1, 2}) {
            omp_set_num_threads(threads);
            State advanced = randomly_moving(model);
            std::vector<double> reported(3 * watched.size() * 23);
            advance(model, advanced, dt, 1);
            advance(model, advanced, dt, 22, watched, std::span(reported).subspan(9));
            std::copy_n(&expected[0], 9, reported.begin()); // the first step was not watched
            INFO("bare " << model.bare_kernel() << ", threads " << threads);
            CHECK(advanced.step == stepped.step);
            CHECK(advanced.time == stepped.time);
            CHECK(std::memcmp(advanced.position.data(), stepped.position.data(),
                              advanced.position.size() * sizeof(double)) == 0);
            CHECK(std::memcmp(advanced.velocity.data(), stepped.velocity.data(),
                              advanced.velocity.size() * sizeof(double)) == 0);
            CHECK(std::memcmp(advanced.director.data(), stepped.director.data(),
                              advanced.director.size() * sizeof(double)) == 0);
            CHECK(std::memcmp(advanced.force.data(), stepped.force.data(),
                              advanced.force.size() * sizeof(double)) == 0);
            CHECK(std::memcmp(advanced.slave_energy.data(), stepped.slave_energy.data(),
                              advanced.slave_energy.size() * sizeof(double)) == 0);
            CHECK(reported == expected);
        }
        omp_set_num_threads(omp_get_num_procs());
    }
}
