// A movie made by an ffmpeg child process that reads raw RGB frames from a pipe: H.264 in MP4
// (yuv420p, so even sizes only) or a GIF with a palette made from the whole movie. No frame
// touches the disk. ffmpeg writes to a temporary name next to the target, unique to the process,
// and the movie is renamed onto the target only when ffmpeg finished cleanly, so a failed
// recording never destroys an earlier movie and two recordings of one target never mix.
// ffmpeg runs in a process group of its own, so a terminal's Ctrl-C reaches only hmps, which
// then closes the movie after the last frame.
#pragma once

#include "frame_sink.hpp"
#include "interrupt.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <sys/types.h>

namespace hmps {

enum class MovieFormat { mp4, gif };

// By the file's extension; InputError for anything but .mp4 and .gif.
MovieFormat movie_format(const std::filesystem::path& file);

// The ffmpeg program: $HMPS_FFMPEG when set (a path), else `ffmpeg` on PATH. InputError
// when it is not an executable file.
std::string find_ffmpeg();

class MovieEncoder : public FrameSink {
  public:
    // Starts ffmpeg. Throws InputError for an odd size in an MP4, a missing ffmpeg or a
    // target whose directory cannot be written.
    MovieEncoder(std::filesystem::path target, int width, int height, double fps);
    // Unfinished: stops ffmpeg and removes the temporary file; the target is untouched.
    ~MovieEncoder() override;
    MovieEncoder(const MovieEncoder&) = delete;
    MovieEncoder& operator=(const MovieEncoder&) = delete;

    // Throws InputError with ffmpeg's own message when it stopped reading.
    void write(const render::Image& frame) override;
    // Closes the pipe, waits for ffmpeg and renames the movie into place.
    void finish() override;

    const std::filesystem::path& target() const { return target_; }

  private:
    void close_pipe();
    int wait_for_ffmpeg(); // exit status, -1 when killed by a signal
    [[noreturn]] void fail(const std::string& what);
    std::string ffmpeg_message() const; // the last two lines ffmpeg wrote to stderr, joined

    std::filesystem::path target_, temporary_;
    int width_, height_;
    int pipe_ = -1; // write end of ffmpeg's stdin
    int log_ = -1;  // ffmpeg's stderr, a temporary file
    pid_t child_ = -1;
    // An abort by a second signal kills ffmpeg and removes the temporary (interrupt.hpp).
    std::unique_ptr<AbortCleanup> temporary_cleanup_;
    std::unique_ptr<AbortKill> child_kill_;
};

} // namespace hmps
