// Serve frame benchmark (not a test): what the frame thread of `hmps serve` spends on one frame
// of the cantilever (961 masters, bent to a 1 m tip deflection, colour field and bar, overlay
// and the controls panel), at 1280x720 and 640x360:
//   * an interactive draw (1 sample) with and without the second read-back (the movie's frame
//     without the controls), interleaved, min and median;
//   * TurboJPEG encoding of that frame and of a 4-sample still: q80 4:2:0 and q90 4:4:4, time
//     and bytes (SERVE.md §3.1 measured the same settings on `hmps snapshot` frames).
// Usage: hmps_serve_frame_benchmark [frames]
#include "app/controls_panel.hpp"
#include "engine/forces.hpp"
#include "engine/geometry.hpp"
#include "render/jpeg.hpp"
#include "render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace hmps;
using namespace hmps::render;

namespace {

using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Times {
    std::vector<double> ms;
    double min() const { return *std::min_element(ms.begin(), ms.end()); }
    double median() const {
        std::vector<double> sorted = ms;
        std::sort(sorted.begin(), sorted.end());
        return sorted[sorted.size() / 2];
    }
};

Model cantilever() {
    const ShellGeometry geometry = make_rectangle({10.0, 10.0, 1.0 / 3.0});
    ModelSettings settings;
    settings.thickness = 2.0;
    settings.material = {1.0e6, 0.4, 1000.0};
    settings.support.assign(geometry.masters(), Support::free);
    for (const int i : select_edge(geometry, Edge::x_min))
        settings.support[i] = Support::clamp;
    return build_model(geometry, settings);
}

State bent(const Model& model) {
    State state = make_rest_state(model);
    for (int i = 0; i < model.masters; ++i) {
        const double x = model.reference_position[3 * i];
        state.position[3 * i + 2] += 0.01 * x * x;
        const double slope = 0.02 * x, norm = std::sqrt(1 + slope * slope);
        state.director[3 * i] = -slope / norm;
        state.director[3 * i + 2] = 1.0 / norm;
    }
    compute_forces(model, state);
    return state;
}

serve::PanelState panel_state() {
    serve::PanelState state;
    state.running = true;
    state.end_time = 5;
    state.achieved_speed = 1;
    state.parameters = {{"damping.mass", "damping", "1/s", 0.0, 10.0, 0.5, false},
                        {"material.young", "E", "Pa", 1.0e5, 1.0e9, 1.0e6, true},
                        {"material.poisson", "nu", "-", 0.0, 0.49, 0.4, false},
                        {"shell.thickness", "thickness", "m", 0.1, 5.0, 2.0, true, true}};
    state.field = "vertical_displacement";
    state.fields = {"none", "vertical_displacement"};
    return state;
}

void run(OffscreenContext& context, int width, int height, int frames) {
    const Model model = cantilever();
    const State state = bent(model);
    Renderer renderer(context, width, height);
    DrawOptions options;
    options.colour_field = Field::vertical_displacement;
    options.samples = 1;
    FrameInfo info;
    info.scene = "cantilever";
    const serve::PanelState panel = panel_state();
    std::vector<serve::PanelAction> actions;
    InteractiveFrame interactive;
    interactive.controls = [&] { return serve::draw_controls(panel, actions, nullptr); };
    Image image, without;
    const Camera camera;
    for (int i = 0; i < 3; ++i) // warm up: shaders, fonts, the panel's layout
        renderer.draw(model, state, options, camera, &info, image, &interactive);

    Times one, two;
    for (int i = 0; i < frames; ++i) {
        interactive.without_controls = nullptr;
        Clock::time_point start = Clock::now();
        renderer.draw(model, state, options, camera, &info, image, &interactive);
        one.ms.push_back(milliseconds_since(start));
        interactive.without_controls = &without;
        start = Clock::now();
        renderer.draw(model, state, options, camera, &info, image, &interactive);
        two.ms.push_back(milliseconds_since(start));
    }
    std::printf("%dx%d interactive draw (1 sample): one read-back %.2f / %.2f ms, "
                "two read-backs %.2f / %.2f ms (min / median), extra %.2f / %.2f ms\n",
                width, height, one.min(), one.median(), two.min(), two.median(),
                two.min() - one.min(), two.median() - one.median());

    options.samples = std::min(4, renderer.max_samples());
    Image still;
    interactive.without_controls = nullptr;
    for (int i = 0; i < 2; ++i)
        renderer.draw(model, state, options, camera, &info, still, &interactive);
    const struct {
        const char* frame;
        const Image* image;
        int quality;
        Chroma chroma;
        const char* name;
    } encodings[] = {{"1 sample", &image, 80, Chroma::subsampled_420, "q80 4:2:0"},
                     {"4 samples", &still, 80, Chroma::subsampled_420, "q80 4:2:0"},
                     {"4 samples", &still, 90, Chroma::full_444, "q90 4:4:4"}};
    for (const auto& e : encodings) {
        Times times;
        std::size_t bytes = 0;
        for (int i = 0; i < std::max(frames, 20); ++i) {
            const Clock::time_point start = Clock::now();
            bytes = encode_jpeg(*e.image, e.quality, e.chroma).size();
            times.ms.push_back(milliseconds_since(start));
        }
        std::printf("%dx%d %-9s TurboJPEG %s: %.2f / %.2f ms (min / median), %.1f KB\n", width,
                    height, e.frame, e.name, times.min(), times.median(), bytes / 1000.0);
    }
}

} // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 40;
    try {
        const std::unique_ptr<OffscreenContext> context = make_osmesa_context();
        run(*context, 1280, 720, frames);
        run(*context, 640, 360, frames);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "hmps_serve_frame_benchmark: %s\n", error.what());
        return 1;
    }
    return 0;
}
