#include "probe_analysis.hpp"

#include <cmath>

namespace hmps {

std::optional<Peak> first_peak(std::span<const double> time, std::span<const double> u) {
    // The largest |u| so far becomes the peak once |u| has fallen below half of it: a
    // ripple of higher modes on the rising flank makes local extrema (and velocity sign
    // changes) before the real one, but never such a drop.
    std::size_t best = 0;
    for (std::size_t i = 1; i < u.size(); ++i) {
        if (std::abs(u[i]) > std::abs(u[best])) best = i;
        if (!(std::abs(u[i]) < 0.5 * std::abs(u[best]))) continue;
        if (best == 0) return std::nullopt; // falling from the start: no peak
        const std::size_t c = best;
        // Vertex of the parabola through (t0,u0), (t1,u1), (t2,u2) (divided differences).
        const double t0 = time[c - 1], t1 = time[c], t2 = time[c + 1];
        const double u0 = u[c - 1], u1 = u[c], u2 = u[c + 1];
        const double slope01 = (u1 - u0) / (t1 - t0), slope12 = (u2 - u1) / (t2 - t1);
        const double curvature = (slope12 - slope01) / (t2 - t0); // a in a t^2 + b t + c
        if (curvature == 0.0) return Peak{u1, t1};
        // u(t) = u1 + slope01 (t - t1) + curvature (t - t0)(t - t1); du/dt = 0 at the vertex.
        const double vertex = 0.5 * (t0 + t1) - slope01 / (2.0 * curvature);
        const double value =
            u1 + slope01 * (vertex - t1) + curvature * (vertex - t0) * (vertex - t1);
        return Peak{value, vertex};
    }
    return std::nullopt;
}

ZeroCrossings zero_crossings(std::span<const double> time, std::span<const double> u) {
    ZeroCrossings result;
    double first = 0.0, last = 0.0;
    std::optional<std::size_t> previous; // last sample with u != 0
    for (std::size_t i = 0; i < u.size(); ++i) {
        if (u[i] == 0.0) continue;
        if (previous && (u[*previous] > 0.0) != (u[i] > 0.0)) {
            const std::size_t a = *previous;
            const double crossing = time[a] + (time[i] - time[a]) * u[a] / (u[a] - u[i]);
            if (result.count == 0) first = crossing;
            last = crossing;
            ++result.count;
        }
        previous = i;
    }
    if (result.count >= 2) result.half_period = (last - first) / (result.count - 1);
    return result;
}

} // namespace hmps
