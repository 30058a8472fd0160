#include "movie_encoder.hpp"

#include "errors.hpp"
#include "interrupt.hpp"
#include "number_format.hpp"
#include "output.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>
#include <vector>

extern char** environ;

namespace hmps {
namespace fs = std::filesystem;

MovieFormat movie_format(const fs::path& file) {
    const std::string extension = file.extension().string();
    if (extension == ".mp4") return MovieFormat::mp4;
    if (extension == ".gif") return MovieFormat::gif;
    throw InputError("-o " + file.string() + ": unknown movie format \"" + extension +
                     "\"; allowed: a file name ending in .mp4 (H.264) or .gif");
}

std::string find_ffmpeg() {
    const auto executable = [](const std::string& path) {
        std::error_code error;
        return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
    };
    if (const char* chosen = std::getenv("HMPS_FFMPEG")) {
        if (executable(chosen)) return chosen;
        throw InputError(std::string("ffmpeg not found: HMPS_FFMPEG=") + chosen +
                         " is not an executable file; allowed: the path of ffmpeg, or unset "
                         "HMPS_FFMPEG to use ffmpeg on PATH");
    }
    const char* path = std::getenv("PATH");
    std::istringstream directories(path ? path : "");
    for (std::string directory; std::getline(directories, directory, ':');) {
        const std::string candidate = (directory.empty() ? "." : directory) + "/ffmpeg";
        if (executable(candidate)) return candidate;
    }
    throw InputError("ffmpeg not found on PATH; allowed: install it (apt-get install ffmpeg), "
                     "or write frames with `hmps render --frames DIR`");
}

namespace {

std::vector<std::string> ffmpeg_arguments(const std::string& program, MovieFormat format, int width,
                                          int height, double fps, const fs::path& output) {
    std::vector<std::string> arguments = {
        program,     "-hide_banner",
        "-loglevel", "error",
        "-nostats",  "-y",
        "-f",        "rawvideo",
        "-pix_fmt",  "rgb24",
        "-s",        std::to_string(width) + "x" + std::to_string(height),
        "-r",        format_number(fps, "%.17g"),
        "-i",        "-"};
    if (format == MovieFormat::mp4) {
        // The frames are sRGB, so the movie is BT.709: converted with its matrix to limited
        // range, and tagged so (without tags players guess, and ffmpeg's default conversion
        // is BT.601, which shifts colours). +faststart puts the index (moov) before the data,
        // so a browser starts playing before the whole file has arrived.
        constexpr std::pair<const char*, const char*> mp4_options[] = {
            {"-vf", "scale=out_color_matrix=bt709:out_range=tv,format=yuv420p"},
            {"-c:v", "libx264"},
            {"-pix_fmt", "yuv420p"},
            {"-preset", "veryfast"},
            {"-crf", "20"},
            {"-colorspace", "bt709"},
            {"-color_primaries", "bt709"},
            {"-color_trc", "bt709"},
            {"-color_range", "tv"},
            {"-movflags", "+faststart"},
            {"-f", "mp4"}};
        for (const auto& [option, value] : mp4_options) {
            arguments.emplace_back(option);
            arguments.emplace_back(value);
        }
    } else {
        // One pass: the palette is made from every frame, then applied to every frame.
        for (const char* argument :
             {"-vf", "split[frames][copy];[frames]palettegen[palette];[copy][palette]paletteuse",
              "-f", "gif"})
            arguments.emplace_back(argument);
    }
    arguments.push_back(output.string());
    return arguments;
}

} // namespace

MovieEncoder::MovieEncoder(fs::path target, int width, int height, double fps)
    : target_(std::move(target)), width_(width), height_(height) {
    const MovieFormat format = movie_format(target_);
    if (format == MovieFormat::mp4 && (width % 2 != 0 || height % 2 != 0))
        throw InputError(target_.string() + ": " + std::to_string(width) + "x" +
                         std::to_string(height) +
                         " is odd: H.264 in yuv420p needs an even width and height; allowed: "
                         "even sizes (--size or render.width, render.height), or a .gif");
    const std::string program = find_ffmpeg();
    check_output_file(target_, "-o");
    // Unique to this process, so two recordings of one target never write one file: the last
    // to finish wins, each movie complete.
    temporary_ = temporary_path(target_);
    temporary_cleanup_ = std::make_unique<AbortCleanup>(temporary_);

    // A dying ffmpeg closes the pipe; the write must then fail with EPIPE so the error can be
    // reported, instead of SIGPIPE killing hmps without a word.
    std::signal(SIGPIPE, SIG_IGN);

    std::FILE* log = std::tmpfile();
    if (!log)
        throw InputError(std::string("cannot make ffmpeg's log file: ") + std::strerror(errno));
    log_ = ::dup(::fileno(log));
    std::fclose(log); // the duplicate keeps the (already unlinked) file open
    int ends[2];
    if (log_ < 0 || ::pipe2(ends, O_CLOEXEC) != 0) {
        const std::string reason = std::strerror(errno);
        if (log_ >= 0) ::close(log_);
        throw InputError("cannot start ffmpeg: " + reason);
    }
    pipe_ = ends[1];

    const std::vector<std::string> arguments =
        ffmpeg_arguments(program, format, width, height, fps, temporary_);
    std::vector<char*> argv;
    for (const std::string& argument : arguments)
        argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, ends[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_, STDERR_FILENO);
    // Nothing else: a descriptor without close-on-exec (a server's socket, a caller's pipe)
    // held open by ffmpeg would keep a connection or a pipe alive until ffmpeg exits.
    posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
    // ffmpeg in a process group of its own: a terminal's Ctrl-C goes to hmps's group only, so
    // ffmpeg is not killed mid-file but closed by hmps after the last frame (interrupt.hpp).
    // The signals hmps ignores (SIGPIPE) or handles get their default action in ffmpeg.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int signal : {SIGPIPE, SIGINT, SIGTERM})
        sigaddset(&defaults, signal);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setpgroup(&attributes, 0);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
    const int spawned =
        ::posix_spawn(&child_, program.c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    ::close(ends[0]);
    if (spawned != 0) {
        child_ = -1;
        close_pipe();
        ::close(log_);
        throw InputError("cannot start " + program + ": " + std::strerror(spawned));
    }
    child_kill_ = std::make_unique<AbortKill>(child_);
}

MovieEncoder::~MovieEncoder() {
    if (child_ > 0) {
        close_pipe();
        ::kill(child_, SIGTERM);
        wait_for_ffmpeg();
        std::error_code ignored;
        fs::remove(temporary_, ignored);
    }
    if (log_ >= 0) ::close(log_);
}

void MovieEncoder::close_pipe() {
    if (pipe_ >= 0) ::close(pipe_);
    pipe_ = -1;
}

int MovieEncoder::wait_for_ffmpeg() {
    int status = 0;
    while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    child_kill_.reset();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string MovieEncoder::ffmpeg_message() const {
    std::string text;
    char buffer[4096];
    for (off_t offset = 0;;) {
        const ssize_t read = ::pread(log_, buffer, sizeof buffer, offset);
        if (read <= 0) break;
        text.append(buffer, static_cast<std::size_t>(read));
        offset += read;
    }
    // The last two lines: ffmpeg often ends with a generic line ("Error initializing output
    // stream 0:0 --") after the one with the reason ("...: No space left on device").
    std::string message;
    for (int lines = 0; lines < 2; ++lines) {
        while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
            text.pop_back();
        if (text.empty()) break;
        const std::size_t line_start = text.find_last_of("\r\n");
        const std::size_t begin = line_start == std::string::npos ? 0 : line_start + 1;
        std::string line = text.substr(begin);
        text.erase(begin);
        while (!line.empty() && (line.back() == '-' || line.back() == ' '))
            line.pop_back();
        if (!line.empty()) message = message.empty() ? line : line + "; " + message;
    }
    return message;
}

void MovieEncoder::fail(const std::string& what) {
    close_pipe();
    std::string reason = what;
    if (child_ > 0) {
        const int status = wait_for_ffmpeg();
        reason += status < 0 ? " (ffmpeg was killed by a signal)"
                             : " (ffmpeg exit status " + std::to_string(status) + ")";
    }
    const std::string message = ffmpeg_message();
    if (!message.empty()) reason += ": " + message;
    std::error_code ignored;
    fs::remove(temporary_, ignored);
    throw InputError(target_.string() + ": " + reason +
                     "; the earlier movie, if any, is left "
                     "untouched");
}

void MovieEncoder::write(const render::Image& frame) {
    if (frame.width != width_ || frame.height != height_)
        throw std::logic_error("movie frame " + std::to_string(frame.width) + "x" +
                               std::to_string(frame.height) + " differs from the movie size");
    if (pipe_ < 0) fail("the movie is already closed");
    const std::uint8_t* data = frame.rgb.data();
    std::size_t left = frame.rgb.size();
    while (left > 0) {
        const ssize_t written = ::write(pipe_, data, left);
        if (written < 0) {
            if (errno == EINTR) continue;
            fail(std::string("ffmpeg stopped reading frames: ") + std::strerror(errno));
        }
        data += written;
        left -= static_cast<std::size_t>(written);
    }
}

void MovieEncoder::finish() {
    if (child_ <= 0) fail("ffmpeg is not running");
    close_pipe(); // end of input: ffmpeg completes the file and exits
    const int status = wait_for_ffmpeg();
    if (status != 0)
        fail(status < 0 ? "ffmpeg was killed by a signal"
                        : "ffmpeg failed with exit status " + std::to_string(status));
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::error_code ignored;
        fs::remove(temporary_, ignored);
        throw InputError(target_.string() + ": cannot replace: " + reason);
    }
}

} // namespace hmps
