// The simulation thread of `hmps serve` (design/SERVE.md §4.2): owns the stepping of a Session
// while it runs, applies the front end's commands in order between chunks of steps of at most
// ~5 ms of wall time, paces simulated time to wall time x time scale (re-syncing instead of
// catching up when more than 0.1 s behind, as MuJoCo's simulate does), holds the grab's
// pointer spring, and publishes what the frame thread draws as immutable DisplaySnapshots.
// While recording it also stops at every movie frame time and queues that snapshot (§4.4).
// The Session is not thread-safe: between start() and stop() only this thread touches it;
// anything else goes through call().
#pragma once

#include "scene.hpp"
#include "session.hpp"

#include "engine/pointer_spring.hpp"
#include "engine/solid_model.hpp"
#include "engine/solid_step.hpp"
#include "engine/state.hpp"
#include "render/renderer.hpp"

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace hmps::serve {

// The grab as drawn: a line from the attachment point to the target (true coordinates).
struct GrabView {
    std::array<double, 3> point{}, target{};
};

struct DisplaySnapshot {
    // The same pointer from one snapshot to the next until the model changes (a live edit, a
    // rebuild, a reset): the frame thread can compare pointers. A [solid] scene has
    // solid_model and solid_state instead of model and state.
    std::shared_ptr<const Model> model;
    State state;
    std::shared_ptr<const SolidModel> solid_model;
    SolidState solid_state;
    RenderSettings render;  // the scene's render settings (render.* keys are set here too)
    render::FrameInfo info; // Session::frame_info()
    bool running = false;
    std::string failure;        // the NumericalFailure's line; stepping stopped
    double achieved_speed = 0;  // simulated s per wall s over the last second while running
    double time_scale = 1;      // the pacing's simulated s per wall s
    std::uint64_t sequence = 0; // +1 per publish
    std::optional<GrabView> grab;
    bool recording = false;
    long long recorded_frames = 0; // movie frames queued since start_recording()
};

class SimulationHost {
  public:
    // Seconds on a monotonic clock; injectable so that pacing can be tested without waiting.
    using Clock = std::function<double()>;
    // published: called on the simulation thread after each publish (e.g. notify the frame
    // thread's condition variable); it must not block. The time scale starts at the scene's
    // render.time_scale. Publishes the first snapshot at once.
    explicit SimulationHost(Session& session, std::function<void()> published = {},
                            Clock clock = {});
    ~SimulationHost(); // stop()
    SimulationHost(const SimulationHost&) = delete;
    SimulationHost& operator=(const SimulationHost&) = delete;

    // The thread (at nice +5, so that drawing and input stay smooth). stop() joins it within
    // a chunk; the Session is then the caller's again, and the commands not applied yet are
    // dropped (their futures throw std::future_error, broken_promise). A NumericalFailure
    // pauses the session and stops the stepping (Session::failure(), the snapshot's failure)
    // until a reset or a restart key. The run goes on past the scene's end time.
    void start();
    void stop();

    // All thread-safe; applied in order at the next chunk boundary, each followed by a publish.
    void pause();
    void resume();
    void step(long long count); // exactly count steps, running or paused; later commands wait
    void reset();               // Session::reset(): t = 0, paused, the grab released
    void set_time_scale(double scale);
    // Session::set(key, value): "" when applied, else the InputError's text (nothing changed).
    // A render.time_scale set also sets the pacing's scale.
    std::future<std::string> set(std::string key, std::string value);
    // Runs fn with the Session on the simulation thread (outputs, VTK, get); an exception
    // from fn reaches the future.
    std::future<void> call(std::function<void(Session&)> fn);
    // The grab: a new pointer spring (Session::set_pointer_spring; one that does not fit the
    // model or a [solid] scene is ignored), a new target for the one held, its end.
    void grab(PointerSpring spring);
    void move_grab(std::array<double, 3> target);
    void set_grab_stiffness(double factor); // the held spring's factor
    void release_grab();
    // The frame thread wants a fresh snapshot: published at the next chunk boundary.
    void request_snapshot();
    std::shared_ptr<const DisplaySnapshot> latest() const;

    // Recording: frame k of the movie is the first state at or after t0 + k time_scale / fps
    // (t0 the time recording starts, frame 0 that state; app/frame_schedule.hpp). The thread
    // stops at each and queues that snapshot (at most 4 waiting: it waits while the queue is
    // full, so the movie throttles the simulation). A paused run adds no frames.
    void start_recording(double fps, double time_scale);
    void stop_recording(); // the frames already queued stay for next_movie_frame()
    std::shared_ptr<const DisplaySnapshot> next_movie_frame(); // nullptr when none is queued

  private:
    struct Command {
        std::function<void()> apply; // empty for a step command
        long long steps = 0;         // a step command: steps to make before the next command
        bool publishes = false;      // apply publishes before its future is ready (set, call)
    };
    struct SpeedSample {
        double wall, time;
    };
    void push(Command command);
    void loop();
    // Applies queued commands in order until a step command or the queue's end; true when one
    // that does not publish itself was applied.
    bool apply_commands(std::unique_lock<std::mutex>& lock);
    // One chunk of steps (a step command's, or the pacing's while running); false when none
    // was due, with wait set to the wall seconds until the next one (< 0: until woken).
    bool step_chunk(double& wait);
    long long chunk_steps() const;
    void step_session(long long count);
    void resync();
    void update_speed(double now);
    // The step of the next movie frame; queue_movie_frames() queues every frame due at the
    // current step, false when the queue is full.
    long long next_movie_step() const;
    bool queue_movie_frames();
    void restart_movie_schedule(); // frames on from the current time (a reset went back)
    std::optional<PointerSpring> held_spring() const;
    std::shared_ptr<const DisplaySnapshot> publish();

    Session& session_;
    std::function<void()> published_;
    Clock clock_;

    mutable std::mutex mutex_;
    std::condition_variable wake_; // commands, stop, a snapshot wanted, room in the movie queue
    // Guarded by mutex_:
    std::deque<Command> commands_;
    bool stopping_ = false;
    bool snapshot_wanted_ = false;
    std::shared_ptr<const DisplaySnapshot> latest_;
    std::deque<std::shared_ptr<const DisplaySnapshot>> movie_;
    std::thread thread_;

    // The simulation thread's (the constructor's before start()):
    long long pending_steps_ = 0;
    double time_scale_ = 1.0;
    // Pacing: the time is to follow sync_time_ + time_scale_ (now - sync_wall_).
    double sync_wall_ = 0.0, sync_time_ = 0.0;
    double seconds_per_step_ = -1.0; // measured on the clock; < 0: not yet
    std::deque<SpeedSample> speed_samples_;
    double achieved_speed_ = 0.0;
    double last_publish_ = 0.0;
    std::uint64_t sequence_ = 0;
    std::uint64_t model_revision_ = 0;
    std::shared_ptr<const Model> model_;
    std::shared_ptr<const SolidModel> solid_model_;
    bool recording_ = false;
    double movie_start_ = 0.0, movie_interval_ = 0.0;
    long long movie_frames_ = 0; // queued since start_recording()
    long long movie_base_ = 0;   // frames queued before the schedule restarted at movie_start_
};

} // namespace hmps::serve
