// The overlay panel scales with the frame: text about a fortieth of the frame height (never
// below a legible 10 pixels), the full panel where it fits and a compact one in small frames,
// so that in a 480x270 GIF it takes a corner and the shell beside it keeps the frame.
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <utility>

using namespace hmps;
using namespace hmps::render;
using hmps::test::Rgb;

namespace {

const Color background{1.0f, 1.0f, 1.0f};

// A frame info with a history long enough for both plots.
FrameInfo busy_info() {
    FrameInfo info;
    info.scene = "cantilever";
    info.time = 2.4;
    info.step = 1234;
    info.energies.kinetic_translational = 1.0;
    info.energies.bending = 2.0;
    info.energy_error = 1.5e-4;
    info.steps_per_second = 5000;
    for (int k = 0; k < 100; ++k) {
        info.probe_history_time.push_back(0.024f * k);
        info.probe_history_uz.push_back(0.01f * static_cast<float>(k % 20));
        info.energy_error_history.push_back(1e-5f * static_cast<float>(k));
    }
    return info;
}

struct PanelBox {
    int pixels = 0;
    int x1 = -1, y1 = -1; // right and bottom edges of the changed pixels
};

// A frame with only the overlay, over the plain background: every other pixel is the panel's.
Image overlay_only(Renderer& renderer, const FrameInfo& info) {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    DrawOptions options;
    options.surface = options.directors = options.ground = options.markers = false;
    options.colour_bar = false;
    options.background = background;
    return renderer.draw(model, state, options, Camera{}, &info);
}

PanelBox panel_box(int width, int height) {
    Renderer renderer(test::shared_render_context(), width, height);
    const Image image = overlay_only(renderer, busy_info());
    PanelBox box;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (!test::near(test::pixel(image, x, y), test::to_rgb(background), 0)) {
                ++box.pixels;
                box.x1 = std::max(box.x1, x);
                box.y1 = std::max(box.y1, y);
            }
    return box;
}

} // namespace

TEST_CASE("the overlay's layout follows the frame height", "[render][overlay]") {
    // Text heights as ImguiLayer picks them: height / 40, at least 10 pixels.
    CHECK(overlay_layout(720, 18.0f) == OverlayLayout::full);
    CHECK(overlay_layout(360, 10.0f) == OverlayLayout::full);
    CHECK(overlay_layout(270, 10.0f) == OverlayLayout::compact);
    CHECK(overlay_layout(180, 10.0f) == OverlayLayout::compact);
}

TEST_CASE("in a 480x270 frame the overlay keeps to a corner", "[render][overlay]") {
    const PanelBox small = panel_box(480, 270);
    INFO("panel " << small.pixels << " pixels, right edge " << small.x1 << ", bottom " << small.y1);
    REQUIRE(small.pixels > 0);
    // The whole panel (its background included) within a tenth of the frame, in the top-left
    // third of its width and quarter of its height.
    CHECK(small.pixels < 0.10 * 480 * 270);
    CHECK(small.x1 < 480 / 3);
    CHECK(small.y1 < 270 / 4);
}

TEST_CASE("a 720-line frame gets the full panel with its plots", "[render][overlay]") {
    const PanelBox large = panel_box(1280, 720);
    INFO("panel " << large.pixels << " pixels, right edge " << large.x1 << ", bottom " << large.y1);
    // The energy table and the two plots reach well down the frame, and stay on its left.
    CHECK(large.y1 > 720 / 2);
    CHECK(large.y1 < 720);
    CHECK(large.x1 < 1280 / 3);
}

TEST_CASE("the panel fits the text of the frame it is drawn in", "[render][overlay]") {
    // A time and step that gain digits from one frame to the next, as in a movie.
    FrameInfo before = busy_info(), after = busy_info();
    before.time = 9.99, before.step = 999;
    after.time = 10.01, after.step = 1000001;
    for (const auto& [width, height] : {std::pair{480, 270}, std::pair{1280, 720}}) {
        Renderer movie(test::shared_render_context(), width, height);
        overlay_only(movie, before);
        const Image next = overlay_only(movie, after);
        Renderer fresh(test::shared_render_context(), width, height);
        INFO(width << "x" << height);
        // Compared outside CHECK, which would print both images' bytes on a failure.
        const bool same_frame = next.rgb == overlay_only(fresh, after).rgb;
        CHECK(same_frame);
    }
}
