// The Renderer's interactive frames (hmps serve): input fed once before the single ImGui pass,
// the controls drawn in their own pass after a first read-back (the movie's frame has no
// controls), the windows that take input and the view reported for picking, ImGui's real clock;
// the non-interactive draw stays as it was.
#include "test_render_support.hpp"

#include "engine/solid_model.hpp"
#include "engine/solid_step.hpp"
#include "render/camera_math.hpp"
#include "render/imgui_input.hpp"

#include <imgui.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

using namespace hmps;
using namespace hmps::render;
using test::Rgb;

namespace {

constexpr int width = 480, height = 270;

struct Scene {
    Model model = test::render_cantilever_model();
    State state = test::bent_cantilever_state(model, 0.02);
    DrawOptions options;
    FrameInfo info;
    Camera camera;
    Scene() {
        options.colour_field = Field::vertical_displacement;
        options.samples = 1;
        info.scene = "interactive";
        const double tip[3] = {10.0, 5.0, 0.0};
        int nearest = 0;
        double best = 1e300;
        for (int i = 0; i < model.masters; ++i) {
            const double d = std::hypot(model.reference_position[3 * i] - tip[0],
                                        model.reference_position[3 * i + 1] - tip[1]);
            if (d < best) best = d, nearest = i;
        }
        info.probe_masters = {nearest};
    }
};

// A controls window of fixed size at the right edge with one button.
struct TestControls {
    int clicks = 0, calls = 0;
    float delta_time = 0;
    WindowRect button{};
    float operator()() {
        ++calls;
        delta_time = ImGui::GetIO().DeltaTime;
        const float left = width - 140.0f;
        ImGui::SetNextWindowPos(ImVec2(left, 10));
        ImGui::SetNextWindowSize(ImVec2(130, height - 20));
        ImGui::Begin("test controls", nullptr,
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove |
                         ImGuiWindowFlags_NoResize);
        if (ImGui::Button("Press", ImVec2(80, 30))) ++clicks;
        button = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                  ImGui::GetItemRectMax().y};
        ImGui::End();
        return left;
    }
};

bool inside(const std::vector<WindowRect>& rectangles, int x, int y, float margin) {
    for (const WindowRect& r : rectangles)
        if (x + 0.5f >= r.x0 - margin && x + 0.5f <= r.x1 + margin && y + 0.5f >= r.y0 - margin &&
            y + 0.5f <= r.y1 + margin)
            return true;
    return false;
}

bool is_magenta(Rgb c) {
    return c.r > 150 && c.g < 90 && c.b > 150;
}

} // namespace

TEST_CASE("an interactive frame's image without controls differs only inside the input windows",
          "[render][interactive]") {
    Scene scene;
    const int samples = GENERATE(1, 4);
    scene.options.samples = samples;
    INFO("samples " << samples);
    Renderer renderer(test::shared_render_context(), width, height);
    TestControls controls;
    Image image, without;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    frame.without_controls = &without;
    for (int i = 0; i < 2; ++i) // a new window shows from its second frame
        renderer.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, image,
                      &frame);
    const DrawnView& view = renderer.last_view();
    REQUIRE(view.input_windows.size() == 1); // not the overlay: it takes no input
    const WindowRect& r = view.input_windows[0];
    CHECK(r.x0 == Approx(width - 140.0f));
    CHECK(r.y0 == Approx(10.0f));
    CHECK(r.x1 == Approx(width - 10.0f));
    CHECK(r.y1 == Approx(height - 10.0f));
    REQUIRE(without.width == width);
    REQUIRE(without.height == height);
    int differ_inside = 0, differ_outside = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Rgb a = test::pixel(image, x, y), b = test::pixel(without, x, y);
            if (a.r == b.r && a.g == b.g && a.b == b.b) continue;
            (inside(view.input_windows, x, y, 1.0f) ? differ_inside : differ_outside) += 1;
        }
    CHECK(differ_outside == 0);
    // The window's background covers most of its 130 x 250 pixels.
    CHECK(differ_inside > 130 * 250 / 2);
    // The shell and the colour bar are left of the controls.
    CHECK(view.band.right <= (width - 140.0) / width + 1e-9);
}

TEST_CASE("last_view() maps a master to where it is drawn", "[render][interactive]") {
    Scene scene;
    scene.options.colour_bar = false;
    scene.options.displacement_scale = 4; // the marker moves with the drawn shell
    Renderer renderer(test::shared_render_context(), width, height);
    TestControls controls;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    Image image;
    for (int i = 0; i < 2; ++i)
        renderer.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, image,
                      &frame);
    const DrawnView& view = renderer.last_view();
    CHECK(view.width == width);
    CHECK(view.height == height);
    CHECK(view.displacement_scale == 4);
    const int probe = scene.info.probe_masters[0];
    glm::dvec3 drawn;
    for (int k = 0; k < 3; ++k) {
        const double X = scene.model.reference_position[3 * probe + k];
        drawn[k] = X + view.displacement_scale * (scene.state.position[3 * probe + k] - X);
    }
    const glm::dvec2 expected = to_pixel(view.transform, drawn, width, height);
    double sum_x = 0, sum_y = 0;
    int count = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (is_magenta(test::pixel(image, x, y))) sum_x += x + 0.5, sum_y += y + 0.5, ++count;
    REQUIRE(count > 10);
    // The marker's centroid, within a couple of pixels (its sphere is shaded, its edge cut).
    CHECK(sum_x / count == Approx(expected.x).margin(2.5));
    CHECK(sum_y / count == Approx(expected.y).margin(2.5));
    // Left of the controls.
    CHECK(expected.x < width - 140);
}

TEST_CASE("input fed to an interactive frame clicks a controls button", "[render][interactive]") {
    Scene scene;
    Renderer renderer(test::shared_render_context(), width, height);
    TestControls controls;
    ImguiInput input;
    int feeds = 0;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    frame.feed_input = [&] {
        ++feeds;
        input.feed(ImGui::GetIO());
    };
    Image image;
    const auto draw = [&] {
        renderer.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, image,
                      &frame);
    };
    draw();
    draw();
    const double x = 0.5 * (controls.button.x0 + controls.button.x1);
    const double y = 0.5 * (controls.button.y0 + controls.button.y1);
    InputEvent press;
    press.kind = InputEvent::Kind::down;
    press.x = x, press.y = y;
    InputEvent release = press;
    release.kind = InputEvent::Kind::up;
    input.push(press);
    input.push(release);
    draw();
    CHECK(controls.clicks == 0);
    CHECK(input.pending());
    draw();
    CHECK(controls.clicks == 1);
    CHECK_FALSE(input.pending());
    // One feed and one controls pass per frame: no layout pass eats input.
    CHECK(feeds == 4);
    CHECK(controls.calls == 4);
}

TEST_CASE("an interactive frame's ImGui clock is the real time, clamped", "[render][interactive]") {
    Scene scene;
    Renderer renderer(test::shared_render_context(), width, height);
    TestControls controls;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    Image image;
    const auto draw = [&] {
        renderer.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, image,
                      &frame);
    };
    draw();
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    const auto start = std::chrono::steady_clock::now();
    draw();
    // At least the 60 ms slept; at most that plus one frame's drawing (and never above 0.25 s).
    CHECK(controls.delta_time >= 0.06f);
    CHECK(controls.delta_time <= 0.25f);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    draw();
    CHECK(controls.delta_time == 0.25f);
    draw();
    const double since =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(controls.delta_time >= 1.0f / 240.0f);
    CHECK(controls.delta_time <= since);
}

TEST_CASE("the non-interactive draw is unchanged by interactive frames", "[render][interactive]") {
    Scene scene;
    scene.options.samples = 4;
    Renderer fresh(test::shared_render_context(), width, height);
    const Image reference =
        fresh.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info);
    CHECK(fresh.last_view().input_windows.empty());

    Renderer used(test::shared_render_context(), width, height);
    TestControls controls;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    Image image;
    for (int i = 0; i < 3; ++i)
        used.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, image,
                  &frame);
    const Image after =
        used.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info);
    CHECK(after.rgb == reference.rgb);
    CHECK(used.last_view().input_windows.empty());
    // The same frame drawn through the new overload without an InteractiveFrame.
    Image same;
    used.draw(scene.model, scene.state, scene.options, scene.camera, &scene.info, same, nullptr);
    CHECK(same.rgb == reference.rgb);
}

TEST_CASE("a solid block draws interactive frames too", "[render][interactive]") {
    SolidSpec spec;
    spec.size[0] = 4.0, spec.size[1] = 2.0, spec.size[2] = 1.0;
    spec.spacing = 1.0;
    spec.material = {1.0e6, 0.4, 1000.0};
    const SolidModel model = build_solid_model(spec);
    const SolidState state = make_solid_rest_state(model);
    DrawOptions options;
    options.samples = 1;
    Renderer renderer(test::shared_render_context(), width, height);
    TestControls controls;
    Image image, without;
    InteractiveFrame frame;
    frame.controls = std::ref(controls);
    frame.without_controls = &without;
    for (int i = 0; i < 2; ++i)
        renderer.draw(model, state, options, Camera{}, nullptr, image, &frame);
    REQUIRE(renderer.last_view().input_windows.size() == 1);
    CHECK(image.rgb != without.rgb);
    CHECK(renderer.last_view().band.right <= (width - 140.0) / width + 1e-9);
}
