// Diagnostics from synchronous positions and velocities (valid after step()).
#pragma once

#include "state.hpp"

namespace hmps {

struct Energies {
    double kinetic_translational = 0, kinetic_rotational = 0;
    double membrane = 0, shear = 0, bending = 0;
    double contact = 0;       // penalty potential of obstacle and self-contact
    double external_work = 0; // done by the loads and prescribed motion since t = 0
    double dissipated = 0;    // removed by damping and friction since t = 0
    double kinetic() const { return kinetic_translational + kinetic_rotational; }
    double strain() const { return membrane + shear + bending; }
    double total() const { return kinetic() + strain() + contact; }
    // Conserved whatever the scene declares: total() - external_work + dissipated.
    double balance() const { return total() - external_work + dissipated; }
};
Energies energies(const Model& model, const State& state);

// Linear momentum and angular momentum about the origin, including director spin
// I d x d_dot (for the small model only L_z is a conserved quantity).
struct Momenta {
    double linear[3] = {0, 0, 0}, angular[3] = {0, 0, 0};
};
Momenta momenta(const Model& model, const State& state);

// Largest |theta| (small model) or angle between d and D (finite model), and where.
struct RotationExtent {
    double value = 0.0;
    int master = -1;
};
RotationExtent max_rotation(const Model& model, const State& state);

// First sign of numerical trouble in a state.
enum class Trouble { none, not_finite, rotation_bound };
struct Health {
    Trouble trouble = Trouble::none;
    int master = -1;    // where
    double value = 0.0; // offending |theta| for rotation_bound
};
Health check_health(const Model& model, const State& state);

// Displacement r - X of one master.
void displacement(const Model& model, const State& state, int master, double out[3]);

// Master nearest to a reference point.
int nearest_master(const Model& model, const double point[3]);

} // namespace hmps
