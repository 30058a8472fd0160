// The frame loop shared by `hmps run --vtk`, `render` and `record`: advances a session
// through a frame schedule and, at each frame time, draws the state and captures its VTK text
// on the main thread (which holds the GL context), then hands both to the encoder thread,
// which encodes and writes them while the engine steps on to the next frame.
#pragma once

#include "frame_schedule.hpp"
#include "frame_sink.hpp"
#include "progress.hpp"
#include "session.hpp"
#include "vtk_output.hpp"

namespace hmps {

struct FrameOutputs {
    FrameSink* images = nullptr; // nullptr: nothing is drawn
    VtkSeries* vtk = nullptr;
};

struct RecordingStatistics {
    long long frames = 0;
    double wall_s = 0.0; // the whole loop: stepping, drawing, and waiting for the encoder
};

// Takes every frame of the schedule, then steps on to end_time and checks the final state. A
// frame that shows the same step as the one before adds no VTK file.
// On NumericalFailure, and on Interrupted (SIGINT or SIGTERM, polled between frames and by the
// run between chunks of steps), the frames before it are still completed (the movie is closed
// and kept, a PNG folder loses an earlier render's frames past the last one written) before
// the exception is rethrown; on any other error the outputs are abandoned.
RecordingStatistics record_frames(Session& session, const FrameSchedule& schedule, double end_time,
                                  const FrameOutputs& outputs, ProgressBar& progress);

} // namespace hmps
