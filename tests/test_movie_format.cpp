// What `hmps record` puts in an MP4 besides the frames: BT.709 colour tags that tell the truth
// (the frames are converted with BT.709's matrix, so a player that trusts the tags shows the
// colours the renderer drew) and the index (moov) before the data (mdat), so a browser plays
// the movie before it has all of it (+faststart).
#include "app_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace hmps::test;

namespace {

const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

// The flags of a small, coarse scene both commands share.
const std::vector<std::string> small_scene = {
    "--set", "shell.spacing=1", "--set", "render.samples=1", "--size", "320x180", "--quiet"};

// A short recording of the small scene into movie, its run outputs in the directory.
std::vector<std::string> record_arguments(const ScratchDirectory& directory,
                                          const std::string& movie) {
    std::vector<std::string> arguments = {
        "record", cantilever_path, "-o", movie,   "--until",
        "0.5",    "--fps",         "10", "--out", directory.file("out")};
    arguments.insert(arguments.end(), small_scene.begin(), small_scene.end());
    return arguments;
}

// A command's standard output (binary).
std::string command_output(const std::string& command) {
    std::FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe);
    std::string bytes;
    char buffer[65536];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
        bytes.append(buffer, n);
    ::pclose(pipe);
    return bytes;
}

// The first frame of an image or movie as RGB bytes, decoded by ffmpeg; YUV is read with
// BT.709's matrix in limited range, as the tags say.
std::string first_frame_rgb(const std::string& file, bool yuv) {
    return command_output("ffmpeg -v error -i " + shell_quoted(file) + " -frames:v 1 " +
                          (yuv ? "-vf scale=in_color_matrix=bt709:in_range=tv " : "") +
                          "-f rawvideo -pix_fmt rgb24 -");
}

// The top-level boxes of an MP4 file, in file order.
std::vector<std::string> top_level_boxes(const std::string& bytes) {
    std::vector<std::string> boxes;
    std::size_t at = 0;
    const auto byte = [&](std::size_t i) {
        return static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[i]));
    };
    while (at + 8 <= bytes.size()) {
        std::uint64_t size = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
        const std::string type = bytes.substr(at + 4, 4);
        if (size == 1 && at + 16 <= bytes.size()) { // a 64-bit size follows the type
            size = 0;
            for (int k = 0; k < 8; ++k)
                size = size << 8 | byte(at + 8 + k);
        } else if (size == 0) { // to the end of the file
            size = bytes.size() - at;
        }
        boxes.push_back(type);
        if (size < 8) break;
        at += size;
    }
    return boxes;
}

} // namespace

TEST_CASE("an MP4 is tagged BT.709, limited range, with its index first", "[movie][format]") {
    const ScratchDirectory directory;
    const std::string movie = directory.file("movie.mp4");
    REQUIRE(run_hmps(record_arguments(directory, movie)).exit_code == 0);

    const std::string tags =
        command_output("ffprobe -v error -select_streams v:0 -show_entries "
                       "stream=color_space,color_transfer,color_primaries,color_range -of "
                       "default=noprint_wrappers=1 " +
                       shell_quoted(movie));
    CHECK_THAT(tags, Catch::Matchers::Contains("color_space=bt709"));
    CHECK_THAT(tags, Catch::Matchers::Contains("color_transfer=bt709"));
    CHECK_THAT(tags, Catch::Matchers::Contains("color_primaries=bt709"));
    CHECK_THAT(tags, Catch::Matchers::Contains("color_range=tv"));

    const std::vector<std::string> boxes = top_level_boxes(read_text(movie));
    const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
    const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
    REQUIRE(moov != boxes.end());
    REQUIRE(mdat != boxes.end());
    CHECK(moov < mdat);
}

TEST_CASE("an MP4's colours, read as its tags say, are the drawn ones", "[movie][format]") {
    const ScratchDirectory directory;
    const std::string movie = directory.file("movie.mp4"), still = directory.file("still.png");
    std::vector<std::string> snapshot = {"snapshot", cantilever_path, "--time", "0", "-o", still};
    snapshot.insert(snapshot.end(), small_scene.begin(), small_scene.end());
    REQUIRE(run_hmps(record_arguments(directory, movie)).exit_code == 0);
    REQUIRE(run_hmps(snapshot).exit_code == 0);
    // The movie's first frame is the initial state, as the snapshot at t = 0.
    const std::string drawn = first_frame_rgb(still, false);
    const std::string played = first_frame_rgb(movie, true);
    REQUIRE(drawn.size() == 3u * 320 * 180);
    REQUIRE(played.size() == drawn.size());
    // Over the saturated pixels (the viridis shell, the markers), where a wrong matrix shows:
    // the mean signed error per channel. H.264 at crf 20 and 4:2:0 chroma leave about 3 levels;
    // BT.601's matrix read as BT.709 shifts green by about 13.
    double bias[3] = {0, 0, 0};
    long saturated = 0;
    for (std::size_t i = 0; i < drawn.size(); i += 3) {
        int channel[3], lo = 255, hi = 0;
        for (int c = 0; c < 3; ++c) {
            channel[c] = static_cast<unsigned char>(drawn[i + c]);
            lo = std::min(lo, channel[c]), hi = std::max(hi, channel[c]);
        }
        if (hi - lo <= 60) continue;
        ++saturated;
        for (int c = 0; c < 3; ++c)
            bias[c] += static_cast<unsigned char>(played[i + c]) - channel[c];
    }
    REQUIRE(saturated > 500);
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c << ": mean error " << bias[c] / saturated);
        CHECK(std::abs(bias[c] / saturated) < 5.0);
    }
}
