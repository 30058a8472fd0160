// A run of a [solid] scene in progress: the counterpart of Run (run.hpp) for the 3-D particle
// solid. It keeps its own model, state and engine step; the settings, probes, records, the
// stepping loop and the failure line are the same RunRecord as a shell run's, and
// summarize_run() reads either.
#pragma once

#include "run_record.hpp"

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
    void advance_to(double end_time) { advance_to_step(steps_to_reach(end_time)); }
    void advance_steps(long long count) { advance_to_step(state_.step + count); }
    void advance_to_step(long long end_step);
    long long steps_to_reach(double end_time) const { return record_.steps_to_reach(end_time); }
    // Throws NumericalFailure when the state is not finite or the energy drifted.
    void check();

    // |total - initial total| / |initial total| (a block has no loads and no damping).
    double energy_error(const SolidEnergies& e) const { return record_.energy_error(terms(e)); }

    // Between two steps, as Run::set_settings.
    void set_settings(const RunSettings& settings) {
        record_.set_settings(settings, state_.step, state_.time);
    }

    const SolidModel& model() const { return model_; }
    const SolidState& state() const { return state_; }
    const RunRecord& record() const { return record_; }
    const std::vector<Probe>& probes() const { return record_.probes(); }
    const RunSettings& settings() const { return record_.settings(); }
    const Timeseries& timeseries() const { return record_.timeseries(); }
    const std::vector<double>& step_times() const { return record_.step_times(); }
    const ProbeHistory& probe_history(std::size_t probe) const {
        return record_.probe_history(probe);
    }
    double initial_energy() const { return record_.initial_energy(); }
    double max_energy_error() const { return record_.max_energy_error(); }

    // As Run::save and Run::restore.
    void save(ArchiveWriter& archive) const;
    void restore(const ArchiveReader& archive);

  private:
    template <class Body> friend void advance_run_to_step(Body&, RunRecord&, long long, long long);
    // No loads and no damping: the balance is the total energy.
    static EnergyTerms terms(const SolidEnergies& e) { return {e.total(), e.total(), 0.0, 0.0}; }
    void step_engine(long long count);
    void record_sample();
    [[noreturn]] void fail(const std::string& what);

    SolidModel model_;
    SolidState state_;
    RunRecord record_;
};

} // namespace hmps
