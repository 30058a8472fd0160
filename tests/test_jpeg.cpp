// render/jpeg (TurboJPEG): frames of hmps serve. A rendered cantilever frame survives the round
// trip within a PSNR bound, 4:4:4 keeps colour detail 4:2:0 averages away, and bad input is
// refused with a RenderError.
#include "test_render_support.hpp"

#include "render/jpeg.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

using namespace hmps;
using namespace hmps::render;

namespace {

// Peak signal-to-noise ratio over all channels, in dB.
double psnr(const Image& a, const Image& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    REQUIRE(a.rgb.size() == b.rgb.size());
    double squares = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) {
        const double d = double(a.rgb[i]) - double(b.rgb[i]);
        squares += d * d;
    }
    const double mse = squares / a.rgb.size();
    return mse == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / mse);
}

// The render tests' bent cantilever with its colour field, colour bar and overlay: what a
// serve frame shows.
const Image& cantilever_frame() {
    static const Image frame = [] {
        const Model model = test::render_cantilever_model();
        const State state = test::bent_cantilever_state(model, 0.02);
        Renderer renderer(test::shared_render_context(), 640, 360);
        DrawOptions options;
        options.colour_field = Field::vertical_displacement;
        FrameInfo info;
        info.scene = "cantilever";
        return renderer.draw(model, state, options, Camera{}, &info);
    }();
    return frame;
}

// Alternate one-pixel columns of saturated red and blue: the chroma 4:2:0 averages over 2 x 2.
Image stripes() {
    Image image;
    image.width = 64, image.height = 32;
    image.rgb.resize(3 * image.width * image.height);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            std::uint8_t* p = &image.rgb[3 * (y * image.width + x)];
            p[0] = x % 2 ? 0 : 255;
            p[2] = x % 2 ? 255 : 0;
        }
    return image;
}

bool is_jpeg(const std::string& bytes) {
    return bytes.size() > 4 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
           static_cast<unsigned char>(bytes[1]) == 0xD8 &&
           static_cast<unsigned char>(bytes[bytes.size() - 2]) == 0xFF &&
           static_cast<unsigned char>(bytes[bytes.size() - 1]) == 0xD9;
}

} // namespace

TEST_CASE("a cantilever frame survives the JPEG round trip", "[jpeg]") {
    const Image& frame = cantilever_frame();
    const std::string stream = encode_jpeg(frame, 80, Chroma::subsampled_420);
    const std::string still = encode_jpeg(frame, 90, Chroma::full_444);
    CHECK(is_jpeg(stream));
    CHECK(is_jpeg(still));
    const Image streamed = decode_jpeg(stream), kept = decode_jpeg(still);
    CHECK(streamed.width == 640);
    CHECK(streamed.height == 360);
    // q80 4:2:0 and q90 4:4:4 of a rendered frame with text: at least 32 and 38 dB (JPEG's
    // "good" range starts near 30 dB; the still must be clearly better).
    const double stream_psnr = psnr(frame, streamed), still_psnr = psnr(frame, kept);
    INFO("PSNR q80 4:2:0 " << stream_psnr << " dB, q90 4:4:4 " << still_psnr << " dB");
    CHECK(stream_psnr > 32);
    CHECK(still_psnr > 38);
    // Compressed: the brief measured 35 KB (q80) and 57 KB (q90 4:4:4) for a 640x360 cantilever
    // frame; both far below the 691 KB of raw RGB, the still the bigger one.
    CHECK(stream.size() < frame.rgb.size() / 8);
    CHECK(still.size() < frame.rgb.size() / 4);
    CHECK(still.size() > stream.size());
}

TEST_CASE("a higher quality costs bytes and gains fidelity", "[jpeg]") {
    const Image& frame = cantilever_frame();
    const std::string low = encode_jpeg(frame, 50, Chroma::subsampled_420);
    const std::string high = encode_jpeg(frame, 95, Chroma::subsampled_420);
    CHECK(high.size() > low.size());
    CHECK(psnr(frame, decode_jpeg(high)) > psnr(frame, decode_jpeg(low)));
}

TEST_CASE("4:4:4 keeps one-pixel colour detail that 4:2:0 averages away", "[jpeg]") {
    const Image image = stripes();
    const double full = psnr(image, decode_jpeg(encode_jpeg(image, 90, Chroma::full_444)));
    const double subsampled =
        psnr(image, decode_jpeg(encode_jpeg(image, 90, Chroma::subsampled_420)));
    INFO("4:4:4 " << full << " dB, 4:2:0 " << subsampled << " dB");
    // 4:2:0 turns the stripes purple: an error of about half the range on red and blue.
    CHECK(subsampled < 15);
    CHECK(full > subsampled + 10);
}

TEST_CASE("each thread has its own encoder", "[jpeg]") {
    const Image& frame = cantilever_frame();
    const std::string here = encode_jpeg(frame, 80, Chroma::subsampled_420);
    std::string there;
    std::thread([&] { there = encode_jpeg(frame, 80, Chroma::subsampled_420); }).join();
    CHECK(there == here);
    // A smaller image after a bigger one reuses the buffer and gives the smaller JPEG.
    const Image small = stripes();
    CHECK(decode_jpeg(encode_jpeg(small, 80, Chroma::subsampled_420)).width == small.width);
}

TEST_CASE("bad JPEG input is refused", "[jpeg]") {
    const Image image = stripes();
    CHECK_THROWS_AS(encode_jpeg(image, 0, Chroma::subsampled_420), RenderError);
    CHECK_THROWS_WITH(encode_jpeg(image, 101, Chroma::full_444),
                      Catch::Contains("quality 101 is outside 1..100"));
    Image mismatched = image;
    mismatched.rgb.pop_back();
    CHECK_THROWS_WITH(encode_jpeg(mismatched, 80, Chroma::subsampled_420),
                      Catch::Contains("cannot encode a 64x32 image"));
    CHECK_THROWS_AS(encode_jpeg(Image{}, 80, Chroma::subsampled_420), RenderError);

    CHECK_THROWS_WITH(decode_jpeg("not a jpeg"), Catch::Contains("not a JPEG"));
    CHECK_THROWS_AS(decode_jpeg(""), RenderError);
    const std::string whole = encode_jpeg(image, 80, Chroma::subsampled_420);
    CHECK_THROWS_AS(decode_jpeg(std::string_view(whole).substr(0, whole.size() / 2)), RenderError);
}
