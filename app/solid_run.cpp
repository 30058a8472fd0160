#include "solid_run.hpp"

#include "errors.hpp"
#include "interrupt.hpp"
#include "number_format.hpp"

#include <algorithm>
#include <cmath>

namespace hmps {

SolidRun::SolidRun(SolidModel model, SolidState state, std::vector<Probe> probes,
                   const RunSettings& settings)
    : model_(std::move(model)), state_(std::move(state)), probes_(std::move(probes)),
      settings_(settings), histories_(probes_.size()),
      schedule_(settings.output_interval, settings.dt) {
    timeseries_.columns = {"time",     "kinetic",  "strain",   "total",     "energy_rel_error",
                           "linear_x", "linear_y", "linear_z", "angular_x", "angular_y",
                           "angular_z"};
    for (const Probe& probe : probes_)
        for (const char* axis : {"_ux", "_uy", "_uz"})
            timeseries_.columns.push_back(probe.name + axis);
    initial_energy_ = solid_energies(model_, state_).total();
    record_step();
    record_sample();
}

long long SolidRun::steps_to_reach(double end_time) const {
    return hmps::steps_to_reach(end_time, settings_.dt);
}

void SolidRun::advance_to(double end_time) {
    advance_to_step(steps_to_reach(end_time));
}

void SolidRun::advance_steps(long long count) {
    advance_to_step(state_.step + count);
}

void SolidRun::advance_to_step(long long end_step) {
    if (!initial_state_checked_) {
        initial_state_checked_ = true;
        check();
    }
    while (state_.step < end_step) {
        throw_if_interrupted(); // between steps, with every step so far recorded
        solid_step(model_, state_, settings_.dt);
        record_step();
        const bool sample_due = schedule_.take(state_.time);
        if (sample_due) record_sample();
        if (sample_due || state_.step % settings_.check_interval == 0) check();
    }
}

void SolidRun::record_step() {
    step_times_.push_back(state_.time);
    record_probe_displacements(probes_, model_.reference_position, state_.position, histories_);
}

double SolidRun::energy_error(const SolidEnergies& e) const {
    const double scale = std::abs(initial_energy_);
    return scale == 0.0 ? 0.0 : std::abs(e.total() - initial_energy_) / scale;
}

void SolidRun::record_sample() {
    const SolidEnergies e = solid_energies(model_, state_);
    const Momenta p = solid_momenta(model_, state_);
    const double error = energy_error(e);
    max_energy_error_ = std::max(max_energy_error_, error);
    std::vector<double>& row = timeseries_.values;
    for (double value : {state_.time, e.kinetic, e.strain, e.total(), error, p.linear[0],
                         p.linear[1], p.linear[2], p.angular[0], p.angular[1], p.angular[2]})
        row.push_back(value);
    for (const Probe& probe : probes_)
        for (int a = 0; a < 3; ++a) {
            const std::size_t k = 3 * static_cast<std::size_t>(probe.master) + a;
            row.push_back(state_.position[k] - model_.reference_position[k]);
        }
    last_sample_step_ = state_.step;
}

void SolidRun::check() {
    for (int i = 0; i < model_.masters; ++i)
        for (int a = 0; a < 3; ++a) {
            const std::size_t k = 3 * static_cast<std::size_t>(i) + a;
            if (!std::isfinite(state_.position[k]) || !std::isfinite(state_.velocity[k]))
                fail("non-finite state at " + master_text(i) + ": the step is unstable; " +
                     settings_.lower_safety_remedy());
        }
    const double error = energy_error(solid_energies(model_, state_));
    max_energy_error_ = std::max(max_energy_error_, error);
    if (error > settings_.energy_growth) {
        // The fastest master is where a growing instability shows first.
        int fastest = 0;
        double fastest_speed = -1.0;
        for (int i = 0; i < model_.masters; ++i) {
            const double* v = &state_.velocity[3 * static_cast<std::size_t>(i)];
            const double speed = std::hypot(v[0], v[1], v[2]);
            if (speed > fastest_speed) fastest = i, fastest_speed = speed;
        }
        fail("energy drifted by " + format_number(100.0 * error) + " % of the initial " +
             format_number(initial_energy_) +
             " J (limit checks.energy_growth = " + format_number(settings_.energy_growth) +
             "), fastest at " + master_text(fastest) + "; " + settings_.lower_safety_remedy());
    }
}

std::string SolidRun::master_text(int master) const {
    const double* x = &model_.reference_position[3 * static_cast<std::size_t>(master)];
    return "master " + std::to_string(master) + " (reference " + format_number(x[0]) + ", " +
           format_number(x[1]) + ", " + format_number(x[2]) + " m)";
}

void SolidRun::fail(const std::string& what) {
    // The failing state goes into the timeseries, so the output shows what went wrong.
    if (last_sample_step_ != state_.step) record_sample();
    throw NumericalFailure("step " + std::to_string(state_.step) +
                           ", t = " + format_number(state_.time) + " s: " + what);
}

} // namespace hmps
