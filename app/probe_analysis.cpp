#include "probe_analysis.hpp"

namespace hmps {

std::optional<Peak> first_peak(std::span<const double> time, std::span<const double> u,
                               std::span<const double> v) {
    // From i = 2 on: at t = 0 the velocity may be exactly zero (a start from rest).
    for (std::size_t i = 2; i < v.size(); ++i) {
        const bool maximum = v[i - 1] > 0.0 && v[i] <= 0.0;
        const bool minimum = v[i - 1] < 0.0 && v[i] >= 0.0;
        if (!maximum && !minimum) continue;
        // v changed sign between samples i-1 and i; the extreme sample is one of them.
        const bool earlier_is_extreme = maximum ? u[i - 1] >= u[i] : u[i - 1] <= u[i];
        const std::size_t c = earlier_is_extreme ? i - 1 : i;
        if (c + 1 >= u.size()) return std::nullopt;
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
