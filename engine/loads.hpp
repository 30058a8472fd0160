// External loads, each with a time ramp. A model without loads never calls into this file:
// the step runs the bare kernel.
#pragma once

#include <limits>
#include <vector>

namespace hmps {

struct Model;
struct State;

// Load factor 0 before start, rising linearly to 1 over duration (0 = a step), then 1 until
// end, 0 from end on (a pulse). The kicks sample the force at the step times, so a switch
// inside a step acts as if at the step's midpoint: a pulse whose start (or t = 0) and end fall
// half-way through steps delivers exactly F (end - start), any other within F dt.
struct Ramp {
    double start = 0.0, duration = 0.0;                   // s
    double end = std::numeric_limits<double>::infinity(); // s; infinity: never switched off
    double factor(double time) const {
        if (time < start || time >= end) return 0.0;
        if (duration <= 0.0 || time >= start + duration) return 1.0;
        return (time - start) / duration;
    }
};

enum class LoadKind {
    gravity,  // vector = acceleration (m/s^2) on every master's mass
    surface,  // vector = force per reference area (N/m^2), fixed direction, on every master
    pressure, // pressure (Pa) along the current normal (a follower load) on every face
    point,    // vector = force (N) shared equally by the listed masters
    line,     // vector = force per reference length (N/m) along the listed masters
    // vector = moment (N m), fixed in space, shared by the listed masters in proportion to
    // their tributary areas (masses); it acts on
    // their directors as the director force tau x d (so d x f_d = tau for tau perpendicular
    // to d, and its power is tau . omega).
    moment,
};

struct LoadSpec {
    LoadKind kind = LoadKind::gravity;
    double vector[3] = {0, 0, 0};
    double pressure = 0.0;    // Pa, pressure loads only
    std::vector<int> masters; // point, line and moment loads: where (a line is ordered along
                              // itself)
    Ramp ramp;
};

// A load with its per-master weights precomputed when the model is built.
struct Load {
    LoadKind kind = LoadKind::gravity;
    double vector[3] = {0, 0, 0};
    double pressure = 0.0;
    std::vector<int> masters;    // empty: every master (gravity, surface) or every face (pressure)
    std::vector<double> weights; // per listed master: share of the vector (point, moment: 1/n;
                                 // line: tributary length)
    Ramp ramp;
};

// Validates a spec against the model's masters and precomputes its weights.
// Throws std::invalid_argument naming what is wrong.
Load make_load(const Model& model, const LoadSpec& spec);

// Recomputes state.external_force (and, with moment loads, state.external_director_force) at
// state.time and adds it to state.force (state.director_force). With work_dt > 0 (inside a
// step, velocities at the half step) it first adds the trapezoidal work
// dt/2 (f_old + f_new) . v to state.external_work, for moments dt/2 (f_d,old . d_dot_old +
// f_d,new . d_dot_new) with the director rates at the start and the end of the step.
void apply_loads(const Model& model, State& state, double work_dt);

} // namespace hmps
