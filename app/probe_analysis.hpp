// Oscillation measures from one probe's per-step history (pure functions).
#pragma once

#include <optional>
#include <span>

namespace hmps {

struct Peak {
    double value = 0.0; // m
    double time = 0.0;  // s
};

// The first extremum of u: the first step after t = 0 where v changes sign, refined by the
// parabola through the three u samples around the extreme sample. Nullopt when v never
// changes sign (or the extremum is the last sample).
std::optional<Peak> first_peak(std::span<const double> time, std::span<const double> u,
                               std::span<const double> v);

struct ZeroCrossings {
    int count = 0;
    // Mean interval between crossings, (t_last - t_first) / (count - 1); nullopt below two.
    std::optional<double> half_period;
};

// Sign changes of u, each timed by linear interpolation between the bracketing samples.
// Exact zeros only separate the samples around them: the u = 0 start is not a crossing.
ZeroCrossings zero_crossings(std::span<const double> time, std::span<const double> u);

} // namespace hmps
