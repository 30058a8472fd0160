// When frames are taken: frame k shows the first state at or after simulated time
// k * time_scale / fps, for k = 0, 1, ... up to the end time. The first frame is the initial
// state, and one second of movie shows time_scale seconds of simulation.
#pragma once

namespace hmps {

struct FrameSchedule {
    double interval = 0.0; // simulated seconds between frames (> 0)
    long long count = 0;   // frames, the one at t = 0 included

    double time(long long frame) const { return static_cast<double>(frame) * interval; }
};

// Frames every `interval` simulated seconds from 0 through end_time (an end time within
// round-off of a frame time gets that frame).
FrameSchedule every(double interval, double end_time);

// The schedule of a movie: interval time_scale / fps.
FrameSchedule movie_frames(double end_time, double fps, double time_scale);

} // namespace hmps
