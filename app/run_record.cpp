#include "run_record.hpp"

#include "archive.hpp"
#include "errors.hpp"
#include "number_format.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace hmps {

std::string RunSettings::lower_safety_remedy() const {
    std::string text = "lower time.safety (now " + format_number(safety);
    if (safety > 0.5 * std::sqrt(3.0) && safety <= 1.0)
        text += "; with the highest modes excited, at most 0.86, below the leapfrog's "
                "nonlinear resonance at omega dt = sqrt 3";
    return text + ")";
}

std::string master_text(const std::vector<double>& reference_position, int master) {
    const double* x = &reference_position[3 * static_cast<std::size_t>(master)];
    return "master " + std::to_string(master) + " (reference " + format_number(x[0]) + ", " +
           format_number(x[1]) + ", " + format_number(x[2]) + " m)";
}

RunRecord::RunRecord(std::vector<Probe> probes, const RunSettings& settings,
                     std::vector<std::string> columns, std::vector<std::string> units,
                     const EnergyTerms& initial)
    : probes_(std::move(probes)), settings_(settings), units_(std::move(units)),
      histories_(probes_.size()), schedule_(settings.output_interval, settings.dt) {
    timeseries_.columns = std::move(columns);
    for (const Probe& probe : probes_)
        for (const char* axis : {"_ux", "_uy", "_uz"}) {
            timeseries_.columns.push_back(probe.name + axis);
            units_.emplace_back("m");
        }
    initial_energy_ = initial.total;
    initial_balance_ = initial.balance;
    update_energy_scale(initial);
}

void RunRecord::set_settings(const RunSettings& settings, long long step, double time) {
    if (settings.dt != settings_.dt) {
        clock_step_ = step;
        clock_time_ = time;
    }
    schedule_.retime(settings.output_interval, settings.dt, time);
    settings_ = settings;
}

bool RunRecord::take_initial_check() {
    if (initial_state_checked_) return false;
    initial_state_checked_ = true;
    return true;
}

long long RunRecord::steps_to_next_event(long long step, double time, long long end_step,
                                         long long max_chunk) const {
    const long long to_check = settings_.check_interval - step % settings_.check_interval;
    const long long limit = std::min({end_step - step, to_check, max_chunk});
    for (long long k = 1; k < limit; ++k) {
        time += settings_.dt; // as the engine sums it: the same times to the bit
        if (schedule_.due(time)) return k;
    }
    return limit;
}

void RunRecord::update_energy_scale(const EnergyTerms& e) {
    energy_scale_ = std::max({energy_scale_, std::abs(initial_energy_), std::abs(e.external_work),
                              std::abs(e.dissipated), std::abs(e.held)});
}

double RunRecord::energy_error(const EnergyTerms& e) const {
    const double scale = std::max(
        {energy_scale_, std::abs(e.external_work), std::abs(e.dissipated), std::abs(e.held)});
    return scale == 0.0 ? 0.0 : std::abs(e.balance - initial_balance_) / scale;
}

double RunRecord::track_energy(const EnergyTerms& e) {
    update_energy_scale(e);
    const double error = energy_error(e);
    max_energy_error_ = std::max(max_energy_error_, error);
    return error;
}

std::string RunRecord::failure_text(long long step, double time, const std::string& what) const {
    return "step " + std::to_string(step) + ", t = " + format_number(time) + " s: " + what;
}

void RunRecord::save(ArchiveWriter& archive) const {
    archive.add("settings", std::span<const double>(
                                std::vector<double>{settings_.dt, settings_.output_interval,
                                                    settings_.energy_growth, settings_.safety}));
    archive.add("settings.check_interval", static_cast<long long>(settings_.check_interval));
    std::string columns;
    for (std::size_t c = 0; c < timeseries_.columns.size(); ++c)
        columns += timeseries_.columns[c] + " " + units_[c] + "\n";
    archive.add("timeseries.columns", columns);
    archive.add("timeseries.values", timeseries_.values);
    archive.add("step_times", step_times_);
    for (std::size_t p = 0; p < histories_.size(); ++p)
        archive.add("probe." + probes_[p].name + ".uz", histories_[p].displacement_z);
    archive.add("energy",
                std::span<const double>(std::vector<double>{initial_energy_, initial_balance_,
                                                            energy_scale_, max_energy_error_}));
    archive.add("schedule",
                std::span<const double>(std::vector<double>{schedule_.interval(), schedule_.dt()}));
    archive.add("schedule.taken", schedule_.taken());
    archive.add("last_sample_step", last_sample_step_);
    archive.add("initial_state_checked", static_cast<long long>(initial_state_checked_));
    archive.add("clock.step", clock_step_);
    archive.add("clock.time", clock_time_);
}

void RunRecord::restore(const ArchiveReader& archive) {
    const auto require = [&](bool ok, const std::string& what) {
        if (!ok)
            throw InputError(archive.origin() + ": " + what +
                             "; allowed: a checkpoint of this scene with these overrides");
    };
    std::string columns;
    for (std::size_t c = 0; c < timeseries_.columns.size(); ++c)
        columns += timeseries_.columns[c] + " " + units_[c] + "\n";
    require(archive.text("timeseries.columns") == columns,
            "its timeseries columns (probes) differ from the scene's");
    const std::vector<double> settings = archive.f64("settings");
    const std::vector<double> energy = archive.f64("energy");
    const std::vector<double> schedule = archive.f64("schedule");
    require(settings.size() == 4 && energy.size() == 4 && schedule.size() == 2,
            "damaged run record");
    std::vector<double> values = archive.f64("timeseries.values");
    require(values.size() % timeseries_.columns.size() == 0 && !values.empty(),
            "damaged timeseries");
    std::vector<double> step_times = archive.f64("step_times");
    std::vector<ProbeHistory> histories(probes_.size());
    for (std::size_t p = 0; p < probes_.size(); ++p) {
        histories[p].displacement_z = archive.f64("probe." + probes_[p].name + ".uz");
        require(histories[p].displacement_z.size() == step_times.size(), "damaged probe history");
    }
    settings_.dt = settings[0];
    settings_.output_interval = settings[1];
    settings_.energy_growth = settings[2];
    settings_.safety = settings[3];
    settings_.check_interval = static_cast<int>(archive.integer("settings.check_interval"));
    timeseries_.values = std::move(values);
    step_times_ = std::move(step_times);
    histories_ = std::move(histories);
    initial_energy_ = energy[0];
    initial_balance_ = energy[1];
    energy_scale_ = energy[2];
    max_energy_error_ = energy[3];
    schedule_.restore(schedule[0], schedule[1], archive.integer("schedule.taken"));
    last_sample_step_ = archive.integer("last_sample_step");
    initial_state_checked_ = archive.integer("initial_state_checked") != 0;
    clock_step_ = archive.integer("clock.step");
    clock_time_ = archive.scalar("clock.time");
}

} // namespace hmps
