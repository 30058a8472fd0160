// Frames of the bent cantilever: the shell lands where the camera math puts it, every layer
// (markers, directors, colour bar, overlay) shows up in its colour, the image follows the
// state, and options the renderer cannot honour are refused with a RenderError.
#include "render/camera_math.hpp"
#include "render/colour_map.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include "engine/curved_geometry.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace hmps;
using namespace hmps::render;
using hmps::test::Rgb;

namespace {

constexpr int width = 640, height = 360;
const Color background{0.90f, 0.95f, 1.00f};

// Only the plain surface: every pixel that is not background is shell.
DrawOptions surface_only() {
    DrawOptions options;
    options.directors = options.ground = options.markers = false;
    options.colour_bar = options.overlay = false;
    options.background = background;
    return options;
}

bool is_background(Rgb c) {
    return test::near(c, test::to_rgb(background), 0);
}

struct PixelBox {
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    void add(double x, double y) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
};

// Pixel centres of the pixels passing the test.
PixelBox box_of(const Image& image, bool (*test)(Rgb)) {
    PixelBox box;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (test(test::pixel(image, x, y))) box.add(x + 0.5, y + 0.5);
    return box;
}

// The message of the RenderError the call throws ("" and a failure when it throws none).
template <typename Call> std::string render_error(Call call) {
    try {
        call();
    } catch (const RenderError& error) {
        return error.what();
    }
    FAIL_CHECK("no RenderError");
    return "";
}

bool is_red(Rgb c) {
    return c.r > 150 && c.g < 90 && c.b < 90;
}
bool is_magenta(Rgb c) {
    return c.r > 140 && c.g < 90 && c.b > 140;
}

} // namespace

TEST_CASE("the bent cantilever lands where the camera math projects it", "[render]") {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.1);
    Renderer renderer(test::shared_render_context(), width, height);
    Camera camera;
    SECTION("perspective") {
        camera.projection = render::Projection::perspective;
    }
    SECTION("orthographic") {
        camera.projection = render::Projection::orthographic;
    }
    const Image image = renderer.draw(model, state, surface_only(), camera, nullptr);
    REQUIRE(image.width == width);
    REQUIRE(image.height == height);
    REQUIRE(image.rgb.size() == 3u * width * height);

    // Not blank: the strongly bent plate, partly seen edge-on, still covers a fair share.
    const int shell = test::count_pixels(image, [](Rgb c) { return !is_background(c); });
    CHECK(shell > width * height / 50);

    for (const auto& [x, y] :
         {std::pair{0, 0}, {width - 1, 0}, {0, height - 1}, {width - 1, height - 1}})
        CHECK(is_background(test::pixel(image, x, y)));

    const ViewTransform view =
        view_transform(camera, framing_bounds(model, state), static_cast<double>(width) / height);
    const Bounds now = current_bounds(state);
    PixelBox corners, masters;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner(k & 1 ? now.hi.x : now.lo.x, k & 2 ? now.hi.y : now.lo.y,
                                k & 4 ? now.hi.z : now.lo.z);
        const glm::dvec2 p = to_pixel(view, corner, width, height);
        corners.add(p.x, p.y);
    }
    for (int i = 0; i < model.masters; ++i) {
        const glm::dvec2 p = to_pixel(
            view, {state.position[3 * i], state.position[3 * i + 1], state.position[3 * i + 2]},
            width, height);
        masters.add(p.x, p.y);
    }
    const PixelBox drawn = box_of(image, [](Rgb c) { return !is_background(c); });
    // Inside the projected bounding box of the shell...
    CHECK(drawn.x0 >= corners.x0 - 1);
    CHECK(drawn.y0 >= corners.y0 - 1);
    CHECK(drawn.x1 <= corners.x1 + 1);
    CHECK(drawn.y1 <= corners.y1 + 1);
    // ...and filling exactly the extent of the projected masters (the surface's corners), which
    // also pins the orientation: the raised tip is at the top.
    CHECK(drawn.x0 == Approx(masters.x0).margin(1.5));
    CHECK(drawn.y0 == Approx(masters.y0).margin(1.5));
    CHECK(drawn.x1 == Approx(masters.x1).margin(1.5));
    CHECK(drawn.y1 == Approx(masters.y1).margin(1.5));
}

TEST_CASE("clamped masters and probes are marked in their colours", "[render]") {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.1);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options;
    options.colour_field = Field::vertical_displacement; // viridis has no red or magenta
    options.colour_bar = options.overlay = false;
    FrameInfo info;
    const double tip[3] = {10.0, 5.0, 0.0};
    info.probe_masters = {nearest_master(model, tip)};
    const Camera camera;
    const Image marked = renderer.draw(model, state, options, camera, &info);

    CHECK(test::count_pixels(marked, is_red) > 30);
    CHECK(test::count_pixels(marked, is_magenta) > 15);
    // The top corners are sky; the ground may reach the bottom ones.
    CHECK(test::near(test::pixel(marked, 0, 0), test::to_rgb(options.background), 0));
    CHECK(test::near(test::pixel(marked, width - 1, 0), test::to_rgb(options.background), 0));

    // The red pixels sit on the clamped edge x = 0, the magenta ones on the probe, within a
    // marker's radius (0.2 m, a few pixels here).
    const ViewTransform view =
        view_transform(camera, framing_bounds(model, state), static_cast<double>(width) / height);
    const auto projected = [&](int i) {
        return to_pixel(
            view, {state.position[3 * i], state.position[3 * i + 1], state.position[3 * i + 2]},
            width, height);
    };
    PixelBox clamped, probe;
    for (int i = 0; i < model.masters; ++i)
        if (model.support[i] == Support::clamp) clamped.add(projected(i).x, projected(i).y);
    probe.add(projected(info.probe_masters[0]).x, projected(info.probe_masters[0]).y);
    const PixelBox red = box_of(marked, is_red), magenta = box_of(marked, is_magenta);
    const double radius = 10;
    CHECK(red.x0 >= clamped.x0 - radius);
    CHECK(red.x1 <= clamped.x1 + radius);
    CHECK(red.y0 >= clamped.y0 - radius);
    CHECK(red.y1 <= clamped.y1 + radius);
    CHECK(magenta.x0 >= probe.x0 - radius);
    CHECK(magenta.x1 <= probe.x1 + radius);
    CHECK(magenta.y0 >= probe.y0 - radius);
    CHECK(magenta.y1 <= probe.y1 + radius);

    options.markers = false;
    const Image unmarked = renderer.draw(model, state, options, camera, &info);
    CHECK(test::count_pixels(unmarked, is_red) == 0);
    CHECK(test::count_pixels(unmarked, is_magenta) == 0);
}

TEST_CASE("pinned masters are marked in orange", "[render]") {
    const Model model = test::render_cantilever_model(Support::pin);
    const State state = test::bent_cantilever_state(model, 0.01);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.markers = true;
    const auto orange = [](Rgb c) { return c.r > 150 && c.g > 60 && c.g < 150 && c.b < 60; };
    CHECK(test::count_pixels(renderer.draw(model, state, options, Camera{}, nullptr), orange) > 30);
    options.markers = false;
    CHECK(test::count_pixels(renderer.draw(model, state, options, Camera{}, nullptr), orange) == 0);
}

TEST_CASE("directors are drawn along the state's directors, not the surface normals", "[render]") {
    const Model model = test::render_cantilever_model();
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.samples = 1; // line pixels then carry the director colour exactly
    options.directors = true;
    const Rgb ink = test::to_rgb(options.director_colour);
    const auto director_pixels = [&](const Image& image) {
        return test::count_pixels(image, [&](Rgb c) { return test::near(c, ink, 2); });
    };
    const Camera camera;

    const State flat = make_rest_state(model);
    const Image upright = renderer.draw(model, flat, options, camera, nullptr);
    CHECK(director_pixels(upright) > 200);

    // Same positions, directors tilted as in the bent state: only the lines may move.
    State tilted = flat;
    tilted.director = test::bent_cantilever_state(model, 0.1).director;
    const Image leaning = renderer.draw(model, tilted, options, camera, nullptr);
    CHECK(director_pixels(leaning) > 200);
    CHECK(leaning.rgb != upright.rgb);

    options.directors = false;
    CHECK(director_pixels(renderer.draw(model, tilted, options, camera, nullptr)) == 0);
}

TEST_CASE("a colour field brings a labelled colour bar", "[render]") {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.1);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.surface = false; // the bar alone: its pixels are all that is not background
    options.colour_field = Field::vertical_displacement;
    options.colour_bar = true;
    const Camera camera;
    const Image image = renderer.draw(model, state, options, camera, nullptr);

    // The whole map, from end to end: a bar some 140 pixels tall shows each of these values on
    // a row or two.
    for (const double value : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const Rgb colour = test::to_rgb(colour_map(value));
        INFO("colour map at " << value);
        CHECK(test::count_pixels(image, [&](Rgb c) { return test::near(c, colour, 12); }) >= 5);
    }
    // Text: the field's name, unit and three values, in dark ink.
    CHECK(test::count_pixels(image, [](Rgb c) { return c.r < 80 && c.g < 80 && c.b < 80; }) > 100);
    // At the right edge, clear of the shell's half of the frame.
    const PixelBox bar = box_of(image, [](Rgb c) { return !is_background(c); });
    CHECK(bar.x0 > 0.6 * width);

    options.colour_bar = false;
    const Image bare = renderer.draw(model, state, options, camera, nullptr);
    CHECK(test::count_pixels(bare, [](Rgb c) { return !is_background(c); }) == 0);
}

TEST_CASE("a fixed colour range holds still while the automatic one follows the field",
          "[render]") {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.1); // u_z from 0 to 10 m
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.colour_field = Field::vertical_displacement;
    options.samples = 1; // no edge pixels blended with the pale background
    const Camera camera;
    // Viridis turns green past about half way up.
    const auto upper_half = [](Rgb c) { return !is_background(c) && c.g > 140; };

    CHECK(test::count_pixels(renderer.draw(model, state, options, camera, nullptr), upper_half) >
          500);
    options.automatic_range = false;
    options.range_min = 0.0, options.range_max = 100.0; // the whole shell in the map's low tenth
    CHECK(test::count_pixels(renderer.draw(model, state, options, camera, nullptr), upper_half) ==
          0);
}

TEST_CASE("the frame follows the state: a plate bent further rises higher", "[render]") {
    const Model model = test::render_cantilever_model();
    Renderer renderer(test::shared_render_context(), width, height);
    Camera camera; // fixed, so that only the shell can move
    camera.auto_target = false;
    camera.target[0] = 5, camera.target[1] = 5, camera.target[2] = 5;
    camera.distance = 45;
    const Image less = renderer.draw(model, test::bent_cantilever_state(model, 0.1), surface_only(),
                                     camera, nullptr);
    const Image more = renderer.draw(model, test::bent_cantilever_state(model, 0.15),
                                     surface_only(), camera, nullptr);
    REQUIRE(less.rgb != more.rgb);
    const PixelBox low = box_of(less, [](Rgb c) { return !is_background(c); });
    const PixelBox high = box_of(more, [](Rgb c) { return !is_background(c); });
    CHECK(high.y0 < low.y0 - 10); // the tip's row, counted from the top
}

TEST_CASE("displacement_scale draws a small bend as large as a real large one", "[render]") {
    const Model model = test::render_cantilever_model();
    Renderer renderer(test::shared_render_context(), width, height);
    Camera camera;
    camera.auto_target = false;
    camera.target[0] = 5, camera.target[1] = 5, camera.target[2] = 5;
    camera.distance = 45;
    // Positions scale exactly with the factor; the bent shape is u_z = c x^2.
    DrawOptions exaggerated = surface_only();
    exaggerated.displacement_scale = 10;
    const Image small_scaled = renderer.draw(model, test::bent_cantilever_state(model, 0.01),
                                             exaggerated, camera, nullptr);
    const Image large = renderer.draw(model, test::bent_cantilever_state(model, 0.1),
                                      surface_only(), camera, nullptr);
    const Image small = renderer.draw(model, test::bent_cantilever_state(model, 0.01),
                                      surface_only(), camera, nullptr);
    const PixelBox a = box_of(small_scaled, [](Rgb c) { return !is_background(c); });
    const PixelBox b = box_of(large, [](Rgb c) { return !is_background(c); });
    const PixelBox c = box_of(small, [](Rgb c) { return !is_background(c); });
    CHECK(std::abs(a.y0 - b.y0) <= 2); // the tip's row matches the truly large bend
    CHECK(c.y0 > a.y0 + 10);           // and unscaled the small bend stays low
    exaggerated.displacement_scale = 0;
    CHECK_THAT(render_error([&] {
                   renderer.draw(model, make_rest_state(model), exaggerated, camera, nullptr);
               }),
               Catch::Matchers::Contains("displacement_scale"));
}

TEST_CASE("the overlay panel is drawn from a FrameInfo", "[render]") {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.05);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.overlay = true;
    FrameInfo info;
    info.scene = "cantilever";
    info.time = 1.5, info.step = 300;
    info.probe_history_uz = {0.0f, 0.01f, 0.02f, 0.01f};
    info.energy_error_history = {0.0f, 1e-6f, -1e-6f, 0.0f};
    const Camera camera;
    const Image without = renderer.draw(model, state, options, camera, nullptr);
    const Image with = renderer.draw(model, state, options, camera, &info);
    // The panel sits in the top-left corner, which is sky otherwise.
    CHECK(is_background(test::pixel(without, 20, 20)));
    CHECK_FALSE(is_background(test::pixel(with, 20, 20)));
    options.overlay = false;
    CHECK(renderer.draw(model, state, options, camera, &info).rgb == without.rgb);
}

namespace {

Model curved_model(const ShellGeometry& geometry) {
    ModelSettings settings;
    settings.thickness = 0.01;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.rotations = Rotations::finite;
    return build_model(geometry, settings);
}

// Mean luminance (0..255) of the pixels that are not background, and how many there are.
std::pair<double, int> shell_luminance(const Image& image) {
    double sum = 0;
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (const Rgb c = test::pixel(image, x, y); !is_background(c)) {
                sum += 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
                ++count;
            }
    return {count > 0 ? sum / count : 0.0, count};
}

} // namespace

TEST_CASE("a hemisphere is lit on its outside and on its inside", "[render]") {
    SphereSpec spec;
    spec.radius = 1.0, spec.spacing = 0.08;
    const Model model = curved_model(make_sphere_cap(spec));
    const State state = make_rest_state(model);
    Renderer renderer(test::shared_render_context(), width, height);
    Camera camera;
    camera.elevation = 40; // onto the dome: its outside
    const auto [outside, outside_pixels] =
        shell_luminance(renderer.draw(model, state, surface_only(), camera, nullptr));
    camera.elevation = -40; // up through the opening: its inside
    const auto [inside, inside_pixels] =
        shell_luminance(renderer.draw(model, state, surface_only(), camera, nullptr));
    INFO("outside: " << outside_pixels << " pixels, luminance " << outside);
    INFO("inside: " << inside_pixels << " pixels, luminance " << inside);
    CHECK(outside_pixels > width * height / 10);
    CHECK(inside_pixels > width * height / 10);
    // The plain colour (luminance 190) under the camera's lights, not a black back face.
    CHECK(outside > 120);
    CHECK(inside > 120);
}

TEST_CASE("a full cylinder is closed across its seam", "[render]") {
    CylinderSpec spec;
    spec.radius = 0.5, spec.length = 2.0, spec.angle = 2 * std::numbers::pi, spec.spacing = 0.1;
    const Model model = curved_model(make_cylinder(spec));
    const State state = make_rest_state(model);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = surface_only();
    options.samples = 1;
    Camera camera;
    camera.azimuth = 0, camera.elevation = 0; // down the axis into the tube
    const Image image = renderer.draw(model, state, options, camera, nullptr);
    const ViewTransform view =
        view_transform(camera, framing_bounds(model, state), static_cast<double>(width) / height);
    // The seam runs along the top (phi = 0). Looking into the tube, the top of its inner wall
    // lies between the tops of the near and the far end; an open seam would show the sky there.
    const glm::dvec2 near_top = to_pixel(view, {2.0, 0.0, 0.5}, width, height);
    const glm::dvec2 far_top = to_pixel(view, {0.0, 0.0, 0.5}, width, height);
    REQUIRE(far_top.y - near_top.y > 20);
    int gaps = 0;
    for (int y = static_cast<int>(near_top.y) + 2; y < static_cast<int>(far_top.y) - 2; ++y)
        for (int x = width / 2 - 3; x <= width / 2 + 3; ++x)
            gaps += is_background(test::pixel(image, x, y));
    CHECK(gaps == 0);

    // The same tube cut open along its seam: the faces that wrap from phi just under 2 pi
    // (y < 0) onto the masters at phi = 0 (y = 0, top) dropped.
    Model cut = model;
    const auto y_of = [&](int i) { return model.reference_position[3 * i + 1]; };
    const auto z_of = [&](int i) { return model.reference_position[3 * i + 2]; };
    std::vector<int> kept;
    for (std::size_t t = 0; t < model.surface_triangles.size(); t += 3) {
        bool on_seam = false, before_seam = false;
        for (int c = 0; c < 3; ++c) {
            const int i = model.surface_triangles[t + c];
            on_seam = on_seam || (y_of(i) == 0.0 && z_of(i) > 0);
            before_seam = before_seam || (y_of(i) < 0 && z_of(i) > 0);
        }
        if (!(on_seam && before_seam))
            kept.insert(kept.end(), model.surface_triangles.begin() + t,
                        model.surface_triangles.begin() + t + 3);
    }
    REQUIRE(kept.size() < model.surface_triangles.size());
    cut.surface_triangles = kept;
    const Image open = renderer.draw(cut, state, options, camera, nullptr);
    int sky = 0;
    for (int y = static_cast<int>(near_top.y) + 2; y < static_cast<int>(far_top.y) - 2; ++y)
        for (int x = width / 2 - 3; x <= width / 2 + 3; ++x)
            sky += is_background(test::pixel(open, x, y));
    CHECK(sky > 20);
}

TEST_CASE("sizes, options and states the renderer cannot honour are refused", "[render]") {
    OffscreenContext& context = test::shared_render_context();
    using Catch::Matchers::Contains;
    CHECK_THAT(render_error([&] { Renderer(context, 0, 180); }), Contains("16..8192"));
    CHECK_THAT(render_error([&] { Renderer(context, 320, -1); }), Contains("320x-1"));
    CHECK_THAT(render_error([&] { Renderer(context, 8193, 100); }), Contains("16..8192"));

    Renderer renderer(context, 64, 36);
    CHECK_THAT(render_error([&] { renderer.resize(16, 8193); }), Contains("16x8193"));
    CHECK_THAT(render_error([&] { renderer.resize(0, 0); }), Contains("0x0"));
    CHECK(renderer.width() == 64); // unchanged by the refused sizes
    renderer.resize(48, 32);
    CHECK(renderer.width() == 48);
    CHECK(renderer.height() == 32);

    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    const Camera camera;
    DrawOptions options;
    options.samples = 0;
    CHECK_THAT(render_error([&] { renderer.draw(model, state, options, camera, nullptr); }),
               Contains("samples 0"));
    options.samples = 64;
    CHECK_THAT(render_error([&] { renderer.draw(model, state, options, camera, nullptr); }),
               Contains("GL_MAX_SAMPLES"));
    options = DrawOptions{};
    options.colour_field = Field::displacement;
    options.automatic_range = false;
    options.range_min = options.range_max = 1.0;
    CHECK_THAT(render_error([&] { renderer.draw(model, state, options, camera, nullptr); }),
               Contains("range_min < range_max"));
    options = DrawOptions{};
    options.director_length = -1;
    CHECK_THROWS_AS(renderer.draw(model, state, options, camera, nullptr), RenderError);

    Camera blind;
    blind.field_of_view = 0;
    CHECK_THAT(render_error([&] { renderer.draw(model, state, DrawOptions{}, blind, nullptr); }),
               Contains("field of view"));
    Camera cross_eyed;
    cross_eyed.look_at = true;
    cross_eyed.position[0] = cross_eyed.target[0] = 1;
    cross_eyed.position[1] = cross_eyed.target[1] = 2;
    cross_eyed.position[2] = cross_eyed.target[2] = 3;
    CHECK_THAT(
        render_error([&] { renderer.draw(model, state, DrawOptions{}, cross_eyed, nullptr); }),
        Contains("position equals target"));

    State truncated = state;
    truncated.position.pop_back();
    CHECK_THAT(
        render_error([&] { renderer.draw(model, truncated, DrawOptions{}, camera, nullptr); }),
        Contains("masters"));
    FrameInfo info;
    info.probe_masters = {model.masters};
    CHECK_THAT(render_error([&] { renderer.draw(model, state, DrawOptions{}, camera, &info); }),
               Contains("probe"));

    // Still usable after all that.
    CHECK(renderer.draw(model, state, DrawOptions{}, camera, nullptr).rgb.size() == 3u * 48 * 32);
}
