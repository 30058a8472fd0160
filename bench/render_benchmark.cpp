// Render benchmark (not a test): milliseconds per 1280x720 frame of the seed's cantilever
// plate, bent to a 1 m tip deflection, at dx = 0.333 m (961 masters) and dx = 0.05 m (40 401
// masters). Times draw + read-back with the default options (4x multisampling, directors,
// ground, colour field and bar, overlay), the same with one sample, and PNG encoding at
// compression levels 1 and 8 (stb's default) separately.
//
// Each thread count runs in a fresh process, because llvmpipe reads LP_NUM_THREADS once, when
// it starts: the benchmark re-runs itself with LP_NUM_THREADS and OMP_NUM_THREADS set to 1
// and then 2. Usage: hmps_render_benchmark [frames]
#include "engine/diagnostics.hpp"
#include "engine/forces.hpp"
#include "engine/geometry.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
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

Model cantilever(double spacing) {
    const ShellGeometry geometry = make_rectangle({10.0, 10.0, spacing});
    ModelSettings settings;
    settings.thickness = 2.0;
    settings.material = {1.0e6, 0.4, 1000.0};
    settings.support.assign(geometry.masters(), Support::free);
    for (const int i : select_edge(geometry, Edge::x_min))
        settings.support[i] = Support::clamp;
    return build_model(geometry, settings);
}

// u_z = x^2 / 100 (1 m at the tip), directors normal to the bent surface.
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

FrameInfo overlay_info(const Model& model, const State& state) {
    FrameInfo info;
    info.scene = "cantilever";
    info.time = 2.5;
    info.step = 1000;
    info.energies = energies(model, state);
    info.steps_per_second = 400;
    const double tip[3] = {10.0, 5.0, 0.0};
    info.probe_masters = {nearest_master(model, tip)};
    for (int k = 0; k < 500; ++k) {
        info.probe_history_time.push_back(0.005f * k);
        info.probe_history_uz.push_back(0.01f * std::sin(0.05f * k));
        info.energy_error_history.push_back(1e-6f * std::cos(0.03f * k));
    }
    return info;
}

double frame_ms(Renderer& renderer, const Model& model, const State& state,
                const DrawOptions& options, const FrameInfo& info, int frames, Image& image) {
    const Camera camera;
    renderer.draw(model, state, options, camera, &info, image); // first-frame set-up
    const auto start = Clock::now();
    for (int k = 0; k < frames; ++k)
        renderer.draw(model, state, options, camera, &info, image);
    return milliseconds_since(start) / frames;
}

void encode_ms(const Image& image, int level, int repeats, double& ms, double& kilobytes) {
    std::vector<std::uint8_t> bytes;
    const auto start = Clock::now();
    for (int k = 0; k < repeats; ++k)
        encode_png(image, level, bytes);
    ms = milliseconds_since(start) / repeats;
    kilobytes = bytes.size() / 1024.0;
}

int worker(int frames) {
    const char* threads = std::getenv("LP_NUM_THREADS");
    const auto context = make_osmesa_context();
    Renderer renderer(*context, 1280, 720);
    for (const double spacing : {0.333, 0.05}) {
        const Model model = cantilever(spacing);
        const State state = bent(model);
        const FrameInfo info = overlay_info(model, state);
        DrawOptions options;
        options.colour_field = Field::vertical_displacement;
        Image image;
        const int repeats = spacing > 0.1 ? frames : std::max(1, frames / 4);
        const double multisampled = frame_ms(renderer, model, state, options, info, repeats, image);
        options.samples = 1;
        const double single = frame_ms(renderer, model, state, options, info, repeats, image);
        double fast_ms, fast_kb, default_ms, default_kb;
        encode_ms(image, 1, 3, fast_ms, fast_kb);
        encode_ms(image, 8, 3, default_ms, default_kb);
        std::printf("| %7d | %7s | %16.1f | %16.1f | %6.1f (%4.0f KB) | %6.1f (%4.0f KB) |\n",
                    model.masters, threads ? threads : "default", multisampled, single, fast_ms,
                    fast_kb, default_ms, default_kb);
        std::fflush(stdout);
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 2 && std::string(argv[1]) == "--worker") return worker(std::atoi(argv[2]));
    const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
    char self[4096];
    const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
    if (length <= 0) {
        std::fprintf(stderr, "hmps_render_benchmark: cannot find its own executable\n");
        return 1;
    }
    self[length] = '\0';
    std::printf("1280x720 frames, mean of %d (draw + glReadPixels + row flip); PNG encode of the "
                "last 1x frame, mean of 3\n\n",
                frames);
    std::printf("| masters | threads | draw ms, 4x MSAA | draw ms, 1x MSAA | PNG level 1 ms    "
                "| PNG level 8 ms    |\n");
    std::printf("|--------:|--------:|-----------------:|-----------------:|------------------:"
                "|------------------:|\n");
    std::fflush(stdout);
    for (const int threads : {1, 2}) {
        const std::string command = "LP_NUM_THREADS=" + std::to_string(threads) +
                                    " OMP_NUM_THREADS=" + std::to_string(threads) + " '" + self +
                                    "' --worker " + std::to_string(frames);
        if (std::system(command.c_str()) != 0) {
            std::fprintf(stderr, "hmps_render_benchmark: the %d-thread run failed\n", threads);
            return 1;
        }
    }
    return 0;
}
