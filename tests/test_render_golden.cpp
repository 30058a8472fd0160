// A golden image of the bent cantilever at 320x180, and the PNG round trip it relies on.
//
// The frame must match tests/golden/cantilever_320x180.png with a PSNR of at least 35 dB (an
// RMS difference under 4.5 of 255 per channel). llvmpipe is deterministic on one machine (the
// PSNR is then infinite); the margin leaves room for another CPU or Mesa version to change a
// few dozen pixels along edges, while each of these fails it (measured): no directors 27.7 dB,
// no markers 29.3 dB, no multisampling 29.2 dB, no ground 24.5 dB, the camera turned by one
// degree 24.3 dB, the tip raised by 4 % 28.5 dB. A mean absolute difference of 2 would not do:
// without markers or directors the frame differs by only 0.5 and 1.1 of 255 on average. The
// golden scene has no text (no colour bar, no overlay), whose font rendering could vary more.
//
// To regenerate the golden image on purpose (after a deliberate change to the look), run from
// the build directory
//     HMPS_UPDATE_GOLDEN=1 ctest -R golden
// and look at the new PNG before committing it. On a mismatch the frame is written to
// cantilever_320x180.actual.png in the test's working directory (the build directory).
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

using namespace hmps;
using namespace hmps::render;

namespace {

const std::string golden_path =
    std::string(HMPS_SOURCE_DIR) + "/tests/golden/cantilever_320x180.png";

std::vector<std::uint8_t> read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    REQUIRE(out.good());
}

// The golden scene: the default look (4x multisampling, directors, markers, ground, the
// default camera) with a colour field but no text, and the plate bent to a 2.5 m tip.
Image golden_frame() {
    const Model model = test::render_cantilever_model();
    const State state = test::bent_cantilever_state(model, 0.025);
    Renderer renderer(test::shared_render_context(), 320, 180);
    DrawOptions options;
    options.colour_field = Field::vertical_displacement;
    options.colour_bar = false;
    options.overlay = false;
    FrameInfo probes;
    const double tip[3] = {10.0, 5.0, 0.0};
    probes.probe_masters = {nearest_master(model, tip)};
    return renderer.draw(model, state, options, Camera{}, &probes);
}

} // namespace

TEST_CASE("PNG encoding round-trips an image at every compression level", "[render]") {
    Image image;
    image.width = 7, image.height = 5;
    for (int i = 0; i < image.width * image.height * 3; ++i)
        image.rgb.push_back(static_cast<std::uint8_t>(37 * i));
    for (const int level : {0, 1, 8, 9}) {
        const Image back = decode_png(encode_png(image, level));
        CHECK(back.width == image.width);
        CHECK(back.height == image.height);
        CHECK(back.rgb == image.rgb);
    }
    CHECK_THROWS_AS(encode_png(image, 10), RenderError);
    CHECK_THROWS_AS(decode_png({1, 2, 3, 4}), RenderError);
}

TEST_CASE("golden image of the bent cantilever at 320x180", "[render][golden]") {
    const Image frame = golden_frame();
    if (std::getenv("HMPS_UPDATE_GOLDEN")) {
        write_file(golden_path, encode_png(frame, 9));
        WARN("golden image rewritten: " << golden_path);
        return;
    }
    const std::vector<std::uint8_t> bytes = read_file(golden_path);
    REQUIRE_FALSE(bytes.empty());
    const Image golden = decode_png(bytes);
    REQUIRE(golden.width == frame.width);
    REQUIRE(golden.height == frame.height);

    double squares = 0, total = 0;
    for (std::size_t i = 0; i < frame.rgb.size(); ++i) {
        const double difference = double(frame.rgb[i]) - double(golden.rgb[i]);
        squares += difference * difference;
        total += std::fabs(difference);
    }
    const double count = static_cast<double>(frame.rgb.size());
    const double psnr = squares > 0 ? 10 * std::log10(255.0 * 255.0 * count / squares) : 1e9;
    if (psnr < 35) write_file("cantilever_320x180.actual.png", encode_png(frame, 1));
    INFO("PSNR " << psnr << " dB, mean absolute difference " << total / count << " of 255");
    CHECK(psnr >= 35);
}
