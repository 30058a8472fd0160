// The clock both run loops share (the shell's Run and the solid's SolidRun): how many fixed
// steps reach an end time, when a timeseries sample is due, and the per-step probe record.
#pragma once

#include "scene_setup.hpp"
#include "timeseries.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hmps {

// Every step's probe u_z: cheap to keep, and enough to find peaks and periods.
struct ProbeHistory {
    std::vector<double> displacement_z;
};

// The first step count whose time is not before end_time (up to round-off): the 1e-9 keeps a
// duration that is a whole number of steps from gaining one more step through round-off in
// end_time / dt.
inline long long steps_to_reach(double end_time, double dt) {
    if (end_time <= 0.0) return 0;
    return static_cast<long long>(std::ceil(end_time / dt - 1e-9));
}

// Samples at t = 0, interval, 2 interval, ...: each at the first step end at or after it.
class SampleSchedule {
  public:
    // The sample at t = 0 counts as taken.
    SampleSchedule(double interval, double dt) : interval_(interval), dt_(dt) {}

    // True when a sample is due at a step ending at this time.
    bool due(double time) const {
        return time >= static_cast<double>(taken_) * interval_ - 1e-6 * dt_;
    }

    // True when a sample is due at this step end; then counts it, skipping sample times
    // already passed when the interval is shorter than dt.
    bool take(double time) {
        if (!due(time)) return false;
        const double passed = std::floor(time / interval_ + 1e-9);
        taken_ = std::max(taken_ + 1, static_cast<long long>(passed) + 1);
        return true;
    }

    // From this time on (a live change): a new interval takes its next sample at its first
    // multiple after now, so every sample stays at a multiple of the interval in force.
    void retime(double interval, double dt, double now) {
        if (interval != interval_)
            taken_ = static_cast<long long>(std::floor(now / interval + 1e-9)) + 1;
        interval_ = interval;
        dt_ = dt;
    }

    // The whole schedule, for a checkpoint: {interval, dt} and the samples counted.
    double interval() const { return interval_; }
    double dt() const { return dt_; }
    long long taken() const { return taken_; }
    void restore(double interval, double dt, long long taken) {
        interval_ = interval, dt_ = dt, taken_ = taken;
    }

  private:
    double interval_, dt_;
    long long taken_ = 1;
};

// Appends every probe's u_z at this step to its history; z_of(p) is probe p's current z.
template <class ZOf>
void record_probe_displacements(const std::vector<Probe>& probes,
                                const std::vector<double>& reference, ZOf z_of,
                                std::vector<ProbeHistory>& histories) {
    for (std::size_t p = 0; p < probes.size(); ++p) {
        const std::size_t z = 3 * static_cast<std::size_t>(probes[p].master) + 2;
        histories[p].displacement_z.push_back(z_of(p) - reference[z]);
    }
}

// The same from the positions of every master.
inline void record_probe_displacements(const std::vector<Probe>& probes,
                                       const std::vector<double>& reference,
                                       const std::vector<double>& position,
                                       std::vector<ProbeHistory>& histories) {
    record_probe_displacements(
        probes, reference,
        [&](std::size_t p) { return position[3 * static_cast<std::size_t>(probes[p].master) + 2]; },
        histories);
}

} // namespace hmps
