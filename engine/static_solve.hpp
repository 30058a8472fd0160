// Static equilibrium by dynamic relaxation with fictitious masses and kinetic damping
// (Underwood; Papadrakakis). The physical masses would make a thin shell relax at the pace of
// its membrane waves; instead every degree of freedom gets a mass from a Gershgorin bound of
// the stiffness, so that with a unit pseudo time step all of them share the same highest
// frequency, and every time the kinetic energy passes a peak the state backs up to the peak
// and all velocities are zeroed, until the out-of-balance force is below a tolerance.
#pragma once

#include "state.hpp"

namespace hmps {

struct RelaxationSettings {
    // Relative residual (static_residual) at which the state counts as in equilibrium.
    double tolerance = 1e-6;
    long long max_steps = 1000000; // pseudo-time steps over all load steps
    // Geometrically nonlinear problems: the loads are applied in this many equal increments,
    // each relaxed to the tolerance before the next (the last one is the full load).
    int load_steps = 1;
    // The loads act at this multiple of their value (a negative one reverses them).
    double load_scale = 1.0;
};

struct RelaxationResult {
    bool converged = false;
    long long steps = 0;
    long long resets = 0;   // kinetic-energy peaks at which the velocities were zeroed
    int mass_increases = 0; // restarts with doubled fictitious masses after an instability
    double residual = 0.0;  // final relative residual
};

// Relative out-of-balance of a state: the larger of |f| over the free translational degrees
// of freedom and |d x g| / spacing over the free director ones (2-norms over all masters,
// support-held components removed), each relative to the norm of the applied loads (moments
// counted as forces at the spacing; without loads, of the internal force alone).
double static_residual(const Model& model, const State& state);

// Relaxes the state in place. Loads act at their final value: the state's time is moved to
// the end of the last load ramp; velocities are zero on return (the static solution).
// Throws std::invalid_argument for a non-positive tolerance, step budget or load step count.
RelaxationResult relax_to_static(const Model& model, State& state,
                                 const RelaxationSettings& settings);

// The linear (small-displacement) response u = K0^-1 f, the quantity linear shell references
// quote: the energy is geometrically exact, so a plain static solve gives the nonlinear answer,
// which for a shell that deflects by its thickness differs by many per cent (the Scordelis-Lo
// roof at its full load: 15 % stiffer). Two relaxations at +fraction and -fraction of the loads
// combined by central difference, (u+ - u-) / (2 fraction), cancel the quadratic term; the
// state is set to X + u, with the director increments combined the same way. The result adds
// up both solves (converged only if both are; residual the larger).
// Throws std::invalid_argument as relax_to_static does, or for a fraction outside (0, 1].
RelaxationResult linear_static_response(const Model& model, State& state,
                                        const RelaxationSettings& settings,
                                        double fraction = 0.05);

} // namespace hmps
