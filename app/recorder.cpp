#include "recorder.hpp"

#include "encoder_thread.hpp"
#include "errors.hpp"
#include "interrupt.hpp"

#include <chrono>

namespace hmps {

RecordingStatistics record_frames(Session& session, const FrameSchedule& schedule, double end_time,
                                  const FrameOutputs& outputs, ProgressBar& progress) {
    const auto start = std::chrono::steady_clock::now();
    RecordingStatistics statistics;
    EncoderThread encoder;
    const auto complete_outputs = [&] {
        if (outputs.images) encoder.submit([sink = outputs.images] { sink->finish(); });
        if (outputs.vtk) encoder.submit([series = outputs.vtk] { series->finish(); });
        encoder.finish();
    };
    long long last_vtk_step = -1;
    try {
        for (long long frame = 0; frame < schedule.count; ++frame) {
            throw_if_interrupted(); // also between frames that show the same step
            session.advance_to(schedule.time(frame));
            if (outputs.images)
                encoder.submit(
                    [sink = outputs.images, image = session.frame()] { sink->write(image); });
            // Frames closer than a step show the same state: a movie repeats it, but a VTK
            // series needs increasing times, so it gets the state once.
            if (outputs.vtk && session.steps() != last_vtk_step) {
                last_vtk_step = session.steps();
                encoder.submit([series = outputs.vtk, time = session.time(),
                                text = session.vtk_text()] { series->write(time, text); });
            }
            ++statistics.frames;
            progress.update(session.time(), session.steps());
        }
        session.advance_to(end_time);
        session.check();
    } catch (const NumericalFailure&) {
        complete_outputs();
        throw;
    } catch (const Interrupted&) {
        complete_outputs();
        throw;
    }
    complete_outputs();
    statistics.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return statistics;
}

} // namespace hmps
