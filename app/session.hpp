// A simulation and its pictures: owns the scene, the run (engine state and everything
// recorded), the renderer and the run's outputs. `hmps run`, `render`, `record` and `snapshot`
// drive it; an interactive front end can drive it the same way: start, pause and tick for
// playback, step and advance_to, reset, parameter and camera changes between steps, and
// frame() for the picture of the current state. A [shell] scene runs a Run, a [solid] scene a
// SolidRun, held as one std::variant: everything but run() and state() (the shell's own) works
// for both, and an output written from record() is written once for both. A static scene
// (scene.static) is solved by solve_static() instead of stepped. A session can write
// checkpoints as it steps, restore one, and draw a saved run (checkpoint.hpp).
#pragma once

#include "checkpoint.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "solid_run.hpp"
#include "summary.hpp"

#include "render/image.hpp"
#include "render/offscreen_context.hpp"
#include "render/renderer.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hmps {

class Session {
  public:
    // Loads the scene file with the overrides ("key.path=value", as --set) and builds the run
    // at t = 0. until replaces scene.duration as the end time. Throws InputError. The GL
    // context is made by the first frame(), so sessions that never draw need no GL.
    explicit Session(std::string scene_file, std::vector<std::string> overrides = {},
                     std::optional<double> until = std::nullopt);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    const Scene& scene() const { return scene_; }
    bool solid() const { return std::holds_alternative<SolidRun>(run_); }
    // The run of a [shell] scene and of a [solid] one; each throws std::logic_error for the
    // other kind.
    const Run& run() const;
    const State& state() const { return run().state(); }
    const SolidRun& solid_run() const;
    // Of either kind of run.
    const std::variant<Run, SolidRun>& any_run() const { return run_; }
    const RunRecord& record() const;
    double time() const;
    long long steps() const;
    const RunSettings& settings() const { return record().settings(); }
    // Live changes between steps (the next step uses them): the step, output and check
    // intervals and the energy limit of either run, and a shell run itself (Run::set_model
    // for new loads, damping or contact on the same lattice). mutable_run() throws
    // std::logic_error for a [solid] scene.
    void set_settings(const RunSettings& settings);
    Run& mutable_run();
    double end_time() const { return until_.value_or(scene_.duration); }

    // Playback: while started, tick(wall_seconds) advances simulated time by
    // wall_seconds * render.time_scale, the speed of a movie of the scene.
    void start() { running_ = true; }
    void pause() { running_ = false; }
    bool running() const { return running_; }
    void tick(double wall_seconds);

    // Exactly `count` steps, running or paused.
    void step(long long count = 1);
    // Steps until the time is reached (the first step at or after it).
    void advance_to(double time);
    // Checks the current state now, as the run does every checks.interval steps.
    void check();
    // A static scene (scene.static): the equilibrium (or linear response) from the state at
    // t = 0, recorded as the run's final state; its statistics go into summary(). A solve that
    // did not converge or failed is a failure() (NumericalFailure thrown) as for a run.
    void solve_static();
    const std::optional<StaticResult>& static_result() const { return static_result_; }
    // The stepping methods throw NumericalFailure and keep throwing it, without stepping,
    // until reset(): the failing state stays on show and in the records.
    const std::string& failure() const { return failure_; }

    // Rebuilds the run from the loaded scene: t = 0, the same state bit for bit, records
    // cleared, paused.
    void reset();
    // Changes one scene key as `--set key=value` would, re-reading the scene file with the
    // override; an invalid value throws InputError and changes nothing. render.* and camera.*
    // keys take effect at the next frame without a reset; any other key rebuilds the run
    // (reset()).
    void set_parameter(const std::string& key, const std::string& value);
    // The camera of the next frames, until a camera.* parameter derives it from the scene
    // file and the camera overrides again; other parameters keep it.
    void set_camera(const render::Camera& camera) { scene_.render.camera = camera; }
    const std::vector<std::string>& overrides() const { return overrides_; }

    // Draws the current state with the scene's render and camera settings. Throws
    // render::RenderError when no GL context can be made.
    render::Image frame();

    // Wall time spent stepping since the last reset, and the summary of the run so far.
    double stepping_seconds() const { return stepping_seconds_; }
    // Steps this session took since the last reset; fewer than steps() after a restore.
    long long steps_taken() const { return steps_taken_; }
    RunSummary summary() const;
    // timeseries.csv and summary.json in the directory (see output.hpp).
    void write_run_outputs(const std::filesystem::path& directory) const;
    // The current state as one VTK file: .vtp for a shell, .vtu for a solid (vtk_output.hpp);
    // the extension is the one to give VtkSeries.
    std::string vtk_text() const;
    const char* vtk_extension() const;

    // Checkpoints: from now on, the state and the records at every `interval` of simulated
    // time (k * interval, k = 1, 2, ..., at the first step at or after it) go to the writer,
    // which the session then owns; write_checkpoint() adds one of the current state (the end
    // of a run). identity() is what a checkpoint records of this session.
    void write_checkpoints(std::unique_ptr<CheckpointWriter> writer, double interval);
    void write_checkpoint();
    const CheckpointWriter* checkpoints() const { return checkpoints_.get(); }
    // Wall seconds of the last checkpoint: assembling it, writing and syncing both files.
    double checkpoint_seconds() const { return checkpoint_seconds_; }
    CheckpointIdentity identity(double interval) const;
    // Replaces the state and the records by a checkpoint's of this scene (the caller checked
    // require_same_scene()); InputError when it does not fit this model.
    void restore(const ArchiveReader& checkpoint);
    // Draws a saved run: from now on, a step or advance to a later step first restores the
    // last of these checkpoints at or before it (when it is ahead of the current state), then
    // steps on from there, instead of stepping all the way.
    void draw_from(std::filesystem::path directory, std::vector<CheckpointEntry> saved);

  private:
    // The run at t = 0; sets lattice_ and dt_stable_, which are declared before run_ for it.
    std::variant<Run, SolidRun> build_run();
    // Steps to end_step through the checkpoint steps and from the saved states on the way;
    // keeps a numerical failure in failure_.
    void advance_to_step(long long end_step);
    template <class Action> void guarded(Action action);
    void restore_saved_before(long long end_step);
    long long next_checkpoint_step() const;
    render::FrameInfo frame_info() const;
    const Timeseries& timeseries() const;
    const std::vector<Probe>& probes() const;

    std::string scene_file_;
    std::vector<std::string> overrides_;
    std::optional<double> until_;
    Scene scene_;
    RectangleLattice lattice_; // set by build_run()
    double dt_stable_ = 0.0;
    std::variant<Run, SolidRun> run_;
    std::optional<StaticResult> static_result_;
    bool running_ = false;
    std::string failure_;
    double stepping_seconds_ = 0.0;
    long long steps_taken_ = 0; // stepped by this session, not restored from a checkpoint

    std::unique_ptr<CheckpointWriter> checkpoints_;
    CheckpointIdentity checkpoint_identity_; // computed once, when checkpoints start
    double checkpoint_interval_ = 0.0;
    double checkpoint_seconds_ = 0.0;
    long long checkpoints_taken_ = 0; // k of the last k * interval written or passed
    std::filesystem::path saved_directory_;
    std::vector<CheckpointEntry> saved_;

    std::unique_ptr<render::OffscreenContext> context_;
    std::unique_ptr<render::Renderer> renderer_;
};

} // namespace hmps
