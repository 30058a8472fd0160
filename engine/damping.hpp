// Deterministic, physically parameterised damping; both terms off by default, and a model
// without them never calls into this file.
#pragma once

namespace hmps {

struct Model;
struct State;

struct DampingSettings {
    // 1/s: mass-proportional (air-drag-like) damping, dv/dt = -mass v and likewise for the
    // director rates.
    double mass = 0.0;
    // s: Kelvin-Voigt retardation time; viscous resultants strain_rate * C * d(strain)/dt are
    // added to the elastic ones (membrane, shear and bending), so rigid motion is undamped.
    double strain_rate = 0.0;
    // s: both terms act from this time on (steps beginning at or after it); before it the run
    // is the undamped one, bit for bit, e.g. a sudden load rings freely first.
    double start = 0.0;
    bool any() const { return mass > 0.0 || strain_rate > 0.0; }
};

// Throws std::invalid_argument unless both coefficients and the start are finite and >= 0.
void check_damping(const DampingSettings& damping);

// Mass damping over dt as the exact decay v *= exp(-mass dt) of the free velocities and
// director rates (stable for any dt); the kinetic energy removed goes to state.dissipated.
void damp_velocities(const Model& model, State& state, double dt);

// Keeps the positions and directors at the start of a step, from which the viscous slave
// pass takes the strain increments of the step. The last pass left its own configuration
// there; if the state is still in it, that pass's measures stand for the step's start.
// Anything else (an edit between steps) replaces it and drops those measures.
void remember_configuration(State& state);

// The slave pass with Kelvin-Voigt resultants: elastic energies as kernel::slave_pass, and
// slave work from N + tau C (eps - eps_start)/dt (likewise Q and M), where eps_start is the
// strain of the remembered configuration. Strain increments of a rigid step vanish, so rigid
// motion is undamped. The viscous work dt sum_s a_s sigma_v : eps_dot >= 0 of the step goes
// to state.dissipated (weighted with the previous step's, see damping.cpp).
void viscous_slave_pass(const Model& model, State& state, double dt);

// Stable step of the damped system from the undamped one: a mode of frequency w with damping
// ratio z = w tau / 2 is stable for dt <= 2/w (sqrt(1 + z^2) - z), with w = 2/undamped_dt
// the highest frequency. Unchanged without strain-rate damping (mass damping is exact).
double damped_time_step(const Model& model, double undamped_dt);

} // namespace hmps
