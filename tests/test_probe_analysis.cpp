// Peak and period measures on analytic signals sampled at a fixed step.
#include "app/probe_analysis.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <vector>

using namespace hmps;

namespace {

constexpr double pi = 3.14159265358979323846;

struct Signal {
    std::vector<double> time, u, v;
};

// u(t) and its derivative v(t) sampled at t = 0, h, 2h, ... up to `end`.
Signal sampled(const std::function<double(double)>& u, const std::function<double(double)>& v,
               double h, double end) {
    Signal s;
    for (int i = 0; i * h <= end; ++i) {
        const double t = i * h;
        s.time.push_back(t);
        s.u.push_back(u(t));
        s.v.push_back(v(t));
    }
    return s;
}

} // namespace

TEST_CASE("the half period of a sine is the mean interval between its zero crossings",
          "[probe_analysis]") {
    const double omega = 0.6515, amplitude = 0.015;
    const double phase = GENERATE(0.0, 0.3, 1.2);
    const Signal s = sampled(
        [&](double t) { return amplitude * std::sin(omega * t + phase); },
        [&](double t) { return amplitude * omega * std::cos(omega * t + phase); }, 0.01, 20.0);
    const ZeroCrossings crossings = zero_crossings(s.time, s.u);
    // Crossings where omega t + phase = k pi, k >= 1, inside [0, 20]; the u = 0 start is none.
    const int expected = static_cast<int>(std::floor((omega * 20.0 + phase) / pi));
    CHECK(crossings.count == expected);
    REQUIRE(crossings.half_period);
    CHECK(*crossings.half_period == Approx(pi / omega).epsilon(1e-6));
}

TEST_CASE("fewer than two zero crossings give no half period", "[probe_analysis]") {
    const Signal s = sampled([](double t) { return std::cos(t); },
                             [](double t) { return -std::sin(t); }, 0.01, 3.0);
    const ZeroCrossings crossings = zero_crossings(s.time, s.u);
    CHECK(crossings.count == 1);
    CHECK_FALSE(crossings.half_period);
    CHECK(zero_crossings(s.time, std::vector<double>(s.time.size(), 0.0)).count == 0);
}

TEST_CASE("a crossing through an exact zero sample is counted once, at that sample",
          "[probe_analysis]") {
    const std::vector<double> time = {0, 1, 2, 3, 4, 5, 6};
    const std::vector<double> u = {1, 0, -1, -1, 0, 0, 2};
    const ZeroCrossings crossings = zero_crossings(time, u);
    CHECK(crossings.count == 2);
    REQUIRE(crossings.half_period);
    // Interpolated between the bracketing non-zero samples: (0, 1)-(2, -1) gives t = 1,
    // (3, -1)-(6, 2) gives t = 4.
    CHECK(*crossings.half_period == Approx(4.0 - 1.0));
}

TEST_CASE("the first peak of a sine is refined by the parabola through three samples",
          "[probe_analysis]") {
    const double omega = 0.6515, amplitude = 0.015;
    // A coarse step, so the best raw sample misses the peak visibly.
    const double h = 0.1;
    const Signal s =
        sampled([&](double t) { return amplitude * std::sin(omega * t); },
                [&](double t) { return amplitude * omega * std::cos(omega * t); }, h, 20.0);
    const std::optional<Peak> peak = first_peak(s.time, s.u);
    REQUIRE(peak);
    const double peak_time = pi / (2 * omega);
    double raw_best = 0.0;
    for (double value : s.u)
        raw_best = std::max(raw_best, value);
    const double raw_error = amplitude - raw_best;
    REQUIRE(raw_error > 1e-7 * amplitude);
    CHECK(std::abs(peak->value - amplitude) < raw_error / 100);
    CHECK(peak->time == Approx(peak_time).epsilon(1e-3));
    // Far inside one step: the parabola locates the vertex, not just the best sample.
    CHECK(std::abs(peak->time - peak_time) < 1e-3 * h);
}

TEST_CASE("the first peak may be a minimum, and a start from rest is not a peak",
          "[probe_analysis]") {
    const double omega = 2.0, amplitude = 0.5;
    // u = -A (1 - cos wt): v(0) = 0 exactly, first extremum a minimum -2A at t = pi / w.
    const Signal s =
        sampled([&](double t) { return -amplitude * (1 - std::cos(omega * t)); },
                [&](double t) { return -amplitude * omega * std::sin(omega * t); }, 0.01, 5.0);
    const std::optional<Peak> peak = first_peak(s.time, s.u);
    REQUIRE(peak);
    CHECK(peak->value == Approx(-2 * amplitude).epsilon(1e-8));
    CHECK(peak->time == Approx(pi / omega).epsilon(1e-6));
}

TEST_CASE("a monotonic signal has no first peak", "[probe_analysis]") {
    const Signal s =
        sampled([](double t) { return t * t; }, [](double t) { return 2 * t; }, 0.01, 1.0);
    CHECK_FALSE(first_peak(s.time, s.u));
    // Nor has one that turns but has not yet fallen to half its peak, nor one falling from
    // its start.
    const std::vector<double> time = {0, 1, 2, 3}, turning = {0, 1, 1.5, 1.2},
                              falling = {1, 0.8, 0.4, 0.1};
    CHECK_FALSE(first_peak(time, turning));
    CHECK_FALSE(first_peak(time, falling));
}

TEST_CASE("a ripple on the rising flank does not make a first peak", "[probe_analysis]") {
    // The first mode with a small fast component, as at the cantilever's tip: the velocity
    // changes sign on the way up, but the peak is the first-mode one near pi / (2 omega).
    const double omega = 0.6515, amplitude = 0.015, ripple = 2e-4, fast = 40.0;
    const Signal s = sampled(
        [&](double t) { return amplitude * std::sin(omega * t) + ripple * std::sin(fast * t); },
        [&](double t) {
            return amplitude * omega * std::cos(omega * t) + ripple * fast * std::cos(fast * t);
        },
        0.005, 10.0);
    int velocity_sign_changes = 0;
    for (std::size_t i = 1; i < s.v.size() && s.time[i] < 2.0; ++i)
        velocity_sign_changes += (s.v[i - 1] > 0) != (s.v[i] > 0);
    REQUIRE(velocity_sign_changes > 0);
    const std::optional<Peak> peak = first_peak(s.time, s.u);
    REQUIRE(peak);
    CHECK(peak->value == Approx(amplitude).epsilon(ripple / amplitude * 1.01));
    CHECK(peak->time == Approx(pi / (2 * omega)).epsilon(0.1));
}
