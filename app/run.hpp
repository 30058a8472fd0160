// A run in progress: owns the model, the state, the probes and everything recorded, and
// advances in any number of calls (the command line to the end, a renderer frame by frame).
#pragma once

#include "run_schedule.hpp"
#include "scene_setup.hpp"
#include "timeseries.hpp"

#include "engine/diagnostics.hpp"
#include "engine/newton_static.hpp"
#include "engine/state.hpp"

#include <functional>
#include <string>
#include <vector>

namespace hmps {

struct RunSettings {
    double dt = 0.0;              // s, fixed for the whole run
    double output_interval = 0.0; // s between timeseries samples (> 0)
    int check_interval = 10;      // steps between health checks
    double energy_growth = 0.05;  // largest accepted energy-balance drift (see energy_error())
    double safety = 0.9;          // time.safety, named in failure messages

    // "lower time.safety (now X)", for the failure messages of an unstable step. From
    // sqrt(3)/2 to the linear limit 1 it adds the leapfrog's third-order nonlinear resonance
    // at omega dt = sqrt(3) (Schlick, Mandziuk, Skeel and Srinivas 1998): a start with energy
    // in the highest modes goes unstable above it (bench/stability, random starts).
    std::string lower_safety_remedy() const;
};

class Run {
  public:
    // Records the t = 0 sample. The initial state is checked by the first advance_to().
    Run(Model model, State state, std::vector<Probe> probes, const RunSettings& settings);

    // Steps with the fixed dt until the step count reaches steps_to_reach(end_time), checking
    // health every settings.check_interval steps and at every sample. Throws
    // NumericalFailure (one line: step, time, what, where, what to change); everything
    // recorded up to and including the failing state stays available.
    void advance_to(double end_time);
    // Exactly `count` more steps, recorded and checked as in advance_to().
    void advance_steps(long long count);
    // The first step count whose time is not before end_time (up to round-off): the run
    // never stops short of end_time nor overshoots it by a whole step.
    long long steps_to_reach(double end_time) const;
    // Throws NumericalFailure when the current state is unhealthy or the energy drifted.
    void check();
    // Static equilibrium (or with linear, the linear response) from the current state, its
    // time moved to the end of the loads' ramps; records the final state and checks its health.
    StaticResult solve_static(const StaticSettings& settings,
                              StaticMethod method = StaticMethod::newton, bool linear = false);

    // Drift of the energy balance (kinetic + strain + contact - external work + dissipated)
    // since t = 0, relative to the largest of the initial total energy and the magnitudes of
    // the external and dissipated work seen so far: a scene that starts at rest under a sudden
    // load has no initial energy, but the loads' work sets the scale as soon as they act.
    double energy_error(const Energies& e) const;

    // Between steps, for a parameter change (app/live_parameters.hpp): edit may change the
    // model (on the same lattice), the state and the settings. A new dt starts a new clock
    // segment here, from which steps_to_reach() counts; a new output interval takes its next
    // sample at its first multiple after now.
    void change(const std::function<void(Model&, State&, RunSettings&)>& edit);

    const Model& model() const { return model_; }
    const State& state() const { return state_; }
    const std::vector<Probe>& probes() const { return probes_; }
    const RunSettings& settings() const { return settings_; }
    const Timeseries& timeseries() const { return timeseries_; }
    const std::vector<double>& step_times() const { return step_times_; } // index = step
    const ProbeHistory& probe_history(std::size_t probe) const { return histories_[probe]; }
    double initial_energy() const { return initial_energy_; }     // total at t = 0
    double energy_scale() const { return energy_scale_; }         // J: energy_error's denominator
    double max_energy_error() const { return max_energy_error_; } // over checks and samples

  private:
    void advance_to_step(long long end_step);
    // Steps from here to the next check, sample or end_step, whichever comes first.
    long long steps_to_next_event(long long end_step) const;
    void record_step();
    void record_sample();
    void update_energy_scale(const Energies& e);
    [[noreturn]] void fail(const std::string& what);
    std::string master_text(int master) const;
    // The advice for a failure of a thin shell without director hourglass control, or "".
    std::string thin_sheet_remedy() const;

    Model model_;
    State state_;
    std::vector<Probe> probes_;
    RunSettings settings_;
    Timeseries timeseries_;
    std::vector<double> step_times_;
    std::vector<ProbeHistory> histories_;
    // The probes' masters and their positions after each step of one advance() call.
    std::vector<int> probe_masters_;
    std::vector<double> probe_positions_;
    double initial_energy_ = 0.0, initial_balance_ = 0.0, energy_scale_ = 0.0;
    double max_energy_error_ = 0.0;
    SampleSchedule schedule_;
    long long last_sample_step_ = -1;
    bool initial_state_checked_ = false;
    // The step and time from which the current dt counts (change()).
    long long clock_step_ = 0;
    double clock_time_ = 0.0;
};

} // namespace hmps
