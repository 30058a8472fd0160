// Frames as numbered PNG files, DIR/frame_000000.png, ..., and single PNG images. Each file
// is written to a temporary name and renamed, so no reader ever sees half a frame.
#pragma once

#include "frame_sink.hpp"
#include "interrupt.hpp"

#include <filesystem>
#include <string>

namespace hmps {

std::string frame_file_name(long long frame); // "frame_000042.png"

// One PNG, atomically (InputError naming the file when it cannot be written).
void write_png(const std::filesystem::path& file, const render::Image& image,
               int compression_level);

class PngFrames : public FrameSink {
  public:
    // The directory must exist (prepare_output_directory()).
    PngFrames(std::filesystem::path directory, int compression_level);

    void write(const render::Image& frame) override;
    // Removes frame files numbered past the last one written, left by an earlier, longer
    // render into the same directory, so the directory holds exactly this sequence (also after
    // an interrupt; an abort by a second signal does it from the signal handler).
    void finish() override;

  private:
    std::filesystem::path directory_;
    int compression_level_;
    long long written_ = 0;
    // An abort by a second signal removes the earlier frames past the last one written.
    AbortSeriesCleanup abort_cleanup_;
};

} // namespace hmps
