#include "commands.hpp"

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

// `hmps run` of a scene with scene.static = true: dynamic relaxation to equilibrium instead of a
// run in time; outputs as for a run, with the solve's statistics in the summary.
// Why a static solve stopped short, and what to change.
std::string static_failure(const StaticResult& result, const Scene& scene) {
    const bool newton = scene.static_linear || scene.static_method == StaticMethod::newton;
    const std::string residual = " (residual " + format_number(result.residual, "%.3g") +
                                 ", tolerance " + format_number(scene.static_tolerance, "%.3g") +
                                 ")";
    if (scene.static_linear)
        return "static solve: the linear system K0 u = f could not be solved to the tolerance" +
               residual + "; the supports may leave a rigid motion free (add a constraint)";
    if (result.round_off_floor)
        return "static solve stopped after " + std::to_string(result.steps) + " Newton iterations" +
               residual +
               ": the residual fell far below its start, then stopped at the round-off floor "
               "of the forces; raise static.tolerance above it, or for a linear-theory "
               "reference use static.linear = true";
    if (result.stalled)
        return "static solve stalled after " + std::to_string(result.steps) +
               (newton ? " Newton iterations" : " relaxation steps") + residual +
               (newton ? ": the load increment was halved 12 times; raise static.load_steps "
                         "(now " +
                             std::to_string(scene.static_load_steps) +
                             ") or check for an instability (buckling, a free rigid motion)"
                       : ": the residual stopped falling; try static.method = \"newton\" "
                         "or raise static.tolerance");
    return "static solve did not converge in " + std::to_string(result.steps) +
           (newton ? " Newton iterations" : " relaxation steps") + residual +
           "; raise static.max_iterations or static.tolerance";
}

int execute_static(const CommandOptions& options, const Console& console, const Scene& scene) {
    if (options.until)
        throw InputError("--until: " + scene.file +
                         " is a static solve (scene.static = true), which has no end time; "
                         "allowed: --until only for scenes run in time");
    const fs::path directory = options.out.value_or("out/" + scene.name);
    prepare_output_directory(directory);
    std::unique_ptr<VtkSeries> vtk;
    if (options.vtk) {
        prepare_output_directory(*options.vtk, "--vtk");
        vtk = std::make_unique<VtkSeries>(*options.vtk, scene.name);
    }
    Setup setup = build_setup(scene);
    RunSettings settings;
    settings.dt = setup.dt;
    settings.output_interval = 1.0; // a run that never steps samples only its ends
    settings.check_interval = scene.check_interval;
    settings.energy_growth = scene.energy_growth;
    settings.safety = scene.safety;
    Run run(std::move(setup.model), std::move(setup.state), std::move(setup.probes), settings);
    if (vtk) vtk->write(run.state().time, vtk_polydata(run.model(), run.state()));

    StaticSettings solve;
    solve.tolerance = scene.static_tolerance;
    solve.max_steps = scene.static_max_iterations;
    solve.load_steps = scene.static_load_steps;
    solve.stop_requested = [] { return interrupt_requested(); };
    RunFacts facts;
    facts.lattice = setup.lattice;
    facts.dt_stable = setup.dt_stable;
    facts.threads = omp_get_max_threads();
    facts.static_tolerance = scene.static_tolerance;
    facts.static_linear = scene.static_linear;
    facts.static_method = scene.static_method;
    const auto start = std::chrono::steady_clock::now();
    try {
        facts.relaxation = run.solve_static(solve, scene.static_method, scene.static_linear);
        facts.interrupted = facts.relaxation->stopped;
        if (!facts.relaxation->converged && !facts.interrupted)
            facts.failure = static_failure(*facts.relaxation, scene);
    } catch (const NumericalFailure& failure) {
        facts.failure = failure.what();
    }
    facts.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    facts.end_time = run.state().time;
    if (vtk) {
        vtk->write(run.state().time, vtk_polydata(run.model(), run.state()));
        vtk->finish();
    }

    const RunSummary summary = summarize_run(scene, run, facts);
    report_stop(summary, console);
    write_run_outputs(directory, run.timeseries(), summary);
    if (options.quiet) return exit_code(summary);
    console.out << summary_text(summary);
    if (vtk)
        console.out << "  " << vtk->files() << " VTK files and "
                    << (vtk->directory() / vtk->collection_file()).string() << "\n";
    console.out << "  outputs in " << directory.string() << "\n";
    return exit_code(summary);
}

// render and record draw a run in time, which a static scene does not have.
void require_time_run(const Session& session, const std::string& command) {
    if (session.scene().static_solve)
        throw InputError(session.scene().file + ": scene.static: hmps " + command +
                         " draws a run in time; allowed: hmps run for a static solve, or "
                         "--set scene.static=false --set scene.duration=T");
}

// A snapshot shows a state of the scene's run, which ends at scene.duration.
void require_snapshot_time(const Session& session, double time) {
    const double duration = session.scene().duration;
    if (time > duration)
        throw InputError("--time: " + format_number(time) + " s is beyond the end of " +
                         session.scene().file + " (scene.duration = " + format_number(duration) +
                         " s); allowed: 0.." + format_number(duration) +
                         ", or a longer run with --set scene.duration=" + format_number(time));
}

} // namespace

int execute_run(const CommandOptions& options, const Console& console) {
    set_threads(options);
    {
        const Scene scene = load_scene(options.scene, options.overrides);
        if (scene.static_solve) return execute_static(options, console, scene);
    }
    Session session(options.scene, options.overrides, options.until);
    const fs::path directory = run_output_directory(options, session);
    const std::unique_ptr<VtkSeries> vtk = vtk_series(options, session);
    const double end_time = session.end_time();
    const FrameSchedule schedule =
        vtk ? every(options.vtk_interval.value_or(session.settings().output_interval), end_time)
            : every(end_time / progress_slices, end_time);
    record(session, schedule, {nullptr, vtk.get()}, console);
    return finish_run(session, directory, options, console, "", vtk.get());
}

int execute_render(const CommandOptions& options, const Console& console) {
    set_drawing_threads(options);
    Session session(options.scene, options.overrides, options.until);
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
    Session session(options.scene, options.overrides, options.until);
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
    // t = 0 nothing runs and the scene's duration serves.
    Session session(options.scene, options.overrides,
                    time > 0.0 ? std::optional<double>(time) : std::nullopt);
    if (time > 0.0) require_time_run(session, "snapshot --time");
    require_snapshot_time(session, time);
    prepare_parent_directory(*options.output);
    if (time > 0.0 && !record(session, every(time / progress_slices, time), {}, console)) {
        throw_if_interrupted(); // no picture: the state at T was not reached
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
