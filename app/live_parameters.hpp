// A changed scene key applied to a running shell run, by its Effect (parameters.hpp): the
// live keys between two steps, the rebuild-keep-state keys by a new model on the same lattice
// with the state carried over. The app writes the model only here, between steps; the
// engine never does.
#pragma once

#include "run.hpp"
#include "scene.hpp"

namespace hmps {

// The stable step of a run and its elastic part (engine/stability.hpp).
struct StepLimits {
    double dt_elastic = 0.0, dt_stable = 0.0; // s
};

// Makes every live key of `next` the run's: the model's per-step scalars (damping, contact,
// each load's vector, pressure and ramp, the rotation bound) and the run's settings (the
// energy limit, the check and output intervals, dt from time.safety and the stable step
// recomputed from its elastic part). Keys that did not change leave their bits as they were.
// A change of the energy at the current state (a contact stiffness or skin) is booked as
// external work done by the change, so the energy balance stays continuous. end_time sets
// the automatic output interval. Returns the new stable step.
StepLimits apply_live_keys(const Scene& next, double end_time, double dt_elastic, Run& run);

// Builds the model of `next` (a change of material, rotary-inertia scaling, director
// hourglass control or self-contact: the lattice is the same), carries positions,
// velocities, directors, their rates, time, step and the work and dissipation so far over,
// recomputes the forces and the stable step about the current state, and books the change in
// energy as external work. Throws InputError as build_setup().
StepLimits rebuild_keep_state(const Scene& next, double end_time, Run& run);

} // namespace hmps
