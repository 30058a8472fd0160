// External loads: resultants, follower pressure, ramps, and their work in the energy balance.
#include "engine/static_solve.hpp"
#include "physics_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

using namespace hmps;
using namespace hmps::test;

namespace {

Model loaded_plate(const std::vector<LoadSpec>& loads, bool clamp = false, double size = 1.0) {
    const ShellGeometry g = make_rectangle({size, size, 0.125});
    ModelSettings settings;
    settings.thickness = 0.1;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.loads = loads;
    if (clamp) {
        settings.support.assign(g.masters(), Support::free);
        for (int i : select_edge(g, Edge::x_min))
            settings.support[i] = Support::clamp;
    }
    return build_model(g, settings);
}

Eigen::Vector3d resultant(const State& state) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < state.external_force.size(); i += 3)
        sum += Eigen::Vector3d(&state.external_force[i]);
    return sum;
}

LoadSpec spec(LoadKind kind, double x = 0, double y = 0, double z = 0) {
    LoadSpec load;
    load.kind = kind;
    load.vector[0] = x, load.vector[1] = y, load.vector[2] = z;
    return load;
}

} // namespace

TEST_CASE("a ramp rises linearly from its start over its duration", "[loads]") {
    const Ramp ramp{1.0, 2.0};
    CHECK(ramp.factor(0.5) == 0.0);
    CHECK(ramp.factor(2.0) == Approx(0.5));
    CHECK(ramp.factor(3.5) == 1.0);
    CHECK(Ramp{0.0, 0.0}.factor(0.0) == 1.0);
}

TEST_CASE("a ramp with an end switches the load off from then on", "[loads]") {
    const Ramp pulse{0.0, 0.0, 0.5};
    CHECK(pulse.factor(0.0) == 1.0);
    CHECK(pulse.factor(0.4999) == 1.0);
    CHECK(pulse.factor(0.5) == 0.0);
    CHECK(pulse.factor(7.0) == 0.0);
    CHECK(Ramp{1.0, 2.0, 4.0}.factor(3.5) == 1.0);
    CHECK(Ramp{}.factor(1e300) == 1.0); // no end by default
}

TEST_CASE("a force pulse gives a free plate the momentum F (end - start)", "[loads]") {
    const Model probe_model = loaded_plate({});
    const double dt = 0.5 * stable_time_step(probe_model);
    const double force[3] = {3.0, -1.0, 2.0};
    const auto momentum_after = [&](Ramp ramp) {
        LoadSpec strike = spec(LoadKind::point, force[0], force[1], force[2]);
        strike.masters = {7};
        strike.ramp = ramp;
        const Model model = loaded_plate({strike});
        State state = make_rest_state(model);
        for (int n = 0; n < 80; ++n)
            step(model, state, dt);
        Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
        for (int i = 0; i < model.masters; ++i)
            momentum += model.mass[i] * Eigen::Vector3d(&state.velocity[3 * i]);
        return momentum;
    };
    const Eigen::Vector3d f(force);
    // Start and end half-way through steps: the kicks' trapezoidal sum is the exact impulse.
    const Ramp exact{2.5 * dt, 0.0, 40.5 * dt};
    CHECK((momentum_after(exact) - f * 38.0 * dt).norm() < 1e-12 * f.norm() * 38.0 * dt);
    // Elsewhere within one step of force.
    const Ramp inexact{0.0, 0.0, 30.2 * dt};
    CHECK((momentum_after(inexact) - f * 30.2 * dt).norm() <= f.norm() * dt);
    CHECK((momentum_after(inexact) - f * 30.2 * dt).norm() > 1e-3 * f.norm() * dt);
}

TEST_CASE("load resultants equal the applied totals", "[loads]") {
    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.125});
    LoadSpec surface = spec(LoadKind::surface, 0, 0, -90.0);
    LoadSpec point = spec(LoadKind::point, 1.0, 2.0, 3.0);
    point.masters = {5, 6};
    LoadSpec line = spec(LoadKind::line, 0, 0, 4.0);
    line.masters = select_edge(g, Edge::x_max);
    LoadSpec pressure = spec(LoadKind::pressure);
    pressure.pressure = 10.0;
    for (const auto& [spec, expected] :
         std::vector<std::pair<LoadSpec, Eigen::Vector3d>>{{surface, {0, 0, -90.0}},
                                                           {point, {1, 2, 3}},
                                                           {line, {0, 0, 4.0}},
                                                           {pressure, {0, 0, 10.0}}}) {
        const Model model = loaded_plate({spec});
        const State state = make_rest_state(model);
        CHECK((resultant(state) - expected).norm() < 1e-12 * expected.norm());
    }
    LoadSpec gravity = spec(LoadKind::gravity, 0, 0, -9.81);
    const Model model = loaded_plate({gravity});
    CHECK(resultant(make_rest_state(model)).z() == Approx(-9.81 * model.total_mass()));
}

TEST_CASE("pressure follows the current normal", "[loads]") {
    LoadSpec pressure = spec(LoadKind::pressure);
    pressure.pressure = 10.0;
    const Model model = loaded_plate({pressure});
    State state = make_rest_state(model);
    const double axis[3] = {1, 0, 0}, center[3] = {0.5, 0.5, 0};
    set_rigid_rotation(model, state, axis, M_PI / 2, center); // normal +z -> -y
    const Eigen::Vector3d f = resultant(state);
    CHECK(f.y() == Approx(-10.0));
    CHECK(std::fabs(f.z()) < 1e-12);
}

TEST_CASE("gravity accelerates a free plate rigidly and its work is the kinetic energy",
          "[loads]") {
    const Model model = loaded_plate({spec(LoadKind::gravity, 0, 0, -9.81)});
    State state = make_rest_state(model);
    const double dt = 0.5 * stable_time_step(model);
    const int steps = 400;
    for (int n = 0; n < steps; ++n)
        step(model, state, dt);
    const double t = steps * dt;
    for (int i = 0; i < model.masters; ++i)
        CHECK(state.position[3 * i + 2] == Approx(-0.5 * 9.81 * t * t).epsilon(1e-10));
    const Energies e = energies(model, state);
    CHECK(e.strain() < 1e-12 * e.kinetic());
    CHECK(state.external_work == Approx(e.kinetic()).epsilon(1e-10));
}

TEST_CASE("total energy minus external work is conserved under a ramped load",
          "[loads][conservation]") {
    LoadSpec tip = spec(LoadKind::line, 0, 0, -50.0);
    tip.masters = select_edge(make_rectangle({1.0, 1.0, 0.125}), Edge::x_max);
    tip.ramp = {0.0, 0.05};
    const Model model = loaded_plate({tip}, true);
    const auto balance_error = [&](double safety) {
        State state = make_rest_state(model);
        const double dt = safety * stable_time_step(model);
        double worst = 0, largest_work = 0;
        for (int n = 0; n < static_cast<int>(0.2 / dt); ++n) {
            step(model, state, dt);
            worst =
                std::max(worst, std::fabs(energies(model, state).total() - state.external_work));
            largest_work = std::max(largest_work, std::fabs(state.external_work));
        }
        REQUIRE(largest_work > 0);
        return worst / largest_work;
    };
    const double coarse = balance_error(0.5), fine = balance_error(0.25);
    CHECK(coarse < 1e-3);
    CHECK(coarse / fine == Approx(4.0).epsilon(0.25)); // second order in dt
}

TEST_CASE("a model with a zero load steps bit-identically to the bare kernel", "[loads]") {
    const Model bare = loaded_plate({}, true);
    const Model zero = loaded_plate({spec(LoadKind::gravity, 0, 0, 0)}, true);
    REQUIRE(bare.loads.empty());
    State a = make_rest_state(bare), b = make_rest_state(zero);
    set_cantilever_mode(bare, a, 0, 1, 0.1);
    set_cantilever_mode(zero, b, 0, 1, 0.1);
    const double dt = 0.9 * stable_time_step(bare);
    for (int n = 0; n < 200; ++n) {
        step(bare, a, dt);
        step(zero, b, dt);
    }
    CHECK(same_bits(a.position, b.position));
    CHECK(same_bits(a.velocity, b.velocity));
    CHECK(b.external_work == 0.0);
}

TEST_CASE("invalid loads are rejected", "[loads]") {
    LoadSpec point = spec(LoadKind::point, 0, 0, 1);
    CHECK_THROWS_AS(loaded_plate({point}), std::invalid_argument); // selects no master
    point.masters = {100000};
    CHECK_THROWS_AS(loaded_plate({point}), std::invalid_argument);
    LoadSpec line = spec(LoadKind::line, 0, 0, 1);
    line.masters = {3};
    CHECK_THROWS_AS(loaded_plate({line}), std::invalid_argument);
    LoadSpec ramped = spec(LoadKind::gravity, 0, 0, 1);
    ramped.ramp = {-1.0, 0.0};
    CHECK_THROWS_AS(loaded_plate({ramped}), std::invalid_argument);
    ramped.ramp = {1.0, 0.5, 1.5}; // ends as it completes
    CHECK_THROWS_WITH(loaded_plate({ramped}), Catch::Contains("end"));
}

namespace {

// 1 m x 0.25 m strip (9 x 3 masters), nu = 0, clamped at x = 0, finite rotations, with a
// moment about -y shared by the x = L edge: pure bending, EI = E b h^3 / 12.
struct MomentStrip {
    Model model;
    double bending_stiffness = 0.0; // EI (N m^2)
    std::vector<int> tip;
};

MomentStrip moment_strip(double moment, Rotations rotations, Ramp ramp = {}) {
    const double young = 1.0e6, width = 0.25, thickness = 0.05;
    const ShellGeometry g = make_rectangle({1.0, width, 0.125});
    ModelSettings settings;
    settings.thickness = thickness;
    settings.material = {young, 0.0, 1000.0};
    settings.rotations = rotations;
    settings.rotary_inertia_scaling = true;
    settings.support.assign(g.masters(), Support::free);
    for (int i : select_edge(g, Edge::x_min))
        settings.support[i] = Support::clamp;
    LoadSpec load = spec(LoadKind::moment, 0, -moment, 0);
    load.masters = select_edge(g, Edge::x_max);
    load.ramp = ramp;
    settings.loads = {load};
    return {build_model(g, settings), young * width * thickness * thickness * thickness / 12,
            load.masters};
}

} // namespace

TEST_CASE("a moment load turns the directors it is shared by", "[moment]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const MomentStrip strip = moment_strip(2.0, rotations);
        const State state = make_rest_state(strip.model);
        Eigen::Vector3d torque = Eigen::Vector3d::Zero();
        for (int i : strip.tip) {
            const Eigen::Vector3d d(&state.director[3 * i]);
            torque += d.cross(Eigen::Vector3d(&state.external_director_force[3 * i]));
        }
        CHECK((torque - Eigen::Vector3d(0, -2.0, 0)).norm() < 1e-14);
        double force = 0;
        for (double f : state.external_force)
            force += std::fabs(f);
        CHECK(force == 0.0); // a pure couple
    }
    LoadSpec empty = spec(LoadKind::moment, 0, 1, 0);
    CHECK_THROWS_AS(loaded_plate({empty}), std::invalid_argument);
}

TEST_CASE("an end moment bends a cantilever to M L / EI and M L^2 / (2 EI)", "[moment]") {
    const double rotation = 0.01; // rad at the tip, small: the linear answers apply
    for (double scale : {1.0, 2.0}) {
        const MomentStrip probe = moment_strip(1.0, Rotations::finite);
        const double moment = scale * rotation * probe.bending_stiffness; // L = 1 m
        const MomentStrip strip = moment_strip(moment, Rotations::finite);
        State state = make_rest_state(strip.model);
        StaticSettings relax;
        const StaticResult result = relax_to_static(strip.model, state, relax);
        REQUIRE(result.converged);
        double deflection = 0, turn = 0;
        for (int i : strip.tip) {
            deflection += state.position[3 * i + 2] / strip.tip.size();
            turn +=
                std::atan2(-state.director[3 * i], state.director[3 * i + 2]) / strip.tip.size();
        }
        const double EI = strip.bending_stiffness;
        CHECK(deflection == Approx(moment / (2 * EI)).epsilon(0.002));
        // The tip director turns 4 % more than the beam: the edge stencil on this coarse
        // lattice (1.3 % at half the spacing).
        CHECK(turn == Approx(moment / EI).epsilon(0.05));
    }
}

TEST_CASE("total energy minus the work of a ramped moment is conserved", "[moment]") {
    for (Rotations rotations : {Rotations::small, Rotations::finite}) {
        const MomentStrip probe = moment_strip(1.0, rotations);
        const MomentStrip strip =
            moment_strip(0.05 * probe.bending_stiffness, rotations, Ramp{0.0, 1.0});
        const auto balance_error = [&](double fraction) {
            State state = make_rest_state(strip.model);
            const double dt = fraction * stable_time_step(strip.model);
            double worst = 0, largest_work = 0;
            while (state.time < 4.0) {
                step(strip.model, state, dt);
                const Energies e = energies(strip.model, state);
                worst = std::max(worst, std::fabs(e.balance()));
                largest_work = std::max(largest_work, std::fabs(e.external_work));
            }
            REQUIRE(largest_work > 0);
            return worst / largest_work;
        };
        const double coarse = balance_error(0.5), fine = balance_error(0.25);
        CHECK(coarse < 1e-4);
        CHECK(coarse / fine == Approx(4.0).epsilon(0.25)); // second order in dt
    }
}
