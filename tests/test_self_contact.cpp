// Self-contact: exclusions, the pair penalty as a potential, two layers colliding without
// coming closer than the contact distance or passing through each other, energy balance,
// the stable step, the rest lattice untouched, and thread independence.
#include "physics_support.hpp"

#include "engine/contact.hpp"
#include "engine/stability.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace hmps;
using namespace hmps::test;

namespace {

constexpr double thickness = 0.05, density = 1000.0, spacing = 0.125;

ShellGeometry plate_geometry() {
    return make_rectangle({1.0, 1.0, spacing});
}

// Two unit plates, the second one `gap` above the first and shifted in-plane by (sx, sy).
ShellGeometry two_layers(double gap, double sx, double sy) {
    ShellGeometry g = plate_geometry();
    const ShellGeometry top = g;
    const int masters = g.masters(), corners = static_cast<int>(g.face_vertex.size());
    const double shift[3] = {sx, sy, gap};
    for (std::size_t k = 0; k < top.position.size(); ++k)
        g.position.push_back(top.position[k] + shift[k % 3]);
    g.normal.insert(g.normal.end(), top.normal.begin(), top.normal.end());
    for (std::size_t f = 1; f < top.face_offset.size(); ++f)
        g.face_offset.push_back(top.face_offset[f] + corners);
    for (int v : top.face_vertex)
        g.face_vertex.push_back(v + masters);
    for (std::size_t k = 0; k < top.face_corner_position.size(); ++k)
        g.face_corner_position.push_back(top.face_corner_position[k] + shift[k % 3]);
    return g;
}

ModelSettings settings_with(SelfContactSettings self) {
    ModelSettings settings;
    settings.thickness = thickness;
    settings.material = {1.0e6, 0.3, density};
    settings.rotations = Rotations::finite;
    settings.self_contact = self;
    return settings;
}

SelfContactSettings enabled(double stiffness = 0.0) {
    SelfContactSettings self;
    self.enabled = true;
    self.stiffness = stiffness;
    return self;
}

bool excluded(const Model& model, int i, int j) {
    const SelfContactModel& sc = model.contact.self;
    return std::binary_search(sc.exclusion_master.begin() + sc.exclusion_offset[i],
                              sc.exclusion_master.begin() + sc.exclusion_offset[i + 1], j);
}

// Smallest distance between two masters that may interact, by brute force.
double closest_pair(const Model& model, const State& state) {
    double closest = INFINITY;
    for (int i = 0; i < model.masters; ++i)
        for (int j = i + 1; j < model.masters; ++j) {
            if (excluded(model, i, j)) continue;
            const double* a = &state.position[3 * i];
            const double* b = &state.position[3 * j];
            closest = std::min(closest, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
        }
    return closest;
}

// Layers start 2.5 d apart and close at 1 m/s (each at 0.5 m/s, so the momentum is zero).
State approaching(const Model& model) {
    State state = make_rest_state(model);
    const int half = model.masters / 2;
    for (int i = 0; i < model.masters; ++i)
        state.velocity[3 * i + 2] = i < half ? 0.5 : -0.5;
    finish_state_edit(model, state);
    return state;
}

struct Collision {
    double closest = INFINITY, balance_error = 0.0, kinetic0 = 0.0, largest_contact = 0.0;
    State final;
};

Collision collide(const Model& model, double safety, double duration, bool track_pairs = true) {
    State state = approaching(model);
    const double dt = safety * stable_time_step(model);
    Collision c;
    const Energies start = energies(model, state);
    c.kinetic0 = start.kinetic();
    for (int n = 0; n < static_cast<int>(std::lround(duration / dt)); ++n) {
        step(model, state, dt);
        const Energies e = energies(model, state);
        c.balance_error = std::max(c.balance_error, std::fabs(e.balance() - start.balance()));
        c.largest_contact = std::max(c.largest_contact, e.contact);
        if (track_pairs) c.closest = std::min(c.closest, closest_pair(model, state));
    }
    c.final = std::move(state);
    return c;
}

double mean_z(const State& state, int begin, int end) {
    double sum = 0;
    for (int i = begin; i < end; ++i)
        sum += state.position[3 * i + 2];
    return sum / (end - begin);
}

} // namespace

TEST_CASE("the automatic contact distance and the exclusions", "[self_contact]") {
    const Model model = build_model(plate_geometry(), settings_with(enabled()));
    const SelfContactModel& sc = model.contact.self;
    CHECK(sc.distance == Approx(std::max(thickness, spacing)));
    CHECK(sc.stiffness == Approx(0.25 * default_contact_stiffness(model)));
    // Every stencil partner and every reference neighbour within 1.5 d is excluded, and
    // nothing else; the lists are symmetric.
    for (int i = 0; i < model.masters; ++i)
        for (int j = 0; j < model.masters; ++j) {
            if (i == j) continue;
            const double* a = &model.reference_position[3 * i];
            const double* b = &model.reference_position[3 * j];
            const double distance = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
            bool share = false;
            for (int s = 0; s < model.slaves && !share; ++s) {
                const auto begin = model.stencil_master.begin() + model.stencil_offset[s];
                const auto end = model.stencil_master.begin() + model.stencil_offset[s + 1];
                share = std::find(begin, end, i) != end && std::find(begin, end, j) != end;
            }
            CHECK(excluded(model, i, j) == (share || distance < 1.5 * sc.distance));
        }
    // The rest lattice is contact-free.
    CHECK(closest_pair(model, make_rest_state(model)) > sc.distance);
    SelfContactSettings set = enabled(77.0);
    set.distance = 0.2;
    const Model explicit_model = build_model(plate_geometry(), settings_with(set));
    CHECK(explicit_model.contact.self.distance == 0.2);
    CHECK(explicit_model.contact.self.stiffness == 77.0);
    ModelSettings with_contact = settings_with(enabled());
    with_contact.contact.stiffness = 55.0;
    CHECK(build_model(plate_geometry(), with_contact).contact.self.stiffness == 55.0);
}

TEST_CASE("the self-contact force is minus the gradient of its energy", "[self_contact]") {
    // Built apart (layers closer than 1.5 d in the reference would never interact), then the
    // top layer is lowered to 0.6 d above the bottom one.
    const double d = std::max(thickness, spacing);
    const ShellGeometry layers = two_layers(2.5 * d, 0.3 * spacing, 0.2 * spacing);
    const Model model = build_model(layers, settings_with(enabled()));
    const Model free_model = build_model(layers, settings_with({}));
    State state = make_rest_state(model), free_state = make_rest_state(free_model);
    for (int i = model.masters / 2; i < model.masters; ++i) {
        state.position[3 * i + 2] -= 1.9 * d;
        free_state.position[3 * i + 2] -= 1.9 * d;
    }
    finish_state_edit(model, state);
    finish_state_edit(free_model, free_state);
    REQUIRE(energies(model, state).contact > 0.0);
    const auto contact_energy = [&](int dof, double shift) {
        State probe = state;
        probe.position[dof] += shift;
        compute_forces(model, probe);
        return energies(model, probe).contact;
    };
    const double k = model.contact.self.stiffness * spacing * spacing;
    double net[3] = {0, 0, 0};
    for (int dof = 0; dof < 3 * model.masters; ++dof) {
        const double h = 1e-7;
        const double expected = -(contact_energy(dof, h) - contact_energy(dof, -h)) / (2 * h);
        const double force = state.force[dof] - free_state.force[dof];
        CHECK(force == Approx(expected).margin(1e-6 * k * d));
        net[dof % 3] += force;
    }
    for (double component : net) // pairs act equally and oppositely
        CHECK(std::fabs(component) < 1e-9 * k * d);
}

TEST_CASE("two layers colliding stay a contact distance apart and conserve energy to "
          "second order",
          "[self_contact][conservation]") {
    const double d = std::max(thickness, spacing);
    // Aligned, and shifted by half a cell, where a master meets the centre of the other
    // layer's cell: the case a contact distance below spacing / sqrt(2) lets pass through.
    for (double shift : {0.0, 0.5 * spacing}) {
        INFO("in-plane shift " << shift);
        const Model model =
            build_model(two_layers(2.5 * d, shift, shift), settings_with(enabled()));
        const Collision at_limit = collide(model, 0.9, 0.4);
        REQUIRE(at_limit.largest_contact > 0.0);
        CHECK(at_limit.closest > 0.95 * d);
        const int half = model.masters / 2;
        CHECK(mean_z(at_limit.final, half, model.masters) > mean_z(at_limit.final, 0, half) + d);
        CHECK(at_limit.final.velocity[3 * half + 2] > 0.0); // rebounded
        // As for obstacles (test_contact.cpp): the kink at r = d makes the error at one step
        // depend on where the steps fall, but over a factor 4 in dt it falls by more than 8.
        const Collision coarse = collide(model, 0.4, 0.4, false),
                        fine = collide(model, 0.1, 0.4, false);
        CHECK(fine.balance_error < 5e-3 * fine.kinetic0);
        CHECK(coarse.balance_error / fine.balance_error > 8.0);
    }
}

TEST_CASE("candidate lists kept across steps give the bits of lists rebuilt every step, and "
          "are rebuilt only after a master has moved half the skin",
          "[self_contact]") {
    const double d = std::max(thickness, spacing);
    const Model model =
        build_model(two_layers(2.5 * d, 0.3 * spacing, 0.1 * spacing), settings_with(enabled()));
    const double dt = 0.9 * stable_time_step(model);
    const int steps = static_cast<int>(0.4 / dt);
    double largest_contact = 0.0;
    const auto run = [&](bool rebuild_every_step) {
        State state = approaching(model);
        for (int n = 0; n < steps; ++n) {
            if (rebuild_every_step) state.contact_list_reach = 0.0;
            step(model, state, dt);
            largest_contact = std::max(largest_contact, energies(model, state).contact);
        }
        return state;
    };
    const State kept = run(false), rebuilt = run(true);
    INFO(steps << " steps, " << kept.contact_list_builds << " list builds");
    REQUIRE(largest_contact > 0.0); // the layers touch and rebound
    CHECK(same_bits(kept.position, rebuilt.position));
    CHECK(same_bits(kept.velocity, rebuilt.velocity));
    CHECK(rebuilt.contact_list_builds > steps);
    // Each layer moves 0.5 m/s until it touches: half the skin (d / 2) takes 0.125 s.
    CHECK(kept.contact_list_builds >= 2);
    CHECK(kept.contact_list_builds * 10 < steps);
}

TEST_CASE("the stable step accounts for the self-contact stiffness", "[self_contact][stability]") {
    const double d = std::max(thickness, spacing);
    const Model free_model = build_model(two_layers(2.5 * d, 0, 0), settings_with({}));
    const double elastic = stable_time_step(free_model);
    const Model automatic = build_model(two_layers(2.5 * d, 0, 0), settings_with(enabled()));
    CHECK(stable_time_step(automatic) < elastic);
    CHECK(stable_time_step(automatic) >= elastic / std::sqrt(2.0));
    // 100 times stiffer, a stack at rest under gravity, slightly disturbed: the top layer on
    // the bottom one (self-contact), the bottom one on a plane, every pair staying in contact
    // (a linear system). At 0.9 of the step the energy stays bounded, at the elastic step it
    // grows without bound.
    const double g = 9.81, stiffness = 25.0 * default_contact_stiffness(free_model);
    const double skin = 0.5 * thickness, weight_per_area = density * thickness * g;
    const double bottom = skin - 2.0 * weight_per_area / stiffness;
    ShellGeometry stack = two_layers(2.5 * d, 0, 0); // lowered into contact in the state
    for (std::size_t k = 2; k < stack.position.size(); k += 3)
        stack.position[k] += bottom, stack.face_corner_position[k] += bottom;
    ModelSettings settings = settings_with(enabled());
    settings.contact.stiffness = stiffness;
    Obstacle floor;
    settings.obstacles = {floor};
    LoadSpec weight;
    weight.vector[2] = -g;
    settings.loads = {weight};
    const Model model = build_model(stack, settings);
    const double dt = stable_time_step(model);
    CHECK(dt < 0.15 * elastic);
    const auto disturbed_run = [&](double time_step, double& loosest) {
        State state = make_rest_state(model);
        const int half = model.masters / 2;
        for (int i = half; i < model.masters; ++i)
            state.position[3 * i + 2] -= 2.5 * d - (d - weight_per_area / stiffness);
        RandomPerturbation p;
        p.velocity = 1e-5;
        add_random_perturbation(model, state, p);
        const double initial = energies(model, state).balance();
        const double disturbance = energies(model, state).kinetic();
        double worst = 0.0;
        loosest = -INFINITY;
        for (int n = 0; n < static_cast<int>(0.05 / time_step); ++n) {
            step(model, state, time_step);
            worst = std::max(worst, std::fabs(energies(model, state).balance() - initial));
            for (int i = 0; i < half; ++i)
                loosest = std::max(loosest, state.position[3 * (i + half) + 2] -
                                                state.position[3 * i + 2] - d);
        }
        return worst / disturbance;
    };
    double loosest = 0.0;
    CHECK(disturbed_run(0.9 * dt, loosest) < 10.0);
    CHECK(loosest < 0.0); // the layers never separated: the linear regime
    CHECK(!(disturbed_run(0.9 * elastic, loosest) < 1e6));
}

TEST_CASE("self-contact leaves a plate that never folds bit-identical to one without",
          "[self_contact]") {
    PlateSpec spec;
    spec.clamp_x_min = true;
    spec.rotations = Rotations::finite;
    const Model bare = plate_model(spec);
    ModelSettings settings = settings_with(enabled());
    settings.thickness = spec.thickness;
    settings.material = spec.material;
    settings.support = bare.support;
    const Model with = build_model(make_rectangle({1.0, 1.0, spec.spacing}), settings);
    REQUIRE(with.contact.self.enabled);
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
}

TEST_CASE("self-contact is bit-identical on 1 and 2 threads", "[self_contact][threads]") {
    const double d = std::max(thickness, spacing);
    const Model model =
        build_model(two_layers(2.5 * d, 0.3 * spacing, 0.1 * spacing), settings_with(enabled()));
    const double dt = 0.9 * stable_time_step(model);
    const auto run_on = [&](int threads) {
        omp_set_num_threads(threads);
        State state = approaching(model);
        for (int n = 0; n < static_cast<int>(0.3 / dt); ++n)
            step(model, state, dt);
        return state;
    };
    const int previous = omp_get_max_threads();
    const State one = run_on(1), two = run_on(2);
    omp_set_num_threads(previous);
    CHECK(same_bits(one.position, two.position));
    CHECK(same_bits(one.velocity, two.velocity));
    CHECK(one.hash_master == two.hash_master);
    CHECK(energies(model, one).contact == energies(model, two).contact);
}
