#include "frame_schedule.hpp"

#include <cmath>

namespace hmps {

FrameSchedule every(double interval, double end_time) {
    FrameSchedule schedule;
    schedule.interval = interval;
    // The 1e-9 keeps an end time that is a whole number of intervals, written in decimal, from
    // losing its last frame to round-off.
    schedule.count = static_cast<long long>(std::floor(end_time / interval + 1e-9)) + 1;
    return schedule;
}

FrameSchedule movie_frames(double end_time, double fps, double time_scale) {
    return every(time_scale / fps, end_time);
}

} // namespace hmps
