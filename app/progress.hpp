// A one-line progress bar for terminals: simulated time / end, steps per second, ETA.
#pragma once

#include <chrono>
#include <ostream>

namespace hmps {

class ProgressBar {
  public:
    // Disabled bars print nothing (stderr not a terminal, or --quiet).
    ProgressBar(std::ostream& stream, double end_time, bool enabled);

    // steps: taken since the bar was made. Redraws at most about 10 times per second, so it
    // never slows the run down.
    void update(double time, long long steps);
    // Erases the bar, leaving the line for what is printed next.
    void finish();

  private:
    using Clock = std::chrono::steady_clock;

    std::ostream& stream_;
    double end_time_;
    bool enabled_;
    bool drawn_ = false;
    Clock::time_point start_;
    Clock::time_point last_draw_;
};

} // namespace hmps
