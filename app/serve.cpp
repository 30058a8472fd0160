#include "serve.hpp"

#include "controls_panel.hpp"
#include "encoder_thread.hpp"
#include "errors.hpp"
#include "input_router.hpp"
#include "interrupt.hpp"
#include "keywords.hpp"
#include "movie_encoder.hpp"
#include "number_format.hpp"
#include "output.hpp"
#include "serve_keys.hpp"
#include "serve_messages.hpp"
#include "serve_protocol.hpp"
#include "serve_security.hpp"
#include "session.hpp"
#include "simulation_host.hpp"
#include "web_assets.hpp"
#include "web_server.hpp"

#include "render/camera_control.hpp"
#include "render/camera_math.hpp"
#include "render/imgui_input.hpp"
#include "render/jpeg.hpp"
#include "render/picking.hpp"
#include "render/renderer.hpp"

#include <imgui.h>
#include <omp.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>

namespace hmps {
namespace fs = std::filesystem;

namespace serve {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
}

// A still, higher-quality frame follows this long a quiet (nothing moved, no input).
constexpr double still_after_s = 0.3;
// Status messages between state changes.
constexpr double status_interval_s = 0.2;
// Latency samples kept for the status's median and 95th percentile.
constexpr std::size_t latency_window = 240;
constexpr int still_quality = 90;

struct Inbound {
    int client = 0;
    ClientMessage message;
};

// A `set` or an output command running on the simulation thread, answered when it is done.
struct PendingCall {
    int client = 0;
    std::future<void> done;
    std::function<void()> answer; // on the frame thread, once done
};

void check_frame_size(const Session& session);

// Checked before the directory is made: a scene that cannot be served leaves nothing behind.
fs::path output_directory_of(const CommandOptions& options, const Session& session) {
    if (session.solid())
        throw InputError(session.scene().file +
                         ": a [solid] scene cannot be served yet; allowed: [shell] scenes "
                         "(draw a solid with hmps record or snapshot)");
    check_frame_size(session);
    const fs::path directory = options.out.value_or("out/" + session.scene().name);
    prepare_output_directory(directory);
    return directory;
}

void check_frame_size(const Session& session) {
    const RenderSettings& render = session.scene().render;
    const std::string allowed = "an even width and height, at most 1920x1080";
    if (render.width > 1920 || render.height > 1080 || render.width % 2 || render.height % 2)
        throw InputError("--size: " + std::to_string(render.width) + "x" +
                         std::to_string(render.height) + " cannot be served; allowed: " + allowed);
}

std::string kind_of(const fs::path& name) {
    const std::string extension = name.extension().string();
    if (extension == ".mp4") return "movie";
    if (extension == ".csv") return "timeseries";
    if (extension == ".json") return "summary";
    if (extension == ".jsonl") return "changes";
    return "vtk";
}

} // namespace

struct LiveServer::Impl {
    explicit Impl(const CommandOptions& options);

    // The frame loop and what it calls, all on the frame thread.
    int serve();
    void handle(const Inbound& inbound);
    void handle_command(int client, const Command& command);
    void handle_set(int client, const std::string& key, const std::string& value);
    void route_input(const InputBatch& batch);
    void apply_panel_actions();
    void start_recording(int client);
    void stop_recording();
    void draw_movie_frames();
    bool draw_live_frame(bool still);
    void send_status();
    void add_output(const std::string& name);
    void answer_finished_calls();
    void wake();
    StatusFacts status_facts();
    void draw_grab(const DisplaySnapshot& snapshot) const;
    PanelState panel_state() const;

    CommandOptions options;
    Session session;
    fs::path out;
    std::string token;
    int width, height;
    double fps_cap;
    std::vector<ParameterInfo> parameters; // the panel's sliders, values kept current here
    std::vector<std::string> probe_names;
    RenderSettings render;       // the frame thread's copy (display keys arrive by set)
    render::Camera scene_camera; // "reset view" goes back to it
    render::Camera camera;

    // Before the host: its constructor publishes the first snapshot, which wakes the frame
    // thread through them.
    std::mutex mutex;
    std::condition_variable wake_up;
    std::deque<Inbound> inbox;
    bool woken = false;
    std::atomic<bool> stopping{false};

    SimulationHost host;
    std::unique_ptr<WebServer> server;

    // Frame thread only.
    std::unique_ptr<render::OffscreenContext> context;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<render::Renderer> movie_renderer; // its own colour range and ImGui
    render::ImguiInput imgui_input;
    InputRouter router;
    render::DrawnView shown_view; // of the frame last sent: picking and the router use it
    std::shared_ptr<const DisplaySnapshot> shown_snapshot;
    std::vector<PanelAction> actions;
    std::map<std::string, render::WindowRect> widgets;
    bool imgui_wants_keyboard = false;
    std::optional<render::Pick> grab;
    double grab_stiffness = 1.0; // the panel's factor on the default spring
    std::vector<PendingCall> calls;

    unsigned frame_number = 0;
    std::uint64_t drawn_sequence = 0;
    std::uint32_t input_seq = 0;
    std::deque<std::pair<std::uint32_t, Clock::time_point>> input_arrivals;
    std::deque<double> latencies_ms;
    bool view_changed = true; // camera, render settings or panel: draw even without a snapshot
    bool still_sent = false;
    bool status_due = true;
    Clock::time_point last_change = Clock::now(), last_frame{}, last_status{};
    double draw_ms = 0.0, encode_ms = 0.0;
    std::deque<Clock::time_point> sent_times; // for frames/s over the last second

    // Recording from the page.
    std::unique_ptr<MovieEncoder> movie;
    std::unique_ptr<EncoderThread> movie_thread;
    std::string movie_name;
    int recordings = 0;
    long long movie_frames = 0;
    std::vector<OutputInfo> outputs;
};

LiveServer::Impl::Impl(const CommandOptions& options)
    : options(options), session(options.scene, options.overrides, options.until),
      out(output_directory_of(options, session)), token(make_token()),
      width(session.scene().render.width), height(session.scene().render.height),
      fps_cap(options.fps_cap > 0.0 ? options.fps_cap : (width * height <= 640 * 360 ? 60 : 30)),
      parameters(panel_parameters(session)), render(session.scene().render),
      scene_camera(render.camera), camera(render.camera), host(session, [this] { wake(); }) {
    for (const Probe& probe : session.run().probes())
        probe_names.push_back(probe.name);
    WebServerConfig config;
    config.bind = options.bind;
    config.port = options.port;
    config.token = token;
    config.frame_width = width;
    config.frame_height = height;
    config.test_hooks = options.test_hooks;
    config.assets = {web_page(), web_script(), web_style()};
    WebServerHandler handler;
    const HelloFacts facts{.role = "controller",
                           .scene = session.scene().name,
                           .masters = session.run().model().masters,
                           .dt = session.settings().dt,
                           .end_time = session.end_time(),
                           .width = width,
                           .height = height,
                           .max_in_flight = 2,
                           .parameters = parameters};
    handler.hello = [facts](int, bool controller) {
        HelloFacts hello = facts;
        hello.role = controller ? "controller" : "viewer";
        return hello_message(hello);
    };
    handler.message = [this](int client, ClientMessage message) {
        {
            std::lock_guard lock(mutex);
            inbox.push_back({client, std::move(message)});
        }
        wake_up.notify_one();
    };
    handler.closed = [this](int client) {
        {
            std::lock_guard lock(mutex);
            inbox.push_back({client, Command{"client_closed", 0}});
        }
        wake_up.notify_one();
    };
    handler.ready = [this] { wake(); };
    server = std::make_unique<WebServer>(config, handler);
}

void LiveServer::Impl::wake() {
    {
        std::lock_guard lock(mutex);
        woken = true;
    }
    wake_up.notify_one();
}

PanelState LiveServer::Impl::panel_state() const {
    PanelState state;
    const DisplaySnapshot* snapshot = shown_snapshot.get();
    state.running = snapshot && snapshot->running;
    state.failure = snapshot && !snapshot->failure.empty();
    state.static_scene = session.scene().static_solve;
    state.time = snapshot ? snapshot->state.time : 0.0;
    state.end_time = session.end_time();
    state.time_scale = render.time_scale;
    state.achieved_speed = snapshot ? snapshot->achieved_speed : 0.0;
    state.grab_stiffness = grab_stiffness;
    state.recording = movie != nullptr;
    state.recorded_frames = movie_frames;
    state.recorded_seconds = static_cast<double>(movie_frames) / render.fps;
    for (const ParameterInfo& info : parameters)
        state.parameters.push_back({info.key, info.label, info.unit, info.min, info.max, info.value,
                                    info.logarithmic, info.effect == "restart", info.value_format});
    const KeySpec& field = key_spec(scene_key_table(), "render.field");
    for (std::string_view choice : field.choices)
        state.fields.emplace_back(choice);
    state.field = std::string(keyword_of(field_keywords, render.draw.colour_field).name);
    state.automatic_range = render.draw.automatic_range;
    state.range_min = render.draw.range_min;
    state.range_max = render.draw.range_max;
    state.displacement_scale = render.draw.displacement_scale;
    state.directors = render.draw.directors;
    return state;
}

void LiveServer::Impl::add_output(const std::string& name) {
    std::error_code error;
    const auto bytes = fs::file_size(out / name, error);
    if (error) return;
    const auto known = std::find_if(outputs.begin(), outputs.end(),
                                    [&](const OutputInfo& file) { return file.name == name; });
    if (known != outputs.end())
        known->bytes = bytes;
    else
        outputs.push_back({name, kind_of(name), bytes});
    std::vector<Download> downloads;
    for (const OutputInfo& file : outputs)
        downloads.push_back({file.name, out / file.name, file.kind});
    server->set_downloads(downloads);
    server->broadcast_text(outputs_message(outputs), false);
}

void LiveServer::Impl::handle_set(int client, const std::string& key, const std::string& value) {
    auto result = std::make_shared<std::string>();
    auto settings = std::make_shared<RenderSettings>();
    calls.push_back({client, host.call([result, settings, key, value](Session& live) {
                         *result = refusal(live, key);
                         if (!result->empty()) return;
                         try {
                             live.set(key, value);
                         } catch (const InputError& error) {
                             *result = error.what();
                         }
                         *settings = live.scene().render;
                     }),
                     [this, client, result, settings, key, value] {
                         if (!result->empty()) {
                             server->send_text(client, error_text(*result));
                             return;
                         }
                         const bool camera_key = key.starts_with("camera.");
                         render = *settings;
                         if (key == "render.time_scale") host.set_time_scale(render.time_scale);
                         if (camera_key) scene_camera = camera = settings->camera;
                         for (ParameterInfo& info : parameters)
                             if (info.key == key) info.value = slider_value(info, value);
                         view_changed = status_due = true;
                     }});
}

void LiveServer::Impl::start_recording(int client) {
    if (movie) {
        server->send_text(client, error_text("record_start: a recording is running; allowed: "
                                             "record_stop first"));
        return;
    }
    char name[32];
    std::snprintf(name, sizeof name, "recording-%03d.mp4", ++recordings);
    try {
        movie = std::make_unique<MovieEncoder>(out / name, width, height, render.fps);
    } catch (const InputError& error) {
        server->send_text(client, error_text(error.what()));
        return;
    }
    movie_name = name;
    movie_frames = 0;
    movie_thread = std::make_unique<EncoderThread>(4);
    if (!movie_renderer)
        movie_renderer = std::make_unique<render::Renderer>(*context, width, height);
    host.start_recording(render.fps, render.time_scale);
    status_due = true;
}

void LiveServer::Impl::draw_movie_frames() {
    if (!movie) return;
    while (const std::shared_ptr<const DisplaySnapshot> frame = host.next_movie_frame()) {
        auto image = std::make_shared<render::Image>();
        movie_renderer->draw(*frame->model, frame->state, render.draw, camera, &frame->info,
                             *image);
        MovieEncoder* encoder = movie.get();
        movie_thread->submit([encoder, image] { encoder->write(*image); });
        ++movie_frames;
    }
}

void LiveServer::Impl::stop_recording() {
    if (!movie) return;
    host.stop_recording();
    std::string failure;
    try {
        draw_movie_frames();
        movie_thread->finish();
        movie->finish();
    } catch (const InputError& error) {
        failure = error.what();
    }
    movie_thread.reset();
    movie.reset();
    status_due = true;
    if (!failure.empty()) {
        server->broadcast_text(error_text("recording: " + failure), false);
        return;
    }
    add_output(movie_name);
    server->broadcast_text(recorded_message(movie_name), false);
}

void LiveServer::Impl::handle_command(int client, const Command& command) {
    const std::string& name = command.name;
    if (name == "client_closed") {
        for (const render::InputEvent& event : router.release_all().to_imgui)
            imgui_input.push(event);
        if (grab) host.release_grab(), grab.reset();
    } else if (name == "pause") {
        host.pause();
    } else if (name == "resume") {
        host.resume();
    } else if (name == "step") {
        host.step(command.count);
    } else if (name == "reset") {
        host.reset();
        grab.reset();
    } else if (name == "reset_view") {
        camera = scene_camera;
    } else if (name == "record_start") {
        start_recording(client);
    } else if (name == "record_stop") {
        stop_recording();
    } else if (name == "save_outputs") {
        const fs::path directory = out;
        auto failure = std::make_shared<std::string>();
        calls.push_back(
            {client, host.call([directory, failure](Session& live) {
                 try {
                     live.write_run_outputs(directory);
                 } catch (const InputError& error) {
                     *failure = error.what();
                 }
             }),
             [this, client, failure] {
                 if (!failure->empty()) {
                     server->send_text(client, error_text(*failure));
                     return;
                 }
                 for (const char* file : {"timeseries.csv", "summary.json", "changes.jsonl"})
                     add_output(file);
             }});
    } else if (name == "save_vtk") {
        const fs::path directory = out;
        auto written = std::make_shared<std::string>();
        auto failure = std::make_shared<std::string>();
        calls.push_back({client, host.call([directory, written, failure](Session& live) {
                             char step[32];
                             std::snprintf(step, sizeof step, "-%08lld", live.steps());
                             const std::string file =
                                 live.scene().name + step + live.vtk_extension();
                             try {
                                 write_files(directory, {{file, live.vtk_text()}});
                                 *written = file;
                             } catch (const InputError& error) {
                                 *failure = error.what();
                             }
                         }),
                         [this, client, written, failure] {
                             if (!failure->empty())
                                 server->send_text(client, error_text(*failure));
                             else
                                 add_output(*written);
                         }});
    }
    view_changed = status_due = true;
}

void LiveServer::Impl::route_input(const InputBatch& batch) {
    input_seq = batch.seq;
    input_arrivals.emplace_back(batch.seq, Clock::now());
    if (input_arrivals.size() > latency_window) input_arrivals.pop_front();
    const RouterOutput routed = router.route(batch.events, shown_view, camera, imgui_wants_keyboard,
                                             seconds_between(Clock::time_point{}, Clock::now()));
    for (const render::InputEvent& event : routed.to_imgui)
        imgui_input.push(event);
    const DisplaySnapshot* snapshot = shown_snapshot.get();
    const double scale = render.draw.displacement_scale;
    bool missed = false; // the press ray missed the shell: the gesture owns nothing
    if (routed.grab_press && snapshot) {
        grab = render::pick_surface(*snapshot->model, snapshot->state, scale, *routed.grab_press);
        if (grab) {
            PointerSpring spring;
            spring.masters = grab->masters;
            spring.weights = grab->weights;
            spring.target = attachment_point(snapshot->state, spring);
            spring.stiffness = grab_stiffness;
            host.grab(spring);
        } else {
            router.grab_failed();
            missed = true;
        }
    }
    if (routed.grab_move && grab && snapshot && !missed) {
        const glm::dvec3 reference =
            render::attachment_point(snapshot->model->reference_position, *grab);
        const glm::dvec3 target =
            render::grab_target(shown_view, *routed.grab_move, grab->drawn_point, reference);
        host.move_grab({target.x, target.y, target.z});
    }
    if (routed.grab_release && grab) {
        host.release_grab();
        grab.reset();
    }
    if (routed.centre_on && snapshot)
        if (const auto hit =
                render::pick_surface(*snapshot->model, snapshot->state, scale, *routed.centre_on))
            render::centre_on(camera, shown_view, hit->drawn_point);
    for (const int shortcut : routed.keyboard_shortcuts) {
        switch (shortcut) {
        case shortcut_pause_resume:
            if (snapshot && snapshot->running)
                host.pause();
            else
                host.resume();
            break;
        case shortcut_step:
            host.step(1);
            break;
        case shortcut_reset:
            host.reset();
            grab.reset();
            break;
        case shortcut_frame_all:
            camera = scene_camera;
            break;
        default:
            break;
        }
    }
    view_changed = true;
    last_change = Clock::now();
    still_sent = false;
}

void LiveServer::Impl::handle(const Inbound& inbound) {
    std::visit(
        [&](const auto& message) {
            using T = std::decay_t<decltype(message)>;
            if constexpr (std::is_same_v<T, InputBatch>)
                route_input(message);
            else if constexpr (std::is_same_v<T, Command>)
                handle_command(inbound.client, message);
            else if constexpr (std::is_same_v<T, SetParameter>)
                handle_set(inbound.client, message.key, message.value);
        },
        inbound.message);
}

void LiveServer::Impl::apply_panel_actions() {
    using Kind = PanelAction::Kind;
    std::vector<PanelAction> done;
    done.swap(actions);
    // The panel is the controller's: its errors go there.
    const int controller = server->controller();
    for (const PanelAction& action : done) {
        switch (action.kind) {
        case Kind::pause:
            handle_command(controller, {"pause", 1});
            break;
        case Kind::resume:
            handle_command(controller, {"resume", 1});
            break;
        case Kind::step:
            handle_command(controller, {"step", action.count});
            break;
        case Kind::reset:
            handle_command(controller, {"reset", 1});
            break;
        case Kind::record_start:
            start_recording(controller);
            break;
        case Kind::record_stop:
            stop_recording();
            break;
        case Kind::save_outputs:
            handle_command(controller, {"save_outputs", 1});
            break;
        case Kind::save_vtk:
            handle_command(controller, {"save_vtk", 1});
            break;
        case Kind::reset_view:
            camera = scene_camera;
            break;
        case Kind::grab_stiffness:
            grab_stiffness = std::strtod(action.value.c_str(), nullptr);
            host.set_grab_stiffness(grab_stiffness);
            break;
        case Kind::set:
            handle_set(controller, action.key, action.value);
            break;
        }
        view_changed = status_due = true;
    }
}

void LiveServer::Impl::answer_finished_calls() {
    for (auto call = calls.begin(); call != calls.end();) {
        if (call->done.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
            ++call;
            continue;
        }
        call->done.get();
        call->answer();
        call = calls.erase(call);
    }
}

bool LiveServer::Impl::draw_live_frame(bool still) {
    const std::shared_ptr<const DisplaySnapshot> snapshot = host.latest();
    if (!snapshot) return false;
    render::DrawOptions draw = render.draw;
    if (!still) draw.samples = 1;
    render::InteractiveFrame interactive;
    interactive.feed_input = [this] { imgui_input.feed(ImGui::GetIO()); };
    interactive.controls = [this, snapshot] {
        draw_grab(*snapshot);
        const float left =
            draw_controls(panel_state(), actions, options.test_hooks ? &widgets : nullptr);
        imgui_wants_keyboard = ImGui::GetIO().WantCaptureKeyboard;
        return left;
    };
    const Clock::time_point start = Clock::now();
    render::Image image;
    renderer->draw(*snapshot->model, snapshot->state, draw, camera, &snapshot->info, image,
                   &interactive);
    const Clock::time_point drawn = Clock::now();
    const std::string jpeg =
        render::encode_jpeg(image, still ? still_quality : options.quality,
                            still ? render::Chroma::full_444 : render::Chroma::subsampled_420);
    const Clock::time_point encoded = Clock::now();
    draw_ms = 1e3 * seconds_between(start, drawn);
    encode_ms = 1e3 * seconds_between(drawn, encoded);

    FrameHeader header;
    header.frame = ++frame_number;
    header.width = static_cast<std::uint16_t>(image.width);
    header.height = static_cast<std::uint16_t>(image.height);
    header.input_seq = input_seq;
    header.flags = (still ? frame_still : 0u) | (movie ? frame_recording : 0u) |
                   (snapshot->running ? 0u : frame_paused) |
                   (snapshot->failure.empty() ? 0u : frame_failure);
    header.time = snapshot->state.time;
    server->publish_frame(std::make_shared<const std::string>(encode_frame(header, jpeg)),
                          header.frame);

    const Clock::time_point sent = Clock::now();
    while (!input_arrivals.empty() && input_arrivals.front().first <= input_seq) {
        latencies_ms.push_back(1e3 * seconds_between(input_arrivals.front().second, sent));
        input_arrivals.pop_front();
        if (latencies_ms.size() > latency_window) latencies_ms.pop_front();
    }
    sent_times.push_back(sent);
    while (!sent_times.empty() && seconds_between(sent_times.front(), sent) > 1.0)
        sent_times.pop_front();
    shown_view = renderer->last_view();
    shown_snapshot = snapshot;
    drawn_sequence = snapshot->sequence;
    last_frame = sent;
    view_changed = false;
    still_sent = still;
    apply_panel_actions();
    return true;
}

// The grab as MuJoCo draws its perturbation: the attachment point and a line to the target,
// in the view of the frame on screen (this frame's view is set only once it is drawn).
void LiveServer::Impl::draw_grab(const DisplaySnapshot& snapshot) const {
    if (!snapshot.grab || shown_view.width == 0) return;
    const double s = render.draw.displacement_scale;
    const auto drawn = [&](const std::array<double, 3>& point) {
        // Drawn coordinates of a true point near the attachment: X_a + s (x - X_a).
        const glm::dvec3 reference =
            grab ? render::attachment_point(snapshot.model->reference_position, *grab)
                 : glm::dvec3(point[0], point[1], point[2]);
        const glm::dvec3 p{point[0], point[1], point[2]};
        return render::to_pixel(shown_view.transform, reference + s * (p - reference), width,
                                height);
    };
    const glm::dvec2 from = drawn(snapshot.grab->point), to = drawn(snapshot.grab->target);
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const ImU32 colour = IM_COL32(204, 26, 204, 255); // the probe marker's magenta
    const float thickness = std::max(2.0f, static_cast<float>(height) / 360.0f);
    list->AddLine(ImVec2(static_cast<float>(from.x), static_cast<float>(from.y)),
                  ImVec2(static_cast<float>(to.x), static_cast<float>(to.y)), colour, thickness);
    list->AddCircleFilled(ImVec2(static_cast<float>(from.x), static_cast<float>(from.y)),
                          2.5f * thickness, colour);
    list->AddCircle(ImVec2(static_cast<float>(to.x), static_cast<float>(to.y)), 3.0f * thickness,
                    colour, 0, thickness);
}

StatusFacts LiveServer::Impl::status_facts() {
    StatusFacts facts;
    facts.frame = frame_number;
    if (const DisplaySnapshot* snapshot = shown_snapshot.get()) {
        facts.time = snapshot->state.time;
        facts.step = snapshot->state.step;
        facts.running = snapshot->running;
        facts.achieved_speed = snapshot->achieved_speed;
        facts.energy_error = snapshot->info.energy_error;
        facts.failure = snapshot->failure;
        if (!snapshot->info.probe_masters.empty()) {
            const int master = snapshot->info.probe_masters.front();
            facts.probe_name = probe_names.empty() ? "" : probe_names.front();
            facts.probe_uz = snapshot->state.position[3 * master + 2] -
                             snapshot->model->reference_position[3 * master + 2];
            if (options.test_hooks) {
                const double s = render.draw.displacement_scale;
                glm::dvec3 drawn;
                for (int c = 0; c < 3; ++c) {
                    const double X = snapshot->model->reference_position[3 * master + c];
                    drawn[c] = X + s * (snapshot->state.position[3 * master + c] - X);
                }
                const glm::dvec2 pixel =
                    render::to_pixel(shown_view.transform, drawn, width, height);
                facts.probe_pixel = std::pair{pixel.x, pixel.y};
            }
        }
    }
    facts.speed = render.time_scale;
    facts.recording = movie != nullptr;
    facts.recorded_frames = movie_frames;
    facts.recorded_seconds = static_cast<double>(movie_frames) / render.fps;
    facts.grab = grab.has_value();
    if (grab) facts.grab_masters.assign(grab->masters.begin(), grab->masters.end());
    facts.azimuth = camera.azimuth;
    facts.elevation = camera.elevation;
    facts.distance = camera.distance;
    for (const ParameterInfo& info : parameters)
        facts.parameters[info.key] = info.value;
    facts.draw_ms = draw_ms;
    facts.encode_ms = encode_ms;
    facts.fps = static_cast<double>(sent_times.size());
    facts.input_latency_ms =
        percentiles(std::vector<double>(latencies_ms.begin(), latencies_ms.end()));
    if (options.test_hooks) facts.widgets = widgets;
    return facts;
}

void LiveServer::Impl::send_status() {
    server->broadcast_text(status_message(status_facts()), true);
    last_status = Clock::now();
    status_due = false;
}

int LiveServer::Impl::serve() {
    context = render::make_osmesa_context();
    renderer = std::make_unique<render::Renderer>(*context, width, height);
    server->start();
    host.start();
    while (!stopping && !interrupt_requested()) {
        const Clock::time_point now = Clock::now();
        // Sleep until a message, a snapshot, a client's ack, or the next deadline: a status,
        // a frame the cap held back, or the still frame after a quiet spell.
        Clock::time_point deadline = now + std::chrono::milliseconds(100);
        const auto after = [](Clock::time_point from, double seconds) {
            return from + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(seconds));
        };
        // A snapshot the cap held back is drawn when the cap allows, not at the next publish.
        if (const auto latest = host.latest(); latest && latest->sequence != drawn_sequence)
            deadline = std::min(deadline, after(last_frame, 1.0 / fps_cap));
        if (!still_sent) deadline = std::min(deadline, after(last_change, still_after_s));
        deadline = std::max(deadline, now);
        {
            std::unique_lock lock(mutex);
            wake_up.wait_until(lock, deadline, [&] { return woken || !inbox.empty() || stopping; });
            woken = false;
        }
        std::deque<Inbound> messages;
        {
            std::lock_guard lock(mutex);
            messages.swap(inbox);
        }
        for (const Inbound& inbound : messages)
            handle(inbound);
        answer_finished_calls();
        try {
            draw_movie_frames();
        } catch (const InputError& error) {
            server->broadcast_text(error_text("recording: " + std::string(error.what())), false);
            movie_thread.reset();
            movie.reset();
        }

        const std::shared_ptr<const DisplaySnapshot> snapshot = host.latest();
        const bool progressed = snapshot && snapshot->sequence != drawn_sequence;
        if (progressed) {
            last_change = Clock::now();
            still_sent = false;
            if (snapshot->running != (shown_snapshot && shown_snapshot->running)) status_due = true;
        }
        const Clock::time_point moment = Clock::now();
        const bool interactive = view_changed || imgui_input.pending();
        const bool cap_allows = seconds_between(last_frame, moment) >= 1.0 / fps_cap;
        const bool quiet = seconds_between(last_change, moment) >= still_after_s;
        if (server->client_ready()) {
            if (interactive || (progressed && cap_allows))
                draw_live_frame(false);
            else if (quiet && !still_sent)
                draw_live_frame(true);
        }
        if (status_due || seconds_between(last_status, Clock::now()) >= status_interval_s)
            send_status();
    }
    stop_recording();
    host.stop();
    server->stop();
    session.write_run_outputs(out);
    return session.failure().empty() ? exit_ok : exit_numerical_failure;
}

LiveServer::LiveServer(const CommandOptions& options) : impl_(std::make_unique<Impl>(options)) {}
LiveServer::~LiveServer() = default;

int LiveServer::port() const {
    return impl_->server->port();
}
const std::string& LiveServer::token() const {
    return impl_->token;
}
std::string LiveServer::url() const {
    const std::string host = impl_->options.bind == "0.0.0.0" ? "127.0.0.1" : impl_->options.bind;
    return "http://" + host + ":" + std::to_string(port()) + "/?token=" + token();
}
const std::string& LiveServer::scene_name() const {
    return impl_->session.scene().name;
}
std::string LiveServer::output_directory() const {
    return impl_->out.string();
}
int LiveServer::serve() {
    return impl_->serve();
}
void LiveServer::stop() {
    impl_->stopping = true;
    impl_->wake();
}

} // namespace serve

int execute_serve(const CommandOptions& options, const Console& console) {
    omp_set_num_threads(options.threads.value_or(1));
    serve::LiveServer server(options);
    console.out << "hmps serve: " << server.scene_name() << " at " << server.url()
                << " (Ctrl-C to stop)" << std::endl;
    const int code = server.serve();
    if (!options.quiet) console.out << "  outputs in " << server.output_directory() << "\n";
    return code;
}

} // namespace hmps
