// Contact of the shell with fixed analytic obstacles (plane, sphere, box, cylinder): a penalty
// potential on each master's penetration of the obstacle's skin, which enters the energy, and
// Coulomb friction, which removes energy and is counted as dissipated. A model without
// obstacles never calls into this file: the step runs the bare kernel.
#pragma once

#include "self_contact.hpp"

#include <vector>

namespace hmps {

struct Model;
struct ModelSettings;
struct State;

enum class ObstacleKind { plane, sphere, box, cylinder };

struct Obstacle {
    ObstacleKind kind = ObstacleKind::plane;
    double center[3] = {0, 0, 0}; // plane: a point on it; others: the centre
    double axis[3] = {0, 0, 1};   // plane: unit normal towards the free side; cylinder: unit axis
    double radius = 0.0;          // sphere, cylinder (m)
    double half_extent[3] = {0, 0, 0}; // box: half sizes along x, y, z (axis-aligned, m);
                                       // cylinder: [0] is the half length along the axis
};

struct ContactSettings {
    // N/m^3: normal force per reference area and metre of penetration. 0 picks
    // default_contact_stiffness(): the contact frequency sqrt(k_i / m_i) = sqrt(stiffness /
    // (rho h)) equals the highest elastic frequency, so the stable step shrinks by 1/sqrt(2).
    double stiffness = 0.0;
    double friction = 0.0; // Coulomb coefficient (-)
    double distance =
        0.0; // m: skin between the mid-surface and an obstacle (0: half the thickness)
};

// Signed distance of a point to an obstacle's surface, positive outside, and the outward unit
// normal (the gradient of the distance).
double signed_distance(const Obstacle& obstacle, const double point[3], double normal[3]);

// What the model keeps: settings resolved (defaults filled in, axes normalised) and the
// per-master penalty stiffness.
struct ContactModel {
    std::vector<Obstacle> obstacles;
    double skin = 0.0;                    // m: penetration p = skin - signed distance
    double stiffness = 0.0;               // N/m^3 resolved
    std::vector<double> master_stiffness; // k_i = stiffness * A_i (N/m), with obstacles only
    SelfContactModel self;
    bool active() const { return !obstacles.empty() || self.enabled; }
};

// rho h omega^2 with omega = 2 / formula_time_step(model) (the highest elastic frequency, from
// the lattice formula so that building a model needs no eigenvalue iteration).
double default_contact_stiffness(const Model& model);

// Validates the obstacles, contact and self-contact settings (std::invalid_argument naming
// the setting) and resolves them against a model whose masses and stencils are built.
ContactModel make_contact_model(const Model& model, const ModelSettings& settings);

// Sizes the state's contact buffers (per-master energy and normal force, the spatial hash).
void allocate_contact_buffers(const Model& model, State& state);

// Adds the obstacle and self-contact penalty forces at the current positions to state.force,
// and sets state.contact_energy and state.contact_normal_force. Only for an active model.
void add_contact_forces(const Model& model, State& state);

// Coulomb friction after a kick, for masters pressed on an obstacle: the tangential velocity
// changes by -min(|v_t|, dt mu |f_n| / m) along v_t, so it can stop sliding but never reverse
// it (stable for any dt). The energy it removes goes into state.dissipated. After the first
// half kick (kicked_dt = dt/2, state.force still the forces that kicked), the leapfrog's
// energy at the step's end sees the impulse as if applied before that kick (the drift and
// the potential follow the velocities after friction), so it is counted on v - kicked_dt f/m;
// after the last kick (kicked_dt = 0) it is the plain drop in kinetic energy.
void apply_friction(const Model& model, State& state, double dt, double kicked_dt);

// The master furthest inside an obstacle's surface at the state's positions: its signed
// distance (negative inside) and the obstacle's index; master -1 without obstacles. Deep
// inside a curved obstacle the penalty force k p turns with the normal, a stiffness k p / r
// (r the distance to the centre or axis) that the stable step follows: a shell started
// within a cylinder of radius 1e9 m got a step of 1e-11 s.
struct Penetration {
    int master = -1, obstacle = -1;
    double distance = 0.0; // m
};
Penetration deepest_penetration(const Model& model, const State& state);

// Largest squared contact frequency max_i k_i / m_i (obstacles) plus the self-contact one;
// 0 without contact. The stable step is 2 / sqrt(omega_elastic^2 + this).
double contact_frequency_squared(const Model& model);

} // namespace hmps
