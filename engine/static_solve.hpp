// Static equilibrium by dynamic relaxation with kinetic damping: explicit steps, and every
// time the kinetic energy passes a peak all velocities are zeroed, until the out-of-balance
// force is below a tolerance.
#pragma once

#include "state.hpp"

namespace hmps {

struct RelaxationSettings {
    double dt = 0.0; // s, at most the stable step
    double tolerance =
        1e-6; // residual relative to the applied load (or the largest internal force)
    long long max_steps = 1000000;
};

struct RelaxationResult {
    bool converged = false;
    long long steps = 0;
    long long resets = 0;  // kinetic-energy peaks at which the velocities were zeroed
    double residual = 0.0; // final relative residual
};

// Relative out-of-balance of a state: the larger of |f| over the free translational degrees
// of freedom and |d x g| / spacing over the free director ones, each relative to the norm of
// the applied loads (or, without loads, of the internal force alone).
double static_residual(const Model& model, const State& state);

// Relaxes the state in place (its time advances, so ramped loads reach their final value).
RelaxationResult relax_to_static(const Model& model, State& state,
                                 const RelaxationSettings& settings);

} // namespace hmps
