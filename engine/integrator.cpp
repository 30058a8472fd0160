#include "integrator.hpp"

#include "contact.hpp"
#include "damping.hpp"
#include "director.hpp"
#include "kernel.hpp"
#include "loads.hpp"
#include "partial_supports.hpp"
#include "prescribed_motion.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace hmps {

namespace {

void drift_master(const Model& model, State& state, int i, double dt, bool small) {
    for (int c = 0; c < 3; ++c)
        state.position[3 * i + c] += dt * state.velocity[3 * i + c];
    if (small)
        director::drift_small(model, state, i, dt);
    else
        director::drift_finite(state, i, dt);
}

} // namespace

void step(const Model& model, State& state, double dt, HeldPointerSpring* spring) {
    if (model.bare_kernel() && !spring) {
        advance(model, state, dt, 1);
        return;
    }
    const double half = 0.5 * dt;
    const bool small = model.rotations == Rotations::small;
    // Damping is on or off for a whole step, so its decays still wrap the step symmetrically.
    const bool damped = state.time >= model.options.damping.start;
    const bool mass_damping = damped && model.options.damping.mass > 0.0;
    const bool viscous = damped && model.options.damping.strain_rate > 0.0;
    const bool prescribed = !model.prescribed.empty();
    // Half of the friction after each half kick: a sticking master then drifts with zero
    // velocity instead of creeping by dt/2 of the tangential force each step.
    const bool friction = model.options.friction > 0.0 && !model.contact.obstacles.empty();
    // Mass damping wraps the kicks symmetrically (decay, kick, drift, kick, decay).
    if (mass_damping) damp_velocities(model, state, half);
    kernel::kick_pass(model, state, half);
    if (friction) apply_friction(model, state, half, half); // normal forces at t
    if (!model.projections.empty()) project_velocities(model, state);
    if (prescribed) begin_prescribed_step(model, state, dt);
    if (viscous) remember_configuration(state);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i)
        drift_master(model, state, i, dt, small);
    if (prescribed) place_prescribed(model, state, dt);
    if (viscous)
        viscous_slave_pass(model, state, dt);
    else
        kernel::slave_pass(model, state);
    state.time += dt;
    ++state.step;
    kernel::gather_pass(model, state, 0.0);
    if (!model.loads.empty())
        apply_loads(model, state, dt); // at t + dt, half-step velocities for the work
    if (model.contact.active()) add_contact_forces(model, state); // at t + dt: symplectic
    if (spring) apply_pointer_spring(model, state, *spring, dt);
    if (prescribed) finish_prescribed_step(model, state, dt);
    kernel::kick_pass(model, state, half);
    if (friction) apply_friction(model, state, half, 0.0); // normal forces at t + dt
    if (!model.projections.empty()) project_velocities(model, state);
    if (mass_damping) damp_velocities(model, state, half);
}

namespace {

// The position of watched[w] after step k (0-based) into its place in out.
void copy_watched(const State& state, std::span<const int> watched, std::size_t w, long long k,
                  std::span<double> out) {
    const std::size_t at = 3 * (watched.size() * static_cast<std::size_t>(k) + w);
    const std::size_t from = 3 * static_cast<std::size_t>(watched[w]);
    for (int c = 0; c < 3; ++c)
        out[at + c] = state.position[from + c];
}

} // namespace

void advance(const Model& model, State& state, double dt, long long count,
             std::span<const int> watched, std::span<double> watched_positions,
             HeldPointerSpring* spring) {
    if (count <= 0) return;
    if (!model.bare_kernel() || spring) {
        for (long long k = 0; k < count; ++k) {
            step(model, state, dt, spring);
            for (std::size_t w = 0; w < watched.size(); ++w)
                copy_watched(state, watched, w, k, watched_positions);
        }
        return;
    }
    const double half = 0.5 * dt;
    const bool small = model.rotations == Rotations::small;
    // The gather's chord forces read the neighbours' positions and directors
    // (Model::chord_pair_*), so with them every gather must end before any drift.
    const bool gather_reads_neighbours = !model.chord_pair_master.empty();
#pragma omp parallel
    {
        // Each thread owns a contiguous block of masters for the kicks and drifts; the
        // slaves are shared out by the slave loop, whose end is a barrier.
        const int threads = omp_get_num_threads(), thread = omp_get_thread_num();
        const int begin =
            static_cast<int>(static_cast<long long>(model.masters) * thread / threads);
        const int end =
            static_cast<int>(static_cast<long long>(model.masters) * (thread + 1) / threads);
        for (int i = begin; i < end; ++i) {
            kernel::kick_master(model, state, i, half, small);
            drift_master(model, state, i, dt, small);
        }
#pragma omp barrier
        for (long long k = 0; k < count; ++k) {
            kernel::slave_loop(model, state);
            // The gather and second half kick of step k, then, per master, the first half kick
            // and drift of step k + 1: a master's kicks use only its own force, so without
            // chord forces only the next slave loop has to wait for every drift.
            kernel::gather_masters(model, state, begin, end, half);
            for (std::size_t w = 0; w < watched.size(); ++w)
                if (watched[w] >= begin && watched[w] < end)
                    copy_watched(state, watched, w, k, watched_positions);
            if (k + 1 < count) {
                if (gather_reads_neighbours) {
#pragma omp barrier
                }
                for (int i = begin; i < end; ++i) {
                    kernel::kick_master(model, state, i, half, small);
                    drift_master(model, state, i, dt, small);
                }
#pragma omp barrier
            }
        }
    }
    for (long long k = 0; k < count; ++k) {
        state.time += dt;
        ++state.step;
    }
}

} // namespace hmps
