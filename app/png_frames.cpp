#include "png_frames.hpp"

#include "output.hpp"

#include <cstdio>
#include <regex>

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

PngFrames::PngFrames(fs::path directory, int compression_level)
    : directory_(std::move(directory)), compression_level_(compression_level) {}

void PngFrames::write(const render::Image& frame) {
    write_png(directory_ / frame_file_name(written_), frame, compression_level_);
    ++written_;
}

void PngFrames::finish() {
    static const std::regex frame_name(R"(frame_(\d{6,})\.png)");
    std::error_code error;
    std::vector<fs::path> stale;
    for (const fs::directory_entry& entry : fs::directory_iterator(directory_, error)) {
        std::smatch match;
        const std::string name = entry.path().filename().string();
        if (std::regex_match(name, match, frame_name) && std::stoll(match[1]) >= written_)
            stale.push_back(entry.path());
    }
    for (const fs::path& path : stale)
        fs::remove(path, error);
}

} // namespace hmps
