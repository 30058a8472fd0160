// What a run records and how it steps, shared by the shell's Run and the solid's SolidRun: the
// settings, the sample schedule, every step's time and probe u_z, the sampled timeseries, the
// energy bookkeeping and the one-line failure. Each run type keeps only its model, its state,
// its engine step and its column table.
#pragma once

#include "interrupt.hpp"
#include "run_schedule.hpp"
#include "scene_setup.hpp"
#include "timeseries.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace hmps {

class ArchiveWriter;
class ArchiveReader;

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

// One timeseries column: declared once, so its name, unit and value cannot drift apart.
template <class Sample> struct Column {
    std::string_view name;
    std::string_view unit;
    double (*value)(const Sample&);
};

// The terms of the energy balance a run checks. For a body without loads or damping the
// balance is its total energy and the work terms are zero.
struct EnergyTerms {
    double total = 0.0;
    double balance = 0.0; // total - external_work + dissipated: conserved
    double external_work = 0.0, dissipated = 0.0;
    // J: energy held by an interaction outside the balance (a grab's pointer spring), which
    // widens the scale as the work terms do: the leapfrog's shadow energy of its force,
    // dt^2 |F|^2 / 8m, shows in the balance before the spring's work builds up.
    double held = 0.0;
};

// "master 12 (reference x, y, z m)", for failure messages.
std::string master_text(const std::vector<double>& reference_position, int master);

class RunRecord {
  public:
    // columns: the run's column names and units; each probe's _ux, _uy, _uz (m) follow.
    // initial: the energy at t = 0, the start of the balance.
    RunRecord(std::vector<Probe> probes, const RunSettings& settings,
              std::vector<std::string> columns, std::vector<std::string> units,
              const EnergyTerms& initial);

    const RunSettings& settings() const { return settings_; }
    // Takes effect at the next step: the schedule keeps the samples already taken and spaces
    // the next ones at the new output interval. A new dt starts a new clock segment at the
    // current step and time, from which steps_to_reach() counts.
    void set_settings(const RunSettings& settings, long long step, double time);
    const std::vector<Probe>& probes() const { return probes_; }
    const Timeseries& timeseries() const { return timeseries_; }
    const std::vector<std::string>& units() const { return units_; }      // one per column
    const std::vector<double>& step_times() const { return step_times_; } // index = step
    const ProbeHistory& probe_history(std::size_t probe) const { return histories_[probe]; }
    double initial_energy() const { return initial_energy_; }     // total at t = 0
    double energy_scale() const { return energy_scale_; }         // J: energy_error's denominator
    double max_energy_error() const { return max_energy_error_; } // over checks and samples

    // The first step count whose time is not before end_time (run_schedule.hpp).
    long long steps_to_reach(double end_time) const {
        return clock_step_ + hmps::steps_to_reach(end_time - clock_time_, settings_.dt);
    }
    // True once: the first advance checks the initial state before stepping.
    bool take_initial_check();
    // Steps from (step, time) to the next check, sample or end_step, whichever comes first,
    // and at most max_chunk.
    long long steps_to_next_event(long long step, double time, long long end_step,
                                  long long max_chunk) const;
    // True when a sample is due at this step end (and then counted).
    bool take_sample(double time) { return schedule_.take(time); }
    bool check_due(long long step) const { return step % settings_.check_interval == 0; }

    // One step's time and probe u_z; z_of(p) is probe p's current z.
    template <class ZOf>
    void record_step(double time, const std::vector<double>& reference, ZOf z_of) {
        step_times_.push_back(time);
        record_probe_displacements(probes_, reference, z_of, histories_);
    }
    void record_step(double time, const std::vector<double>& reference,
                     const std::vector<double>& position) {
        step_times_.push_back(time);
        record_probe_displacements(probes_, reference, position, histories_);
    }
    // Starts the sample row of this step; the run appends its column values, then each
    // probe's displacement.
    std::vector<double>& begin_sample(long long step) {
        last_sample_step_ = step;
        return timeseries_.values;
    }
    bool sampled_at(long long step) const { return last_sample_step_ == step; }

    // Drift of the energy balance since t = 0, relative to the largest of the initial total
    // energy and the magnitudes of the external and dissipated work seen so far: a scene that
    // starts at rest under a sudden load has no initial energy, but the loads' work sets the
    // scale as soon as they act.
    double energy_error(const EnergyTerms& e) const;
    // Widens the scale with these terms and returns their error, kept in the maximum.
    double track_energy(const EnergyTerms& e);

    // The failure's one line: "step N, t = T s: what".
    std::string failure_text(long long step, double time, const std::string& what) const;

    // Everything recorded, for a checkpoint (checkpoint.hpp); restore() expects the same
    // columns and probes and throws InputError naming the checkpoint otherwise.
    void save(ArchiveWriter& archive) const;
    void restore(const ArchiveReader& archive);

  private:
    void update_energy_scale(const EnergyTerms& e);

    std::vector<Probe> probes_;
    RunSettings settings_;
    std::vector<std::string> units_;
    Timeseries timeseries_;
    std::vector<double> step_times_;
    std::vector<ProbeHistory> histories_;
    double initial_energy_ = 0.0, initial_balance_ = 0.0, energy_scale_ = 0.0;
    double max_energy_error_ = 0.0;
    SampleSchedule schedule_;
    long long last_sample_step_ = -1;
    bool initial_state_checked_ = false;
    // The step and time from which the current dt counts (set_settings()).
    long long clock_step_ = 0;
    double clock_time_ = 0.0;
};

// The column names and units of a table.
template <class Sample, std::size_t N>
std::vector<std::string> column_names(const Column<Sample> (&table)[N]) {
    std::vector<std::string> names;
    for (const Column<Sample>& column : table)
        names.emplace_back(column.name);
    return names;
}
template <class Sample, std::size_t N>
std::vector<std::string> column_units(const Column<Sample> (&table)[N]) {
    std::vector<std::string> units;
    for (const Column<Sample>& column : table)
        units.emplace_back(column.unit);
    return units;
}
template <class Sample, std::size_t N>
void append_columns(const Column<Sample> (&table)[N], const Sample& sample,
                    std::vector<double>& row) {
    for (const Column<Sample>& column : table)
        row.push_back(column.value(sample));
}

// The loop both runs share: steps up to end_step in engine calls that end at every check and
// sample, checking the health every settings.check_interval steps and at every sample. Body
// has state() (with step and time), step_engine(count) (steps and records each step),
// record_sample() and check().
template <class Body>
void advance_run_to_step(Body& body, RunRecord& record, long long end_step, long long max_chunk) {
    if (record.take_initial_check()) body.check();
    while (body.state().step < end_step) {
        throw_if_interrupted(); // between engine calls, with every step so far recorded
        const long long count =
            record.steps_to_next_event(body.state().step, body.state().time, end_step, max_chunk);
        body.step_engine(count);
        const bool sample_due = record.take_sample(body.state().time);
        if (sample_due) body.record_sample();
        if (sample_due || record.check_due(body.state().step)) body.check();
    }
}

} // namespace hmps
