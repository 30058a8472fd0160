// Contact with fixed obstacles: distances, the penalty as a potential, impacts without
// penetration, energy balance with and without friction, Coulomb sliding, the stable step,
// thread independence and every invalid setting.
#include "physics_support.hpp"

#include "engine/contact.hpp"
#include "engine/loads.hpp"
#include "engine/stability.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace hmps;
using namespace hmps::test;

namespace {

constexpr double thickness = 0.05, density = 1000.0;

ModelSettings plate_settings(const std::vector<Obstacle>& obstacles, ContactSettings contact = {}) {
    ModelSettings settings;
    settings.thickness = thickness;
    settings.material = {1.0e6, 0.3, density};
    settings.rotations = Rotations::finite;
    settings.obstacles = obstacles;
    settings.contact = contact;
    return settings;
}

ShellGeometry unit_plate(double z = 0.0) {
    ShellGeometry g = make_rectangle({1.0, 1.0, 0.125});
    for (std::size_t i = 2; i < g.position.size(); i += 3)
        g.position[i] += z;
    for (std::size_t i = 2; i < g.face_corner_position.size(); i += 3)
        g.face_corner_position[i] += z;
    return g;
}

Obstacle plane(double z, double nx = 0, double ny = 0, double nz = 1) {
    Obstacle o;
    o.kind = ObstacleKind::plane;
    o.center[2] = z;
    o.axis[0] = nx, o.axis[1] = ny, o.axis[2] = nz;
    return o;
}

Obstacle sphere(double x, double y, double z, double radius) {
    Obstacle o;
    o.kind = ObstacleKind::sphere;
    o.center[0] = x, o.center[1] = y, o.center[2] = z;
    o.radius = radius;
    return o;
}

LoadSpec gravity(double gx, double gy, double gz) {
    LoadSpec load;
    load.kind = LoadKind::gravity;
    load.vector[0] = gx, load.vector[1] = gy, load.vector[2] = gz;
    return load;
}

// Deepest penetration of the skin by any master, over the obstacles.
double penetration(const Model& model, const State& state) {
    double deepest = 0.0;
    for (const Obstacle& o : model.contact.obstacles)
        for (int i = 0; i < model.masters; ++i) {
            double n[3];
            deepest = std::max(deepest,
                               model.contact.skin - signed_distance(o, &state.position[3 * i], n));
        }
    return deepest;
}

struct RunRecord {
    double deepest = 0.0;         // largest penetration of the skin (m)
    double balance_error = 0.0;   // largest |balance(t) - balance(0)|
    double energy_scale = 0.0;    // largest kinetic energy or |external work|
    double largest_contact = 0.0; // largest contact energy seen
    State final;
};

RunRecord run(const Model& model, State state, double dt, double duration) {
    RunRecord record;
    const double initial = energies(model, state).balance();
    for (int n = 0; n < static_cast<int>(std::lround(duration / dt)); ++n) {
        step(model, state, dt);
        const Energies e = energies(model, state);
        record.deepest = std::max(record.deepest, penetration(model, state));
        record.balance_error = std::max(record.balance_error, std::fabs(e.balance() - initial));
        record.energy_scale =
            std::max({record.energy_scale, e.kinetic(), std::fabs(e.external_work)});
        record.largest_contact = std::max(record.largest_contact, e.contact);
    }
    record.final = std::move(state);
    return record;
}

State moving(const Model& model, double vx, double vy, double vz) {
    State state = make_rest_state(model);
    const double v[3] = {vx, vy, vz};
    set_uniform_velocity(model, state, v);
    return state;
}

} // namespace

TEST_CASE("signed distances and outward normals of the obstacles", "[contact]") {
    const auto check = [](const Obstacle& o, std::vector<double> point, double distance,
                          std::vector<double> normal) {
        double n[3];
        CHECK(signed_distance(o, point.data(), n) == Approx(distance).margin(1e-14));
        for (int k = 0; k < 3; ++k)
            CHECK(n[k] == Approx(normal[k]).margin(1e-14));
    };
    Obstacle tilted = plane(1.0, 0, 3, 4); // stored normalised by the model, here by hand
    tilted.axis[1] = 0.6, tilted.axis[2] = 0.8;
    check(tilted, {5, 1, 2}, 0.6 + 0.8, {0, 0.6, 0.8});
    check(sphere(1, 0, 0, 0.5), {1, 0, 2}, 1.5, {0, 0, 1});
    check(sphere(1, 0, 0, 0.5), {1, -0.25, 0}, -0.25, {0, -1, 0});
    Obstacle box;
    box.kind = ObstacleKind::box;
    box.center[0] = 1, box.half_extent[0] = 1, box.half_extent[1] = 2, box.half_extent[2] = 3;
    check(box, {1, 0, 4}, 1.0, {0, 0, 1}); // over a face
    check(box, {3, 2 + 2, 0}, std::sqrt(1.0 + 4.0), {1 / std::sqrt(5.0), 2 / std::sqrt(5.0), 0});
    check(box, {0.25, 1, -2}, -0.25, {-1, 0, 0}); // inside: nearest face
    Obstacle cylinder;
    cylinder.kind = ObstacleKind::cylinder;
    cylinder.axis[0] = 1, cylinder.axis[2] = 0, cylinder.radius = 1, cylinder.half_extent[0] = 2;
    check(cylinder, {0.5, 0, 3}, 2.0, {0, 0, 1});      // side
    check(cylinder, {-4, 0.5, 0}, 2.0, {-1, 0, 0});    // cap
    check(cylinder, {5, 0, -5}, 5.0, {0.6, 0, -0.8});  // rim
    check(cylinder, {1.75, 0, 0.5}, -0.25, {1, 0, 0}); // inside near the cap
    check(cylinder, {0, -0.75, 0}, -0.25, {0, -1, 0}); // inside near the side

    // The normal is the gradient of the distance (central differences, off the edges).
    for (const Obstacle& o : {tilted, sphere(1, 0, 0, 0.5), box, cylinder}) {
        const double point[3] = {2.3, 2.9, 3.7};
        double n[3], scratch[3];
        signed_distance(o, point, n);
        for (int k = 0; k < 3; ++k) {
            double plus[3] = {point[0], point[1], point[2]},
                   minus[3] = {point[0], point[1], point[2]};
            plus[k] += 1e-6, minus[k] -= 1e-6;
            const double slope =
                (signed_distance(o, plus, scratch) - signed_distance(o, minus, scratch)) / 2e-6;
            CHECK(slope == Approx(n[k]).margin(1e-8));
        }
    }
}

TEST_CASE("the contact force is minus the gradient of the contact energy", "[contact]") {
    const Model model = build_model(unit_plate(), plate_settings({sphere(0.5, 0.5, -0.3, 0.31)}));
    State state = make_rest_state(model);
    REQUIRE(energies(model, state).contact > 0.0);
    const Model free_model = build_model(unit_plate(), plate_settings({}));
    State free_state = make_rest_state(free_model);
    const auto contact_energy = [&](int dof, double shift) {
        State probe = state;
        probe.position[dof] += shift;
        compute_forces(model, probe);
        return energies(model, probe).contact;
    };
    int touching = 0;
    for (int i = 0; i < model.masters; ++i)
        for (int k = 0; k < 3; ++k) {
            const int dof = 3 * i + k;
            const double h = 1e-7;
            const double expected = -(contact_energy(dof, h) - contact_energy(dof, -h)) / (2 * h);
            const double contact_force = state.force[dof] - free_state.force[dof];
            CHECK(contact_force ==
                  Approx(expected).margin(1e-6 * model.contact.master_stiffness[i] *
                                          model.contact.skin));
            touching += contact_force != 0.0;
        }
    CHECK(touching > 0);
}

TEST_CASE("the default stiffness puts the contact frequency at the elastic one", "[contact]") {
    const Model model = build_model(unit_plate(), plate_settings({plane(-1)}));
    const double omega = 2.0 / formula_time_step(model);
    CHECK(model.contact.stiffness == Approx(density * thickness * omega * omega));
    CHECK(model.contact.skin == Approx(0.5 * thickness));
    for (int i = 0; i < model.masters; ++i)
        CHECK(model.contact.master_stiffness[i] / model.mass[i] == Approx(omega * omega));
    ContactSettings explicit_settings;
    explicit_settings.stiffness = 123.0, explicit_settings.distance = 0.01;
    const Model set = build_model(unit_plate(), plate_settings({plane(-1)}, explicit_settings));
    CHECK(set.contact.stiffness == 123.0);
    CHECK(set.contact.skin == 0.01);
}

// The penalty force has a kink at p = 0 and a bounce lasts a few steps at the stable step, so
// the energy error at one dt depends on where the steps fall; over a factor 4 in dt it still
// falls by more than 8 (16 for second order, 4 for first).
constexpr double coarse_safety = 0.4, fine_safety = 0.1;

TEST_CASE("a plate dropped flat on a plane bounces within the skin", "[contact]") {
    const Model model = build_model(unit_plate(0.05), plate_settings({plane(0.0)}));
    const RunRecord r = run(model, moving(model, 0, 0, -1.0), 0.9 * stable_time_step(model), 0.1);
    // Rigid impact at v: each master stops within v / omega_c = v sqrt(rho h / stiffness).
    const double expected_depth = 1.0 * std::sqrt(density * thickness / model.contact.stiffness);
    CHECK(r.deepest > 0.8 * expected_depth);
    CHECK(r.deepest < 1.25 * expected_depth);
    CHECK(r.deepest < 0.05 * model.contact.skin);
    for (int i = 0; i < model.masters; ++i)
        CHECK(r.final.velocity[3 * i + 2] > 0.0); // bounced
    CHECK(energies(model, r.final).contact == 0.0);
}

TEST_CASE("a tilted plate dropped on a plane stays within the skin and conserves energy to "
          "second order",
          "[contact][conservation]") {
    // Tilted so one edge lands first and the plate bends and whips: a real impact.
    const Model model = build_model(unit_plate(0.05), plate_settings({plane(0.0, 0.2, 0.0, 1.0)}));
    const auto record = [&](double safety) {
        return run(model, moving(model, 0, 0, -1.0), safety * stable_time_step(model), 0.2);
    };
    const RunRecord at_limit = record(0.9), coarse = record(coarse_safety),
                    fine = record(fine_safety);
    REQUIRE(coarse.largest_contact > 0.0);
    CHECK(at_limit.deepest < 0.1 * model.contact.skin);
    CHECK(fine.balance_error < 2e-3 * fine.energy_scale);
    CHECK(coarse.balance_error / fine.balance_error > 8.0);
}

TEST_CASE("a plate falling under gravity onto a sphere drapes without penetrating it",
          "[contact][conservation]") {
    ModelSettings settings = plate_settings({sphere(0.5, 0.5, -0.35, 0.3)});
    settings.loads = {gravity(0, 0, -9.81)};
    const Model model = build_model(unit_plate(), settings);
    const auto record = [&](double safety) {
        return run(model, make_rest_state(model), safety * stable_time_step(model), 0.4);
    };
    const RunRecord at_limit = record(0.9), coarse = record(coarse_safety),
                    fine = record(fine_safety);
    REQUIRE(coarse.largest_contact > 0.0);
    CHECK(at_limit.deepest < 0.1 * model.contact.skin);
    // The centre rests on the sphere while the rim falls past it.
    const int centre = nearest_master(model, std::vector<double>{0.5, 0.5, 0.0}.data());
    CHECK(at_limit.final.position[3 * centre + 2] ==
          Approx(-0.05 + model.contact.skin).margin(0.1 * model.contact.skin));
    CHECK(at_limit.final.position[2] < at_limit.final.position[3 * centre + 2] - 0.05);
    CHECK(fine.balance_error < 2e-3 * fine.energy_scale);
    INFO("balance error at safety 0.4: " << coarse.balance_error
                                         << ", at 0.1: " << fine.balance_error);
    // Measured 5.7 (0.022 against 0.0038): more than first order, but where the rim's steps
    // fall as it slides off the sphere's kinked penalty moves single errors.
    CHECK(coarse.balance_error / fine.balance_error > 5.0);
}

TEST_CASE("with friction the dissipated work closes the energy balance", "[contact][friction]") {
    ContactSettings contact;
    contact.friction = 0.4;
    ModelSettings settings = plate_settings({sphere(0.5, 0.5, -0.35, 0.3)}, contact);
    settings.loads = {gravity(3.0, 0, -9.81)}; // pulls the plate sideways over the sphere
    const Model model = build_model(unit_plate(), settings);
    const auto record = [&](double safety) {
        return run(model, moving(model, 0.5, 0, 0), safety * stable_time_step(model), 0.4);
    };
    const RunRecord coarse = record(coarse_safety), fine = record(fine_safety);
    REQUIRE(coarse.largest_contact > 0.0);
    CHECK(fine.final.dissipated > 0.01 * fine.energy_scale);
    CHECK(fine.balance_error < 2e-3 * fine.energy_scale);
    CHECK(coarse.balance_error / fine.balance_error > 8.0);
}

TEST_CASE("a plate sliding down an incline with Coulomb friction decelerates at "
          "g (mu cos a - sin a) and then sticks",
          "[contact][friction]") {
    // The plane stays z = 0 and gravity is tilted by a instead: the same physics.
    const double angle = 10.0 * M_PI / 180.0, mu = 0.5, g = 9.81, v0 = 1.0;
    ContactSettings contact;
    contact.friction = mu;
    ModelSettings settings = plate_settings({plane(0.0)}, contact);
    settings.loads = {gravity(-g * std::sin(angle), 0, -g * std::cos(angle))};
    const Model probe = build_model(unit_plate(), settings);
    // Resting at the penetration where the penalty carries the weight: k p = m g cos a.
    const double resting =
        probe.contact.skin - g * std::cos(angle) * density * thickness / probe.contact.stiffness;
    const Model model = build_model(unit_plate(resting), settings);
    State state = moving(model, -v0, 0, 0);
    const double initial_balance = energies(model, state).balance();
    const double dt = 0.9 * stable_time_step(model);
    const double deceleration = g * (mu * std::cos(angle) - std::sin(angle));
    const int sliding_steps = static_cast<int>(0.5 * v0 / deceleration / dt);
    for (int n = 0; n < sliding_steps; ++n)
        step(model, state, dt);
    const double expected = -v0 + deceleration * sliding_steps * dt;
    for (int i = 0; i < model.masters; ++i) {
        CHECK(state.velocity[3 * i] == Approx(expected).epsilon(1e-6));
        CHECK(std::fabs(state.velocity[3 * i + 2]) < 1e-9);
    }
    const double kinetic0 = 0.5 * model.total_mass() * v0 * v0;
    CHECK(std::fabs(energies(model, state).balance() - initial_balance) < 1e-6 * kinetic0);
    CHECK(state.dissipated > 0.5 * kinetic0);
    // Past the stopping time static friction holds it exactly: no creep.
    for (int n = 0; n < 3 * sliding_steps; ++n)
        step(model, state, dt);
    const double stopped_at = state.position[0];
    for (int n = 0; n < 100; ++n)
        step(model, state, dt);
    CHECK(std::fabs(state.position[0] - stopped_at) < 1e-12);
    CHECK(std::fabs(state.velocity[0]) < 1e-15);
}

TEST_CASE("a plate away from its obstacles steps bit-identically to one without", "[contact]") {
    PlateSpec spec;
    spec.clamp_x_min = true;
    spec.rotations = Rotations::finite;
    const Model bare = plate_model(spec);
    REQUIRE(bare.bare_kernel());
    RectangleSpec rectangle{spec.size_x, spec.size_y, spec.spacing, false, false};
    const ShellGeometry geometry = make_rectangle(rectangle);
    ModelSettings settings;
    settings.thickness = spec.thickness;
    settings.material = spec.material;
    settings.rotations = spec.rotations;
    settings.support = bare.support;
    ContactSettings friction;
    friction.friction = 0.5;
    settings.contact = friction;
    settings.obstacles = {plane(-1.0), sphere(0.5, 0.5, 2.0, 0.5)};
    const Model with = build_model(geometry, settings);
    REQUIRE_FALSE(with.bare_kernel());
    State a = make_rest_state(bare), b = make_rest_state(with);
    set_cantilever_mode(bare, a, 0, 1, 0.1);
    set_cantilever_mode(with, b, 0, 1, 0.1);
    const double dt = 0.9 * stable_time_step(bare);
    for (int n = 0; n < 200; ++n) {
        step(bare, a, dt);
        step(with, b, dt);
    }
    CHECK(same_bits(a.position, b.position));
    CHECK(same_bits(a.velocity, b.velocity));
    CHECK(energies(with, b).contact == 0.0);
    CHECK(b.dissipated == 0.0);
}

TEST_CASE("the stable step accounts for the contact stiffness", "[contact][stability]") {
    const Model free_model = build_model(unit_plate(), plate_settings({}));
    const double elastic = stable_time_step(free_model);
    const Model automatic = build_model(unit_plate(), plate_settings({plane(-1.0)}));
    const double omega_c2 = automatic.contact.stiffness / (density * thickness);
    CHECK(stable_time_step(automatic) ==
          Approx(2.0 / std::sqrt(4.0 / (elastic * elastic) + omega_c2)));
    // omega_c from the formula step is at most the measured omega_max: at most 1/sqrt(2).
    CHECK(stable_time_step(automatic) >= elastic / std::sqrt(2.0));

    // 100 times stiffer, the plate resting on the plane under gravity and slightly disturbed,
    // so every master stays in contact and the system is linear: at 0.9 of the step the
    // energy stays bounded, at the elastic step it grows without bound.
    ContactSettings stiff;
    stiff.stiffness = 100.0 * automatic.contact.stiffness;
    ModelSettings settings = plate_settings({plane(0.0)}, stiff);
    settings.loads = {gravity(0, 0, -9.81)};
    const double skin = 0.5 * thickness;
    const double resting = skin - 9.81 * density * thickness / stiff.stiffness;
    const Model model = build_model(unit_plate(resting), settings);
    const double dt = stable_time_step(model);
    CHECK(dt < 0.15 * elastic);
    const auto disturbed_run = [&](double time_step, double& shallowest) {
        State state = make_rest_state(model);
        RandomPerturbation p;
        p.velocity = 1e-5;
        add_random_perturbation(model, state, p);
        const double initial = energies(model, state).balance();
        const double disturbance = energies(model, state).kinetic();
        double worst = 0.0;
        shallowest = INFINITY;
        for (int n = 0; n < static_cast<int>(0.05 / time_step); ++n) {
            step(model, state, time_step);
            worst = std::max(worst, std::fabs(energies(model, state).balance() - initial));
            for (int i = 0; i < model.masters; ++i)
                shallowest = std::min(shallowest, skin - state.position[3 * i + 2]);
        }
        return worst / disturbance;
    };
    double shallowest = 0.0;
    CHECK(disturbed_run(0.9 * dt, shallowest) < 10.0);
    CHECK(shallowest > 0.0); // never left the contact: the linear regime
    CHECK(!(disturbed_run(0.9 * elastic, shallowest) < 1e6));
}

TEST_CASE("contact with friction is bit-identical on 1 and 2 threads", "[contact][threads]") {
    ContactSettings contact;
    contact.friction = 0.3;
    ModelSettings settings = plate_settings({sphere(0.5, 0.5, -0.35, 0.3), plane(-0.3)}, contact);
    settings.loads = {gravity(2.0, 0, -9.81)};
    const Model model = build_model(unit_plate(), settings);
    const double dt = 0.9 * stable_time_step(model);
    const auto run_on = [&](int threads) {
        omp_set_num_threads(threads);
        State state = make_rest_state(model);
        for (int n = 0; n < 300; ++n)
            step(model, state, dt);
        return state;
    };
    const int previous = omp_get_max_threads();
    const State one = run_on(1), two = run_on(2);
    omp_set_num_threads(previous);
    REQUIRE(one.dissipated > 0.0);
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.velocity, two.velocity));
    CHECK(one.dissipated == two.dissipated);
    CHECK(energies(model, one).contact == energies(model, two).contact);
}

TEST_CASE("invalid contact settings are rejected, naming the setting", "[contact]") {
    const auto message = [](const std::vector<Obstacle>& obstacles, ContactSettings contact,
                            SelfContactSettings self = {}) {
        ModelSettings settings = plate_settings(obstacles, contact);
        settings.self_contact = self;
        try {
            build_model(unit_plate(), settings);
        } catch (const std::invalid_argument& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    const auto contains = [](const std::string& text, const std::string& part) {
        INFO(text);
        CHECK(text.find(part) != std::string::npos);
    };
    ContactSettings negative;
    negative.stiffness = -1;
    contains(message({}, negative), "contact.stiffness");
    negative = {};
    negative.friction = -0.1;
    contains(message({}, negative), "contact.friction");
    negative = {};
    negative.distance = -0.1;
    contains(message({}, negative), "contact.distance");
    SelfContactSettings self;
    self.enabled = true;
    self.distance = -1;
    contains(message({}, {}, self), "self_contact.distance");
    self.distance = 0, self.stiffness = -1;
    contains(message({}, {}, self), "self_contact.stiffness");

    Obstacle flat = plane(0, 0, 0, 0);
    contains(message({plane(-1), flat}, {}), "obstacle 2 (plane): normal");
    contains(message({sphere(0, 0, 0, 0)}, {}), "obstacle 1 (sphere): radius");
    Obstacle box;
    box.kind = ObstacleKind::box;
    box.half_extent[1] = -0.5; // min > max along y
    contains(message({box}, {}), "obstacle 1 (box): min must not exceed max");
    Obstacle cylinder;
    cylinder.kind = ObstacleKind::cylinder;
    cylinder.radius = 1, cylinder.half_extent[0] = 1;
    cylinder.axis[2] = 0;
    contains(message({cylinder}, {}), "obstacle 1 (cylinder): axis");
    cylinder.axis[2] = 1, cylinder.radius = 0;
    contains(message({cylinder}, {}), "obstacle 1 (cylinder): radius");
    cylinder.radius = 1, cylinder.half_extent[0] = 0;
    contains(message({cylinder}, {}), "obstacle 1 (cylinder): length");
    Obstacle far = sphere(0, 0, 0, 1);
    far.center[0] = NAN;
    contains(message({far}, {}), "obstacle 1 (sphere): center");
    CHECK(message({plane(-1), sphere(0, 0, 5, 1)}, {}) == "no error");
}
