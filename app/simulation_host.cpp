#include "simulation_host.hpp"

#include "errors.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hmps::serve {

namespace {

constexpr double chunk_seconds = 0.005;         // wall time of one chunk of steps at most
constexpr double resync_behind = 0.1;           // wall s behind the pacing: re-sync, no catching up
constexpr double publish_interval = 1.0 / 60.0; // wall s between publishes while stepping
constexpr double speed_window = 1.0;            // wall s over which the achieved speed is measured
constexpr double longest_wait = 0.01;           // wall s: the pacing looks at the clock again
constexpr std::size_t movie_queue = 4;          // as EncoderThread's queue
constexpr long long most_chunk_steps = 1 << 20; // when a step costs nothing on the clock

double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

} // namespace

SimulationHost::SimulationHost(Session& session, std::function<void()> published, Clock clock)
    : session_(session), published_(std::move(published)),
      clock_(clock ? std::move(clock) : Clock(steady_seconds)) {
    time_scale_ = session_.scene().render.time_scale;
    resync();
    publish();
}

SimulationHost::~SimulationHost() {
    stop();
}

void SimulationHost::start() {
    std::lock_guard lock(mutex_);
    if (thread_.joinable()) return;
    stopping_ = false;
    thread_ = std::thread([this] { loop(); });
}

void SimulationHost::stop() {
    {
        std::lock_guard lock(mutex_);
        if (!thread_.joinable()) return;
        stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
    // Commands not applied are dropped: their futures report a broken promise, never hang.
    std::lock_guard lock(mutex_);
    commands_.clear();
}

void SimulationHost::push(Command command) {
    {
        std::lock_guard lock(mutex_);
        commands_.push_back(std::move(command));
    }
    wake_.notify_all();
}

void SimulationHost::pause() {
    push({[this] { session_.pause(); }});
}

void SimulationHost::resume() {
    push({[this] {
        session_.start();
        resync();
    }});
}

void SimulationHost::step(long long count) {
    if (count > 0) push({{}, count});
}

void SimulationHost::reset() {
    push({[this] {
        session_.reset();
        restart_movie_schedule();
    }});
}

void SimulationHost::set_time_scale(double scale) {
    if (!(scale > 0.0) || !std::isfinite(scale)) return;
    push({[this, scale] {
        time_scale_ = scale;
        resync();
    }});
}

std::future<std::string> SimulationHost::set(std::string key, std::string value) {
    auto task = std::make_shared<std::packaged_task<std::string()>>(
        [this, key = std::move(key), value = std::move(value)]() -> std::string {
            const double scale = session_.scene().render.time_scale;
            const double before = session_.time();
            try {
                session_.set(key, value);
            } catch (const InputError& error) {
                publish();
                return error.what();
            } catch (const std::exception& error) { // e.g. a restart whose rebuild failed
                publish();
                return error.what();
            }
            if (session_.scene().render.time_scale != scale) {
                time_scale_ = session_.scene().render.time_scale;
                resync();
            }
            if (session_.time() < before) restart_movie_schedule(); // a restart key
            publish(); // before the future is ready: latest() then shows the change
            return "";
        });
    std::future<std::string> result = task->get_future();
    push({[task] { (*task)(); }, 0, true});
    return result;
}

std::future<void> SimulationHost::call(std::function<void(Session&)> fn) {
    auto task = std::make_shared<std::packaged_task<void()>>([this, fn = std::move(fn)] {
        try {
            fn(session_);
        } catch (...) {
            publish(); // what fn changed before it threw
            throw;
        }
        publish(); // before the future is ready: latest() then shows what fn did
    });
    std::future<void> result = task->get_future();
    push({[task] { (*task)(); }, 0, true});
    return result;
}

void SimulationHost::grab(PointerSpring spring) {
    push({[this, spring] {
        if (session_.solid()) return;
        try {
            session_.set_pointer_spring(spring);
        } catch (const std::invalid_argument&) { // a stale pick: the model changed under it
        }
    }});
}

void SimulationHost::move_grab(std::array<double, 3> target) {
    push({[this, target] {
        if (std::optional<PointerSpring> spring = held_spring()) {
            spring->target = target;
            if (std::isfinite(target[0]) && std::isfinite(target[1]) && std::isfinite(target[2]))
                session_.set_pointer_spring(spring);
        }
    }});
}

void SimulationHost::set_grab_stiffness(double factor) {
    if (!(factor > 0.0) || !std::isfinite(factor)) return;
    push({[this, factor] {
        if (std::optional<PointerSpring> spring = held_spring()) {
            spring->stiffness = factor;
            session_.set_pointer_spring(spring);
        }
    }});
}

void SimulationHost::release_grab() {
    push({[this] {
        if (held_spring()) session_.set_pointer_spring(std::nullopt);
    }});
}

std::optional<PointerSpring> SimulationHost::held_spring() const {
    if (session_.solid()) return std::nullopt;
    const std::optional<HeldPointerSpring>& held = session_.run().pointer_spring();
    if (!held) return std::nullopt;
    return held->spring;
}

void SimulationHost::request_snapshot() {
    {
        std::lock_guard lock(mutex_);
        snapshot_wanted_ = true;
    }
    wake_.notify_all();
}

std::shared_ptr<const DisplaySnapshot> SimulationHost::latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
}

void SimulationHost::start_recording(double fps, double time_scale) {
    if (!(fps > 0.0) || !(time_scale > 0.0) || !std::isfinite(time_scale / fps)) return;
    push({[this, interval = time_scale / fps] {
        recording_ = true;
        movie_interval_ = interval;
        movie_frames_ = 0;
        restart_movie_schedule();
    }});
}

void SimulationHost::stop_recording() {
    push({[this] { recording_ = false; }});
}

std::shared_ptr<const DisplaySnapshot> SimulationHost::next_movie_frame() {
    std::shared_ptr<const DisplaySnapshot> frame;
    {
        std::lock_guard lock(mutex_);
        if (movie_.empty()) return nullptr;
        frame = std::move(movie_.front());
        movie_.pop_front();
    }
    wake_.notify_all(); // room for the next frame
    return frame;
}

void SimulationHost::restart_movie_schedule() {
    movie_start_ = session_.time();
    movie_base_ = movie_frames_;
}

void SimulationHost::loop() {
    // Best effort: without the right to lower its priority the thread runs at the default.
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 5);
    std::unique_lock lock(mutex_);
    while (!stopping_) {
        const bool commanded = apply_commands(lock);
        lock.unlock();
        if (commanded) publish();
        const bool movie_blocked = recording_ && !queue_movie_frames();
        double wait = -1.0; // wall s until a step is due; < 0: until woken
        const bool stepped = !movie_blocked && step_chunk(wait);
        lock.lock();
        const bool wanted = snapshot_wanted_;
        if (wanted || (stepped && clock_() - last_publish_ >= publish_interval)) {
            lock.unlock();
            publish();
            lock.lock();
        }
        if (stepped || stopping_ || snapshot_wanted_) continue;
        if (!commands_.empty() && pending_steps_ == 0) continue;
        if (movie_blocked && movie_.size() < movie_queue) continue; // a frame was taken since
        if (movie_blocked || wait < 0.0)
            wake_.wait(lock);
        else
            wake_.wait_for(lock, std::chrono::duration<double>(std::min(wait, longest_wait)));
    }
}

bool SimulationHost::apply_commands(std::unique_lock<std::mutex>& lock) {
    bool applied = false;
    while (pending_steps_ == 0 && !commands_.empty() && !stopping_) {
        Command command = std::move(commands_.front());
        commands_.pop_front();
        lock.unlock();
        if (command.apply) command.apply();
        pending_steps_ = command.steps;
        applied = applied || !command.publishes;
        lock.lock();
    }
    return applied;
}

long long SimulationHost::chunk_steps() const {
    if (seconds_per_step_ < 0.0) return 1; // not measured yet
    if (seconds_per_step_ == 0.0) return most_chunk_steps;
    return std::clamp(static_cast<long long>(chunk_seconds / seconds_per_step_), 1LL,
                      most_chunk_steps);
}

bool SimulationHost::step_chunk(double& wait) {
    if (!session_.failure().empty()) {
        pending_steps_ = 0; // the later commands (a reset) go on
        return false;
    }
    long long count = chunk_steps();
    const double now = clock_();
    if (pending_steps_ > 0) {
        count = std::min(count, pending_steps_);
    } else if (session_.running()) {
        update_speed(now);
        const double target = sync_time_ + (now - sync_wall_) * time_scale_;
        if ((target - session_.time()) / time_scale_ > resync_behind) {
            resync(); // too slow to keep up: on from here, without catching up
            wait = 0.0;
            return false;
        } else {
            const long long due = session_.record().steps_to_reach(target) - session_.steps();
            if (due <= 0) {
                const double next = session_.time() + session_.settings().dt;
                wait = std::max(0.0, (next - target) / time_scale_);
                return false;
            }
            count = std::min(count, due);
        }
    } else {
        speed_samples_.clear();
        return false;
    }
    if (recording_) count = std::min(count, std::max(1LL, next_movie_step() - session_.steps()));
    step_session(count);
    const bool failed = !session_.failure().empty();
    bool ended = failed; // shown at once
    if (pending_steps_ > 0) {
        pending_steps_ -= count;
        if (pending_steps_ == 0 || failed) {
            pending_steps_ = 0;
            resync();     // the pacing goes on from the stepped state
            ended = true; // the end of a step command is shown before the next command
        }
    }
    if (ended) publish();
    return true;
}

void SimulationHost::step_session(long long count) {
    const double start = clock_();
    try {
        session_.step(count);
    } catch (const NumericalFailure&) {
        // Session::failure() keeps the message and the failing state until a reset.
        session_.pause();
    } catch (const Interrupted&) {
        session_.pause(); // a signal: the owner stops the host
        pending_steps_ = 0;
    }
    const double seconds = (clock_() - start) / static_cast<double>(count);
    seconds_per_step_ = seconds_per_step_ < 0.0 ? seconds : 0.5 * (seconds_per_step_ + seconds);
}

void SimulationHost::resync() {
    sync_wall_ = clock_();
    sync_time_ = session_.time();
}

void SimulationHost::update_speed(double now) {
    // A reset or a restart went back in time: the window starts again.
    if (!speed_samples_.empty() && speed_samples_.back().time > session_.time())
        speed_samples_.clear();
    speed_samples_.push_back({now, session_.time()});
    while (speed_samples_.size() > 2 && now - speed_samples_[1].wall >= speed_window)
        speed_samples_.pop_front();
    const SpeedSample& oldest = speed_samples_.front();
    achieved_speed_ =
        now > oldest.wall ? (session_.time() - oldest.time) / (now - oldest.wall) : 0.0;
}

long long SimulationHost::next_movie_step() const {
    const double time =
        movie_start_ + static_cast<double>(movie_frames_ - movie_base_) * movie_interval_;
    return session_.record().steps_to_reach(time);
}

bool SimulationHost::queue_movie_frames() {
    while (next_movie_step() <= session_.steps()) {
        {
            std::lock_guard lock(mutex_);
            if (movie_.size() >= movie_queue) return false;
        }
        ++movie_frames_; // this one included in its snapshot
        std::shared_ptr<const DisplaySnapshot> frame = publish();
        std::lock_guard lock(mutex_);
        movie_.push_back(std::move(frame));
    }
    return true;
}

std::shared_ptr<const DisplaySnapshot> SimulationHost::publish() {
    auto snapshot = std::make_shared<DisplaySnapshot>();
    if (session_.model_revision() != model_revision_ || (!model_ && !solid_model_)) {
        model_revision_ = session_.model_revision();
        model_.reset();
        solid_model_.reset();
        if (session_.solid())
            solid_model_ = std::make_shared<const SolidModel>(session_.solid_run().model());
        else
            model_ = std::make_shared<const Model>(session_.run().model());
    }
    snapshot->model = model_;
    snapshot->solid_model = solid_model_;
    if (session_.solid()) {
        snapshot->solid_state = session_.solid_run().state();
    } else {
        snapshot->state = session_.state();
        if (const std::optional<HeldPointerSpring>& held = session_.run().pointer_spring())
            snapshot->grab =
                GrabView{attachment_point(snapshot->state, held->spring), held->spring.target};
    }
    snapshot->render = session_.scene().render;
    snapshot->info = session_.frame_info();
    snapshot->running = session_.running();
    snapshot->failure = session_.failure();
    snapshot->achieved_speed = session_.running() ? achieved_speed_ : 0.0;
    snapshot->time_scale = time_scale_;
    snapshot->recording = recording_;
    snapshot->recorded_frames = movie_frames_;
    snapshot->sequence = ++sequence_;
    last_publish_ = clock_();
    {
        std::lock_guard lock(mutex_);
        latest_ = snapshot;
        snapshot_wanted_ = false;
    }
    if (published_) published_();
    return snapshot;
}

} // namespace hmps::serve
