// Director kinematics of FORMULATION.md §5, per master. Internal to the engine.
#pragma once

#include "state.hpp"

namespace hmps::director {

// Small rotations (the seed's model): d = theta_x t1 + theta_y t2 + sqrt(1 - |theta|^2) D.
void director_from_theta(const Model& model, State& state, int i);
// dd/dtheta as two 3-vectors (columns of the 3x2 Jacobian).
void theta_jacobian(const Model& model, const State& state, int i, double column1[3],
                    double column2[3]);
// theta_rate += dt (dd/dtheta)^T g / I.
void kick_small(const Model& model, State& state, int i, double dt);
// theta += dt theta_rate, then the director from theta.
void drift_small(const Model& model, State& state, int i, double dt);

// Finite rotations: w += dt (d x g) / I; d <- Rot(w dt) d exactly, so |d| = 1 to round-off.
void kick_finite(const Model& model, State& state, int i, double dt);
void drift_finite(const Model& model, State& state, int i, double dt);

// Director rate d_dot of either model.
void director_rate(const Model& model, const State& state, int i, double out[3]);

} // namespace hmps::director
