// `hmps record` end to end: MP4 and GIF movies decoded by ffprobe to the expected frame count
// and size, and the failures (odd size, missing or dying ffmpeg) that must leave an earlier
// movie untouched. Short, coarse and small so each test takes a fraction of a second.
#include "app_test_support.hpp"

#include "app/movie_encoder.hpp"

#include <catch2/catch.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

struct VideoStream {
    int width = 0, height = 0;
    long frames = 0;
};

// ffprobe decodes every frame of the first video stream and counts them.
VideoStream probe(const std::string& movie) {
    const std::string command = "ffprobe -v error -count_frames -select_streams v:0 "
                                "-show_entries stream=width,height,nb_read_frames -of csv=p=0 " +
                                shell_quoted(movie);
    std::FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe);
    char line[256] = {};
    const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
    ::pclose(pipe);
    REQUIRE(read);
    VideoStream stream;
    REQUIRE(std::sscanf(line, "%d,%d,%ld", &stream.width, &stream.height, &stream.frames) == 3);
    return stream;
}

// Sets an environment variable for this test (ctest runs each test case in its own process;
// the hmps child inherits it).
class EnvironmentVariable {
  public:
    EnvironmentVariable(const char* name, const std::string& value) : name_(name) {
        ::setenv(name, value.c_str(), 1);
    }
    ~EnvironmentVariable() { ::unsetenv(name_); }
    EnvironmentVariable(const EnvironmentVariable&) = delete;
    EnvironmentVariable& operator=(const EnvironmentVariable&) = delete;

  private:
    const char* name_;
};

CommandResult short_record(const ScratchDirectory& directory, const std::string& movie,
                           std::vector<std::string> extra = {}) {
    std::vector<std::string> arguments = {"record",  cantilever_path,
                                          "-o",      movie,
                                          "--set",   "shell.spacing=1",
                                          "--set",   "render.samples=1",
                                          "--until", "1",
                                          "--size",  "320x180",
                                          "--fps",   "10",
                                          "--out",   directory.file("out"),
                                          "--quiet"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run_hmps(arguments);
}

void check_one_line_error(const CommandResult& result) {
    INFO(result.err);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.err, StartsWith("hmps: error: "));
    CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
}

// Files ending in ".tmp" in the directory of the file.
long temporaries_beside(const std::string& file) {
    long count = 0;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(file).parent_path()))
        count += entry.path().extension() == ".tmp";
    return count;
}

// An earlier movie, and a check that a failed record left it as it was.
class EarlierMovie {
  public:
    explicit EarlierMovie(std::string path) : path_(std::move(path)) {
        write_text(path_, content_);
    }
    void check_untouched() const {
        CHECK(read_text(path_) == content_);
        CHECK(temporaries_beside(path_) == 0);
    }

  private:
    std::string path_;
    std::string content_ = "an earlier movie";
};

} // namespace

TEST_CASE("hmps record makes an MP4 with one frame per frame time", "[movie]") {
    ScratchDirectory directory;
    const std::string movie = directory.file("movies/cantilever.mp4");
    const CommandResult result = short_record(directory, movie);
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    const VideoStream stream = probe(movie);
    CHECK(stream.width == 320);
    CHECK(stream.height == 180);
    CHECK(stream.frames == 11); // t = 0, 0.1, ..., 1.0
    CHECK(temporaries_beside(movie) == 0);
    // The run outputs, as `hmps run` writes them.
    CHECK(parse_json(read_text(directory.file("out/summary.json")))["status"].string == "ok");
}

TEST_CASE("hmps record makes a GIF, any size", "[movie]") {
    ScratchDirectory directory;
    const std::string movie = directory.file("cantilever.gif");
    const CommandResult result =
        short_record(directory, movie, {"--size", "81x45", "--time-scale", "2"});
    INFO(result.err);
    REQUIRE(result.exit_code == 0);
    const VideoStream stream = probe(movie);
    CHECK(stream.width == 81);
    CHECK(stream.height == 45);
    CHECK(stream.frames == 6); // t = 0, 0.2, ..., 1.0
}

TEST_CASE("an odd size for an MP4 is rejected before the run", "[movie][errors]") {
    ScratchDirectory directory;
    const EarlierMovie earlier(directory.file("m.mp4"));
    const CommandResult result =
        short_record(directory, directory.file("m.mp4"), {"--size", "321x180"});
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("321x180") && Contains("even"));
    CHECK_FALSE(std::filesystem::exists(directory.file("out/summary.json")));
    earlier.check_untouched();
}

TEST_CASE("a missing ffmpeg is a clear error and leaves the earlier movie", "[movie][errors]") {
    ScratchDirectory directory;
    const EarlierMovie earlier(directory.file("m.mp4"));
    const EnvironmentVariable missing("HMPS_FFMPEG", "/nonexistent");
    const CommandResult result = short_record(directory, directory.file("m.mp4"));
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("ffmpeg not found") && Contains("/nonexistent"));
    earlier.check_untouched();
}

TEST_CASE("an ffmpeg that dies gives its message, and the earlier movie survives",
          "[movie][errors]") {
    ScratchDirectory directory;
    // Reads part of the first frame, complains and exits, as ffmpeg does on a full disk.
    const std::string fake = directory.file("ffmpeg");
    write_text(fake, "#!/bin/sh\nhead -c 1000 >/dev/null\necho 'No space left on device' >&2\n"
                     "exit 1\n");
    REQUIRE(::chmod(fake.c_str(), 0755) == 0);
    const EarlierMovie earlier(directory.file("m.mp4"));
    const EnvironmentVariable dying("HMPS_FFMPEG", fake);
    const CommandResult result = short_record(directory, directory.file("m.mp4"));
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("ffmpeg") && Contains("No space left on device") &&
                               Contains("left untouched"));
    earlier.check_untouched();
}

TEST_CASE("a numerical failure during record keeps the movie up to it and exits 3", "[movie]") {
    ScratchDirectory directory;
    const std::string movie = directory.file("failed.mp4");
    const CommandResult result = short_record(
        directory, movie, {"--set", "model.theta_max=0.01", "--set", "initial.amplitude=1"});
    CHECK(result.exit_code == 3);
    CHECK_THAT(result.err, StartsWith("hmps: numerical failure: "));
    const VideoStream stream = probe(movie);
    CHECK(stream.frames >= 1);
    CHECK(stream.frames < 11);
}

TEST_CASE("a movie target that is a directory is refused before the run", "[movie][errors]") {
    ScratchDirectory directory;
    const std::string movie = directory.file("m.mp4");
    std::filesystem::create_directory(movie);
    const CommandResult result = short_record(directory, movie);
    check_one_line_error(result);
    CHECK_THAT(result.err, Contains("-o " + movie) && Contains(std::strerror(EISDIR)));
    CHECK(std::filesystem::is_directory(movie));
    CHECK_FALSE(std::filesystem::exists(directory.file("out/summary.json")));
}

TEST_CASE("ffmpeg inherits no descriptor above 2", "[movie]") {
    // A pipe made without close-on-exec, as Asio makes its sockets: if ffmpeg inherited its
    // write end, the read end would see no end of file until ffmpeg exits.
    ScratchDirectory directory;
    const std::string fake = directory.file("ffmpeg");
    write_text(fake, "#!/bin/sh\ncat >/dev/null\n"); // reads its input until the movie ends
    REQUIRE(::chmod(fake.c_str(), 0755) == 0);
    const EnvironmentVariable reading("HMPS_FFMPEG", fake);
    int ends[2];
    REQUIRE(::pipe(ends) == 0);
    {
        MovieEncoder encoder(directory.file("m.mp4"), 32, 32, 10.0);
        ::close(ends[1]);
        pollfd read_end{ends[0], POLLIN, 0};
        REQUIRE(::poll(&read_end, 1, 5000) == 1); // 5 s: only an inherited end waits that long
        char byte;
        CHECK(::read(ends[0], &byte, 1) == 0); // end of file while ffmpeg still runs
    }
    ::close(ends[0]);
}
