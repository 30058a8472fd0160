#include "commands.hpp"

#include "changes_log.hpp"
#include "checkpoint.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
#include "movie_encoder.hpp"
#include "number_format.hpp"
#include "output.hpp"
#include "png_frames.hpp"
#include "recorder.hpp"
#include "scene_setup.hpp"
#include "session.hpp"
#include "summary.hpp"
#include "vtk_output.hpp"

#include <omp.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

namespace hmps {
namespace fs = std::filesystem;
namespace {

// Progress-bar updates for a run that takes no frames; the steps taken are the same.
constexpr int progress_slices = 1000;

void set_threads(const CommandOptions& options) {
    if (options.threads) omp_set_num_threads(*options.threads);
}

// Without --threads, a run steps on one thread below step_split_masters masters: such a
// step (under 2 ms on one core) is too small to split on a shared machine, where a thread
// waiting at a barrier for a busy core costs more than the half step it saves (the
// cantilever's 961 masters to t = 5 s: 0.30 s on one thread, 0.57 s on two while two other
// jobs ran; 0.22 s and 0.19 s on a quiet machine). Larger runs take every core.
constexpr int step_split_masters = 10000;

void set_stepping_threads(const CommandOptions& options, const Session& session) {
    if (options.threads) return;
    const int masters =
        session.solid() ? session.solid_run().model().masters : session.run().model().masters;
    omp_set_num_threads(masters < step_split_masters ? 1 : omp_get_num_procs());
}

// The commands that draw step the engine on one thread unless --threads says otherwise: the
// software rasteriser and ffmpeg keep both cores busy, and an OpenMP team waiting at its
// barriers for a busy core steps slower than one thread (cantilever at 1280x720: 0.6 ms a
// frame on one thread, 3.4 ms on two, 47 ms on two while other jobs ran).
void set_drawing_threads(const CommandOptions& options) {
    omp_set_num_threads(options.threads.value_or(1));
}

fs::path run_output_directory(const CommandOptions& options, const Session& session) {
    const fs::path directory = options.out.value_or("out/" + session.scene().name);
    prepare_output_directory(directory);
    return directory;
}

std::unique_ptr<VtkSeries> vtk_series(const CommandOptions& options, const Session& session) {
    if (!options.vtk) return nullptr;
    prepare_output_directory(*options.vtk, "--vtk");
    return std::make_unique<VtkSeries>(*options.vtk, session.scene().name, session.vtk_extension());
}

// The parent directory of an -o FILE, created like an output directory.
void prepare_parent_directory(const fs::path& file) {
    prepare_output_directory(file.has_parent_path() ? file.parent_path() : fs::path("."), "-o",
                             DirectoryWriters::shared);
}

// Runs the frame loop with a progress bar. A numerical failure or an interrupt ends it after
// the outputs up to it were completed; the session keeps the failure for the summary, and only
// a loop that ran to the end returns statistics.
std::optional<RecordingStatistics> record(Session& session, const FrameSchedule& schedule,
                                          const FrameOutputs& outputs, const Console& console) {
    ProgressBar progress(console.err, session.end_time(), console.progress);
    std::optional<RecordingStatistics> statistics;
    try {
        statistics = record_frames(session, schedule, session.end_time(), outputs, progress);
    } catch (const NumericalFailure&) {
    } catch (const Interrupted&) {
    }
    progress.finish();
    return statistics;
}

// 0, 3 for a numerical failure, 128 + the signal for an interrupted run.
int exit_code(const RunSummary& summary) {
    if (summary.interrupted) return interrupted_exit_code();
    return summary.ok ? exit_ok : exit_numerical_failure;
}

// The stderr lines for a run that did not reach its end.
void report_stop(const RunSummary& summary, const Console& console) {
    if (!summary.ok) console.err << "hmps: numerical failure: " << summary.message << "\n";
    if (summary.interrupted)
        console.err << "hmps: " << interrupt_text()
                    << " at t = " << format_number(summary.time_reached) << " s (step "
                    << summary.steps << "); outputs written up to there\n";
}

// Writes timeseries.csv and summary.json, reports a failure and prints the summary, what was
// recorded and the VTK series.
int finish_run(const Session& session, const fs::path& directory, const CommandOptions& options,
               const Console& console, const std::string& recorded, const VtkSeries* vtk) {
    const RunSummary summary = session.summary();
    report_stop(summary, console);
    session.write_run_outputs(directory);
    if (options.quiet) return exit_code(summary);
    console.out << summary_text(summary) << recorded;
    if (vtk)
        console.out << "  " << vtk->files() << " VTK files and "
                    << (vtk->directory() / vtk->collection_file()).string() << "\n";
    console.out << "  outputs in " << directory.string() << "\n";
    return exit_code(summary);
}

std::string frames_text(const RecordingStatistics& statistics, const std::string& where) {
    return "  " + std::to_string(statistics.frames) + " frames " + where + " in " +
           format_number(statistics.wall_s, "%.3g") + " s (" +
           format_number(static_cast<double>(statistics.frames) / statistics.wall_s, "%.3g") +
           " frames/s)\n";
}

// The time of a static solution in its VTK series: the end of the loads' ramps, or 1 (the
// full load) when nothing ramps, so the reference at t = 0 and the solution never share one.
double static_solution_time(const Session& session) {
    return session.time() > 0.0 ? session.time() : 1.0;
}

// `hmps run` of a scene with scene.static = true: a static solve (Newton by default, dynamic
// relaxation or the linear response as the scene chooses) instead of a run in time; outputs as
// for a run, with the solve's statistics in the summary.
int execute_static(const CommandOptions& options, const Console& console, const Scene& scene) {
    const std::string why = " is a static solve (scene.static = true), which ";
    if (options.until)
        throw InputError("--until: " + scene.file + why +
                         "has no end time; allowed: --until only for scenes run in time");
    if (options.checkpoint_interval)
        throw InputError("--checkpoint-interval: " + scene.file + why +
                         "does not step; allowed: --checkpoint-interval only for scenes run "
                         "in time");
    if (options.replay)
        throw InputError("--replay: " + scene.file + why +
                         "has no steps to change; allowed: --replay for scenes run in time");
    Session session(options.scene, options.overrides);
    const fs::path directory = run_output_directory(options, session);
    const std::unique_ptr<VtkSeries> vtk = vtk_series(options, session);
    if (vtk) vtk->write(0.0, session.vtk_text());
    // static.write_increments: a frame of every converged increment, timed by its number.
    const bool increment_frames = vtk && scene.static_write_increments;
    int increments = 0;
    const auto write_increment = [&] {
        ++increments;
        vtk->write(increments, session.vtk_text());
    };
    try {
        session.solve_static(increment_frames ? std::function<void()>(write_increment)
                                              : std::function<void()>());
    } catch (const NumericalFailure&) {
        // Kept by the session for the summary.
    }
    if (vtk) {
        // The solution was the last increment's frame, unless the solve stopped short of it.
        const bool solution_written =
            increments > 0 && session.static_result() && session.static_result()->converged;
        if (!solution_written)
            vtk->write(increment_frames ? increments + 1.0 : static_solution_time(session),
                       session.vtk_text());
        vtk->finish();
    }
    return finish_run(session, directory, options, console, "", vtk.get());
}

// render and record draw a run in time, which a static scene does not have.
void require_time_run(const Session& session, const std::string& command) {
    if (session.scene().static_solve)
        throw InputError(session.scene().file + ": scene.static: hmps " + command +
                         " draws a run in time; allowed: hmps run or hmps snapshot for a static "
                         "solve, or --set scene.static=false --set scene.duration=T");
}

// The checkpointed run behind --resume or --from: where its checkpoints are, their index, and
// the last one's identity, its scene file checked unchanged.
struct SavedRun {
    fs::path directory;
    std::vector<CheckpointEntry> entries;
    CheckpointIdentity identity;
    fs::path last() const { return directory / entries.back().file; }
};

// A snapshot shows a state of the run, which ends at `end`.
void require_snapshot_time(double time, double end, const std::string& what) {
    if (time > end)
        throw InputError("--time: " + format_number(time) + " s is beyond the end of " + what +
                         "; allowed: 0.." + format_number(end) +
                         ", or a longer run with --set scene.duration=" + format_number(time));
}

SavedRun open_saved_run(const CommandOptions& options, const std::string& given,
                        const std::string& flag) {
    SavedRun saved;
    saved.directory = find_checkpoints(given, flag);
    saved.entries = read_checkpoint_index(saved.directory);
    const ArchiveReader last = read_checkpoint(saved.last());
    saved.identity = read_identity(last);
    std::error_code error;
    if (!options.scene.empty() && !fs::equivalent(options.scene, saved.identity.scene_file, error))
        throw InputError(flag + " " + given + ": a run of " + saved.identity.scene_file +
                         ", not of " + options.scene + "; allowed: no SCENE, or the saved run's");
    require_same_scene(saved.identity, last.origin());
    return saved;
}

// The session a drawing command steps: the scene's from t = 0, or with --from the saved run's,
// drawn from its checkpoints. Overrides with --from may change only the picture.
std::unique_ptr<Session> open_session(const CommandOptions& options, std::optional<double> until) {
    if (!options.from) return std::make_unique<Session>(options.scene, options.overrides, until);
    const SavedRun saved = open_saved_run(options, *options.from, "--from");
    std::vector<std::string> overrides = saved.identity.overrides;
    for (const std::string& assignment : options.overrides) {
        if (!assignment.starts_with("render.") && !assignment.starts_with("camera."))
            throw InputError("--set " + assignment +
                             ": with --from the physics is the saved run's; allowed: render.* "
                             "and camera.* keys (and the flags for them)");
        overrides.push_back(assignment);
    }
    auto session = std::make_unique<Session>(saved.identity.scene_file, overrides,
                                             options.until ? options.until : saved.identity.until);
    session->draw_from(saved.directory, saved.entries);
    return session;
}

// Steps a session to its end with the VTK series and checkpoints of `hmps run`, then writes
// the outputs.
int run_to_end(Session& session, const fs::path& directory, const CommandOptions& options,
               const Console& console) {
    const std::unique_ptr<VtkSeries> vtk = vtk_series(options, session);
    const double end_time = session.end_time();
    const FrameSchedule schedule =
        vtk ? every(options.vtk_interval.value_or(session.settings().output_interval), end_time)
            : every(end_time / progress_slices, end_time);
    record(session, schedule, {nullptr, vtk.get()}, console);
    if (session.failure().empty()) session.write_checkpoint();
    std::string recorded;
    if (const CheckpointWriter* checkpoints = session.checkpoints())
        recorded = "  " + std::to_string(checkpoints->entries().size()) + " checkpoints in " +
                   checkpoints->directory().string() + " (the last " +
                   format_number(static_cast<double>(checkpoints->last_bytes()) / 1e6, "%.3g") +
                   " MB, written in " + format_number(session.checkpoint_seconds(), "%.3g") +
                   " s)\n";
    return finish_run(session, directory, options, console, recorded, vtk.get());
}

// `hmps run --resume DIR`: the saved run's scene and overrides, its last checkpoint restored,
// on to the end (--until moves it) with the same checkpoint interval.
int execute_resume(const CommandOptions& options, const Console& console) {
    if (!options.overrides.empty())
        throw InputError("--set: --resume continues the saved run with its scene and overrides; "
                         "allowed: no --set (start a new run to change the scene)");
    if (options.checkpoint_interval)
        throw InputError("--checkpoint-interval: --resume keeps the saved run's interval; "
                         "allowed: no --checkpoint-interval with --resume");
    if (options.replay)
        throw InputError("--replay: --resume makes the saved run's changes, replayed ones "
                         "included; allowed: no --replay with --resume");
    const SavedRun saved = open_saved_run(options, *options.resume, "--resume");
    Session session(saved.identity.scene_file, saved.identity.overrides,
                    options.until ? options.until : saved.identity.until);
    session.restore(read_checkpoint(saved.last()));
    set_stepping_threads(options, session);
    // The run's own output directory, unless --out moves the rest of it elsewhere.
    const fs::path given = *options.resume;
    const fs::path original = saved.directory == checkpoint_directory(given)
                                  ? given
                                  : (given.has_parent_path() ? given.parent_path() : ".");
    const fs::path directory = options.out.value_or(original.string());
    prepare_output_directory(directory);
    std::error_code error;
    const bool same_place = !options.out || fs::equivalent(directory, original, error);
    session.write_checkpoints(std::make_unique<CheckpointWriter>(
                                  checkpoint_directory(directory),
                                  same_place ? saved.entries : std::vector<CheckpointEntry>{}),
                              saved.identity.interval);
    return run_to_end(session, directory, options, console);
}

} // namespace

int execute_run(const CommandOptions& options, const Console& console) {
    set_threads(options);
    if (options.resume) return execute_resume(options, console);
    {
        const Scene scene = load_scene(options.scene, options.overrides);
        if (scene.static_solve) return execute_static(options, console, scene);
    }
    Session session(options.scene, options.overrides, options.until);
    set_stepping_threads(options, session);
    if (options.replay) session.replay(read_changes(*options.replay), *options.replay);
    const fs::path directory = run_output_directory(options, session);
    if (options.checkpoint_interval && *options.checkpoint_interval < session.settings().dt)
        throw InputError("--checkpoint-interval: " + format_number(*options.checkpoint_interval) +
                         " s is shorter than the step, " + format_number(session.settings().dt) +
                         " s; allowed: an interval of at least one step");
    if (options.checkpoint_interval)
        session.write_checkpoints(
            std::make_unique<CheckpointWriter>(checkpoint_directory(directory)),
            *options.checkpoint_interval);
    return run_to_end(session, directory, options, console);
}

int execute_render(const CommandOptions& options, const Console& console) {
    set_drawing_threads(options);
    const std::unique_ptr<Session> opened = open_session(options, options.until);
    Session& session = *opened;
    require_time_run(session, "render");
    const fs::path directory = run_output_directory(options, session);
    prepare_output_directory(*options.frames, "--frames");
    const std::unique_ptr<VtkSeries> vtk = vtk_series(options, session);
    const RenderSettings& settings = session.scene().render;
    PngFrames frames(*options.frames, settings.png_compression);
    const auto statistics =
        record(session, movie_frames(session.end_time(), settings.fps, settings.time_scale),
               {&frames, vtk.get()}, console);
    const std::string recorded =
        statistics ? frames_text(*statistics, "in " + *options.frames) : "";
    return finish_run(session, directory, options, console, recorded, vtk.get());
}

int execute_record(const CommandOptions& options, const Console& console) {
    set_drawing_threads(options);
    const std::unique_ptr<Session> opened = open_session(options, options.until);
    Session& session = *opened;
    require_time_run(session, "record");
    const fs::path directory = run_output_directory(options, session);
    const std::unique_ptr<VtkSeries> vtk = vtk_series(options, session);
    const RenderSettings& settings = session.scene().render;
    prepare_parent_directory(*options.output);
    // Started before the run, so a missing ffmpeg or an odd size stops it at once.
    MovieEncoder movie(*options.output, settings.width, settings.height, settings.fps);
    const FrameSchedule schedule =
        movie_frames(session.end_time(), settings.fps, settings.time_scale);
    const auto statistics = record(session, schedule, {&movie, vtk.get()}, console);
    std::string recorded;
    if (statistics)
        recorded = frames_text(*statistics, "in " + *options.output) + "  movie " +
                   format_number(static_cast<double>(statistics->frames) / settings.fps, "%.3g") +
                   " s at " + format_number(settings.fps) + " fps of " +
                   format_number(session.end_time()) + " s simulated; recording ran at " +
                   format_number(session.end_time() / statistics->wall_s, "%.3g") +
                   " x real time\n";
    return finish_run(session, directory, options, console, recorded, vtk.get());
}

int execute_snapshot(const CommandOptions& options, const Console& console) {
    set_drawing_threads(options);
    const double time = *options.time;
    // The snapshot time is the run's end time (it spaces the samples the overlay plots); at
    // t = 0 nothing runs and the scene's duration serves. A saved run keeps its own.
    const std::unique_ptr<Session> opened =
        open_session(options, time > 0.0 ? std::optional<double>(time) : std::nullopt);
    Session& session = *opened;
    if (options.from)
        require_snapshot_time(time, session.end_time(),
                              "the saved run (t = " + format_number(session.end_time()) + " s)");
    else if (!session.scene().static_solve) // any T > 0 shows a static solution
        require_snapshot_time(time, session.scene().duration,
                              session.scene().file + " (scene.duration = " +
                                  format_number(session.scene().duration) + " s)");
    prepare_parent_directory(*options.output);
    // A static scene shows its reference at t = 0 and its solution at any later time.
    bool reached = true;
    if (time > 0.0 && session.scene().static_solve) {
        try {
            session.solve_static();
        } catch (const NumericalFailure&) {
            reached = false;
        }
    } else if (time > 0.0 && options.from) {
        // One advance: it restores the last checkpoint before the time and steps only the rest.
        try {
            session.advance_to(time);
            session.check();
        } catch (const NumericalFailure&) {
            reached = false;
        }
    } else if (time > 0.0) {
        reached = record(session, every(time / progress_slices, time), {}, console).has_value();
    }
    throw_if_interrupted(); // no picture: the state at T was not reached
    if (!reached) {
        console.err << "hmps: numerical failure: " << session.failure() << "\n";
        return exit_numerical_failure;
    }
    write_png(*options.output, session.frame(), session.scene().render.png_compression);
    if (!options.quiet)
        console.out << session.scene().name << ": t = " << format_number(session.time())
                    << " s (step " << session.steps() << ") in " << *options.output << "\n";
    return exit_ok;
}

} // namespace hmps
