#include "progress.hpp"

#include "number_format.hpp"

#include <algorithm>
#include <string>

namespace hmps {

ProgressBar::ProgressBar(std::ostream& stream, double end_time, bool enabled)
    : stream_(stream), end_time_(end_time), enabled_(enabled), start_(Clock::now()),
      last_draw_(start_) {}

void ProgressBar::update(double time, long long steps) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    drawn_ = true;

    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double fraction = std::clamp(time / end_time_, 0.0, 1.0);
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::string line = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                       std::string(static_cast<std::size_t>(width - filled), '.') + "] " +
                       format_number(time, "%.4g") + " / " + format_number(end_time_, "%.4g") +
                       " s";
    if (elapsed > 0.0 && fraction > 0.0) {
        line += "  " + format_number(static_cast<double>(steps) / elapsed, "%.3g") +
                " steps/s  ETA " + format_number(elapsed * (1.0 - fraction) / fraction, "%.0f") +
                " s";
    }
    stream_ << line << "\x1b[K" << std::flush; // erase what a longer earlier line left
}

void ProgressBar::finish() {
    if (!drawn_) return;
    stream_ << "\r\x1b[K" << std::flush;
    drawn_ = false;
}

} // namespace hmps
