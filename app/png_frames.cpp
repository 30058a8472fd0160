#include "png_frames.hpp"

#include "output.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>
#include <utility>
#include <vector>

namespace hmps {
namespace fs = std::filesystem;

std::string frame_file_name(long long frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", frame);
    return name;
}

void write_png(const fs::path& file, const render::Image& image, int compression_level) {
    const std::vector<std::uint8_t> bytes = render::encode_png(image, compression_level);
    const fs::path directory = file.has_parent_path() ? file.parent_path() : fs::path(".");
    write_files(directory, {{file.filename().string(), std::string(bytes.begin(), bytes.end())}});
}

namespace {

// The frame files in the directory, with their numbers.
std::vector<std::pair<long long, fs::path>> frame_files(const fs::path& directory) {
    static const std::regex frame_name(R"(frame_(\d{6,18})\.png)");
    std::error_code error;
    std::vector<std::pair<long long, fs::path>> frames;
    for (const fs::directory_entry& entry : fs::directory_iterator(directory, error)) {
        std::smatch match;
        const std::string name = entry.path().filename().string();
        if (std::regex_match(name, match, frame_name))
            frames.emplace_back(std::stoll(match[1]), entry.path());
    }
    return frames;
}

long long highest_frame(const fs::path& directory) {
    long long highest = -1;
    for (const auto& [number, path] : frame_files(directory))
        highest = std::max(highest, number);
    return highest;
}

} // namespace

PngFrames::PngFrames(fs::path directory, int compression_level)
    : directory_(std::move(directory)), compression_level_(compression_level),
      abort_cleanup_(directory_, "frame_", ".png", highest_frame(directory_)) {}

void PngFrames::write(const render::Image& frame) {
    write_png(directory_ / frame_file_name(written_), frame, compression_level_);
    ++written_;
    abort_cleanup_.written(written_);
}

void PngFrames::finish() {
    std::error_code error;
    for (const auto& [number, path] : frame_files(directory_))
        if (number >= written_) fs::remove(path, error);
}

} // namespace hmps
