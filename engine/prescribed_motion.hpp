// Prescribed motion of selected masters (a moving pin or clamp): their positions follow a
// given path; the reaction forces' work enters the energy balance as external work. A model
// without prescribed masters never calls into this file.
#pragma once

#include "loads.hpp"

#include <vector>

namespace hmps {

struct Model;
struct State;

struct PrescribedMotionSpec {
    std::vector<int> masters;
    double velocity[3] = {0, 0, 0}; // m/s, reached through the ramp
    Ramp ramp;                      // velocity factor over time (starts at 0)
    double stop = -1.0;             // s: motion stops here (negative: never)
    bool hold_director = false;     // true: the director is held at its reference (clamp)

    // Displacement factor: integral of the velocity factor over [0, t], in closed form, so
    // the path has no drift; the displacement at t is velocity * travel(t).
    double travel(double time) const;
    // Velocity factor at t: the ramp until stop, 0 after.
    double speed(double time) const;
};

// Validates the specs against the model and excludes their masters from the kicks (inverse
// mass 0, and inverse rotary inertia 0 with hold_director). Throws std::invalid_argument for
// an empty selection, an index out of range, a stop before the ramp starts, a negative ramp,
// or a master that is also supported, partially supported or prescribed twice.
void add_prescribed_motion(Model& model, const std::vector<PrescribedMotionSpec>& specs);

// Inside step(), around the drift from t to t + dt:
// before it, books the reaction's work with the forces at t over the first half of the step
// and sets the half-step velocities (r(t + dt) - r(t)) / dt;
void begin_prescribed_step(const Model& model, State& state, double dt);
// after it, puts the masters exactly on their path at t + dt (state.time still t);
void place_prescribed(const Model& model, State& state, double dt);
// after the forces at t + dt (state.time = t + dt), books the second half of the reaction's
// work and the change of the masters' kinetic energy, and sets their velocities at t + dt.
void finish_prescribed_step(const Model& model, State& state, double dt);

// Force the driver applies to the masters of spec `index` (N, summed): minus the internal
// and load forces on them, i.e. the static reaction, without the masters' own inertia.
void prescribed_reaction(const Model& model, const State& state, int index, double out[3]);

} // namespace hmps
