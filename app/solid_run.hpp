// A run of a [solid] scene in progress: the counterpart of Run (run.hpp) for the 3-D particle
// solid. A separate class rather than a branch inside Run, so a shell run's loop is the same
// code as before and pays nothing for the solid; both share the settings, probes, records and
// failure messages, and summarize_run() reads either.
#pragma once

#include "run.hpp"

#include "engine/solid_diagnostics.hpp"
#include "engine/solid_step.hpp"

#include <string>
#include <vector>

namespace hmps {

class SolidRun {
  public:
    // Records the t = 0 sample. The initial state is checked by the first advance_to().
    SolidRun(SolidModel model, SolidState state, std::vector<Probe> probes,
             const RunSettings& settings);

    // As Run: steps with the fixed dt up to steps_to_reach(end_time), checking every
    // settings.check_interval steps and at every sample; throws NumericalFailure (one line:
    // step, time, what, where, what to change) with everything up to the failure recorded.
    void advance_to(double end_time);
    void advance_steps(long long count);
    long long steps_to_reach(double end_time) const;
    // Throws NumericalFailure when the state is not finite or the energy drifted.
    void check();

    // |total - initial total| / |initial total| (a block has no loads and no damping).
    double energy_error(const SolidEnergies& e) const;

    const SolidModel& model() const { return model_; }
    const SolidState& state() const { return state_; }
    const std::vector<Probe>& probes() const { return probes_; }
    const RunSettings& settings() const { return settings_; }
    const Timeseries& timeseries() const { return timeseries_; }
    const std::vector<double>& step_times() const { return step_times_; } // index = step
    const ProbeHistory& probe_history(std::size_t probe) const { return histories_[probe]; }
    double initial_energy() const { return initial_energy_; }
    double max_energy_error() const { return max_energy_error_; }

  private:
    void advance_to_step(long long end_step);
    void record_step();
    void record_sample();
    [[noreturn]] void fail(const std::string& what);
    std::string master_text(int master) const;

    SolidModel model_;
    SolidState state_;
    std::vector<Probe> probes_;
    RunSettings settings_;
    Timeseries timeseries_;
    std::vector<double> step_times_;
    std::vector<ProbeHistory> histories_;
    double initial_energy_ = 0.0, max_energy_error_ = 0.0;
    SampleSchedule schedule_;
    long long last_sample_step_ = -1;
    bool initial_state_checked_ = false;
};

} // namespace hmps
