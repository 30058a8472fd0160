// A simulation and its pictures: owns the scene, the run (engine state and everything
// recorded), the renderer and the run's outputs. `hmps run`, `render`, `record` and `snapshot`
// drive it; an interactive front end can drive it the same way: start, pause and tick for
// playback, step and advance_to, reset, parameter and camera changes between steps, and
// frame() for the picture of the current state. A [shell] scene runs a Run, a [solid] scene a
// SolidRun; everything but run() and state() (the shell's own) works for both.
#pragma once

#include "changes_log.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "solid_run.hpp"
#include "summary.hpp"

#include "render/image.hpp"
#include "render/offscreen_context.hpp"
#include "render/renderer.hpp"

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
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
    bool solid() const { return solid_run_ != nullptr; }
    // The run of a [shell] scene and of a [solid] one; each throws std::logic_error for the
    // other kind.
    const Run& run() const;
    const State& state() const { return run().state(); }
    const SolidRun& solid_run() const;
    // Of either kind of run.
    double time() const;
    long long steps() const;
    const RunSettings& settings() const;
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
    // The stepping methods throw NumericalFailure and keep throwing it, without stepping,
    // until reset(): the failing state stays on show and in the records.
    const std::string& failure() const { return failure_; }

    // Rebuilds the run from the loaded scene: t = 0, the same state bit for bit, records
    // cleared, paused. Logged in changes() as a reset.
    void reset();
    // The current value of a scene key ("damping.mass", "load[0].acceleration") as TOML text:
    // the Scene field the key is bound to (parameters.hpp), else the value in the file with
    // the overrides, else the registry default; "" for an absent key without a default.
    // Throws InputError for an unknown key.
    std::string get(const std::string& key) const;
    // Changes one scene key as `--set key=value` would: validated by the scene reader, with
    // its messages, on the file as read at the start (an invalid value throws InputError and
    // changes nothing), then applied by the key's effect (`hmps keys`): display keys at the
    // next frame; live keys at the next step, time and step going on (live_parameters.hpp);
    // rebuild-keep-state keys by a new model on the same lattice with the state carried over;
    // restart keys rebuild the run at t = 0. In a [solid] scene every key but the display
    // keys restarts. Every change is logged in changes().
    void set(const std::string& key, const std::string& value);
    // The effect a change of the key has in this session.
    Effect effect_of(const std::string& key) const;
    // The changes made so far, in order, for changes.jsonl (changes_log.hpp).
    const std::vector<ParameterChange>& changes() const { return changes_; }
    // Makes the changes of a changes.jsonl again, each when the run reaches its step: the
    // stepping methods stop there, make it, and go on. A change that cannot be made throws
    // InputError naming file:line.
    void replay(const std::vector<ParameterChange>& changes, const std::string& file);
    // The camera of the next frames, until a camera.* parameter derives it from the scene
    // file and the camera overrides again; other parameters keep it.
    void set_camera(const render::Camera& camera) { scene_.render.camera = camera; }
    const std::vector<std::string>& overrides() const { return overrides_; }

    // Draws the current state with the scene's render and camera settings. Throws
    // render::RenderError when no GL context can be made.
    render::Image frame();

    // Wall time spent stepping since the last reset, and the summary of the run so far.
    double stepping_seconds() const { return stepping_seconds_; }
    RunSummary summary() const;
    // timeseries.csv, summary.json (see output.hpp) and changes.jsonl in the directory.
    void write_run_outputs(const std::filesystem::path& directory) const;
    // The current state as one VTK file: .vtp for a shell, .vtu for a solid (vtk_output.hpp);
    // the extension is the one to give VtkSeries.
    std::string vtk_text() const;
    const char* vtk_extension() const;

  private:
    void build_run();
    template <class Advance> void advance(Advance advance_run);
    void make_due_changes();
    long long steps_to_reach(double time) const;
    render::FrameInfo frame_info() const;
    const Timeseries& timeseries() const;
    const std::vector<Probe>& probes() const;

    std::string scene_file_;
    std::vector<std::string> overrides_;
    std::optional<double> until_;
    SceneSource source_; // the file as read at the start
    Scene scene_;
    std::unique_ptr<Run> run_;            // a [shell] scene
    std::unique_ptr<SolidRun> solid_run_; // a [solid] scene
    RectangleLattice lattice_;
    double dt_stable_ = 0.0;
    double dt_elastic_ = 0.0; // the elastic part of dt_stable_, for live changes
    std::vector<ParameterChange> changes_;
    std::deque<ParameterChange> replay_; // changes still to make again
    std::string replay_file_;
    bool running_ = false;
    std::string failure_;
    double stepping_seconds_ = 0.0;

    std::unique_ptr<render::OffscreenContext> context_;
    std::unique_ptr<render::Renderer> renderer_;
};

} // namespace hmps
