// Initial conditions. Each edits a state and ends with finish_state_edit(), so fixed
// degrees of freedom stay at rest and forces match the new configuration.
#pragma once

#include "geometry.hpp"
#include "state.hpp"

#include <cstdint>
#include <vector>

namespace hmps {

void set_uniform_velocity(const Model& model, State& state, const double velocity[3]);

// Rigid rotation with angular velocity omega (rad/s, vector) about the point center.
void set_rigid_spin(const Model& model, State& state, const double omega[3],
                    const double center[3]);

// f(x)/f(L) of the first Euler-Bernoulli cantilever mode (kL = 1.875104, docs/formulation.md §8),
// x from the clamp: 0 there, 1 at the tip.
double cantilever_mode_shape(double x, double length);

// v_z = V0 f(x - x0)/f(L): first Euler-Bernoulli cantilever mode, kL = 1.875104 (§8).
void set_cantilever_mode(const Model& model, State& state, double clamp_x, double length,
                         double tip_velocity);

// Rigid rotation of the reference configuration by angle (rad) about axis through center.
void set_rigid_rotation(const Model& model, State& state, const double axis[3], double angle,
                        const double center[3]);

struct RandomPerturbation {
    std::uint64_t seed = 1;
    double displacement = 0.0;     // m, uniform in [-a, a] per component
    double velocity = 0.0;         // m/s
    double rotation = 0.0;         // rad, director tilt per tangent component
    double angular_velocity = 0.0; // rad/s
};
void add_random_perturbation(const Model& model, State& state, const RandomPerturbation& p);

// +1 or -1 per master such that the two ends of every face edge differ: the checkerboard
// colouring of a quadrilateral lattice (master 0 gets +1, each connected piece starts at +1).
// Throws std::invalid_argument when the faces admit none (a triangle, an odd closed ring).
std::vector<int> checkerboard_signs(const ShellGeometry& geometry);

// v_i = sign_i velocity: the shortest wave the lattice carries, where a spurious zero-energy
// (hourglass) mode would show first.
void set_checkerboard_velocity(const Model& model, State& state, const std::vector<int>& signs,
                               const double velocity[3]);

} // namespace hmps
