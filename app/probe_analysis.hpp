// Oscillation measures from one probe's per-step history (pure functions).
#pragma once

#include <optional>
#include <span>

namespace hmps {

struct Peak {
    double value = 0.0; // m
    double time = 0.0;  // s
};

// The first peak of u: the sample of largest |u| before |u| first falls below half of it,
// refined by the parabola through it and its neighbours. Local extrema of a ripple on the way
// up do not count. Nullopt when |u| never falls to half its largest value so far (still
// rising, monotonic) or falls from the start.
std::optional<Peak> first_peak(std::span<const double> time, std::span<const double> u);

struct ZeroCrossings {
    int count = 0;
    // Mean interval between crossings, (t_last - t_first) / (count - 1); nullopt below two.
    std::optional<double> half_period;
};

// Sign changes of u, each timed by linear interpolation between the bracketing samples.
// Exact zeros only separate the samples around them: the u = 0 start is not a crossing.
ZeroCrossings zero_crossings(std::span<const double> time, std::span<const double> u);

} // namespace hmps
