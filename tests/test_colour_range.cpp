// The automatic colour range of a sequence of frames only widens: it spans every value drawn
// since the sequence began, so a movie's colours do not rescale from frame to frame. A new
// sequence begins when the field changes or the time goes back. Checked on the range itself
// and on the pixels a renderer draws for a swing that dies down.
#include "render/colour_range.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace hmps;
using namespace hmps::render;
using hmps::test::Rgb;

TEST_CASE("finite extremes skip NaN and infinities", "[render][colour-range]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<double> values = {nan, 2.0, -inf, -1.5, 4.0, inf};
    const ValueRange range = finite_extremes(values);
    CHECK(range.lo == -1.5);
    CHECK(range.hi == 4.0);
    const std::vector<double> none = {nan, inf};
    CHECK(finite_extremes(none).lo == 0.0);
    CHECK(finite_extremes(none).hi == 0.0);
}

TEST_CASE("an automatic range never shrinks while a sequence goes on", "[render][colour-range]") {
    WideningRange range;
    // A swing that dies down and turns over: amplitude 1, 0.5, then -0.8, then 0.1.
    const std::vector<std::vector<double>> frames = {
        {0.0, 0.3, 1.0}, {0.0, 0.2, 0.5}, {-0.8, -0.1, 0.0}, {0.0, 0.05, 0.1}};
    double lo = 0.0, hi = 0.0;
    double previous_lo = std::numeric_limits<double>::infinity();
    double previous_hi = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const ValueRange frame = finite_extremes(frames[k]);
        lo = k == 0 ? frame.lo : std::min(lo, frame.lo);
        hi = k == 0 ? frame.hi : std::max(hi, frame.hi);
        const ValueRange r = range.update(Field::vertical_displacement, 0.1 * k, frames[k]);
        INFO("frame " << k);
        CHECK(r.lo == lo); // the running extremes of every frame so far
        CHECK(r.hi == hi);
        CHECK(r.lo <= previous_lo);
        CHECK(r.hi >= previous_hi);
        previous_lo = r.lo, previous_hi = r.hi;
    }
    CHECK(lo == -0.8);
    CHECK(hi == 1.0);
}

TEST_CASE("a new field, an earlier time or a restart begins a new sequence",
          "[render][colour-range]") {
    const std::vector<double> wide = {-2.0, 3.0}, narrow = {0.5, 1.0};
    WideningRange range;
    range.update(Field::vertical_displacement, 1.0, wide);
    // The same time again (a frame closer than a step shows the same state): it goes on.
    CHECK(range.update(Field::vertical_displacement, 1.0, narrow).hi == 3.0);
    // Another field: its own values only.
    ValueRange r = range.update(Field::von_mises, 1.5, narrow);
    CHECK(r.lo == 0.5);
    CHECK(r.hi == 1.0);
    range.update(Field::von_mises, 2.0, wide);
    // Time went back (a reset, or another run): a new sequence.
    r = range.update(Field::von_mises, 0.0, narrow);
    CHECK(r.lo == 0.5);
    CHECK(r.hi == 1.0);
    range.update(Field::von_mises, 0.5, wide);
    range.restart();
    r = range.update(Field::von_mises, 1.0, narrow);
    CHECK(r.lo == 0.5);
    CHECK(r.hi == 1.0);
}

namespace {

// The top of viridis (yellow): only the values near the top of the range get it.
bool is_yellow(Rgb c) {
    return c.r > 180 && c.g > 170 && c.b < 110;
}

// The bent cantilever at time t, coloured by u_z with the automatic range, surface only.
int yellow_pixels(Renderer& renderer, const Model& model, double curvature, double time,
                  bool only_widens) {
    State state = test::bent_cantilever_state(model, curvature);
    state.time = time;
    DrawOptions options;
    options.directors = options.ground = options.markers = false;
    options.colour_bar = options.overlay = false;
    options.samples = 1;
    options.colour_field = Field::vertical_displacement;
    options.range_only_widens = only_widens;
    return test::count_pixels(renderer.draw(model, state, options, Camera{}, nullptr), is_yellow);
}

} // namespace

TEST_CASE("a swing that dies down keeps the colours of the wide range", "[render][colour-range]") {
    const Model model = test::render_cantilever_model();
    Renderer renderer(test::shared_render_context(), 320, 180);
    // Frame 1 bends the tip up 2.5 m, frame 2 (later) only 0.8 m.
    REQUIRE(yellow_pixels(renderer, model, 0.025, 1.0, true) > 100);
    // The range still reaches 2.5 m: the 0.8 m tip stays far below the top of the map.
    CHECK(yellow_pixels(renderer, model, 0.008, 2.0, true) == 0);
    // Rescaled to each frame, the smaller bend lights the tip up in full colour again.
    CHECK(yellow_pixels(renderer, model, 0.008, 3.0, false) > 100);
    // And a run started again from t = 0 begins a new range.
    CHECK(yellow_pixels(renderer, model, 0.008, 0.0, true) > 100);
}
