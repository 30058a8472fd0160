// SIGINT and SIGTERM sent to a running hmps (the process alone, or its whole process group as a
// terminal's Ctrl-C does): `run`, `render` and `record` of scenes/cloth_drape.toml end at the
// end of a step with exit 128 + signal and leave complete outputs: a summary with status
// "interrupted" and the time reached, every timeseries row up to it, a movie ffprobe decodes
// to the frames up to it, a PNG folder numbered without gaps and without an earlier render's
// frames, a .pvd listing exactly the VTK files, and no temporary file. A second signal aborts
// at once and leaves no temporary and nothing half-written under a final name. Two writers of
// one output are refused or isolated. The cloth runs coarse (0.04 m, director hourglass
// control so that the coarse sheet stays stable) on one thread: a few seconds per run.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "app/png_frames.hpp"
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "app/session.hpp"

#include "engine/newton_static.hpp"
#include "engine/static_solve.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <functional>
#include <regex>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string cloth_drape = std::string(HMPS_SOURCE_DIR) + "/scenes/cloth_drape.toml";
constexpr double until = 3.0; // s of simulated time: far longer than any test waits
const std::string until_text = "3";
constexpr double fps = 30.0; // cloth_drape's render.fps, time_scale 1

std::vector<std::string> cloth_arguments(const std::string& command,
                                         std::vector<std::string> extra) {
    std::vector<std::string> arguments = {command,     cloth_drape,
                                          "--set",     "shell.spacing=0.04",
                                          "--set",     "model.director_hourglass=true",
                                          "--until",   until_text,
                                          "--threads", "1",
                                          "--quiet"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return arguments;
}

using Clock = std::chrono::steady_clock;
constexpr auto patience = std::chrono::seconds(60); // generous: the CI machine may be busy

// hmps as a child process in a process group of its own, so that a signal to the group
// reaches hmps (and whatever it started in that group) but not this test.
class Child {
  public:
    Child(const std::vector<std::string>& arguments, const ScratchDirectory& capture)
        : err_path_(capture.file("child_err")) {
        std::vector<std::string> argv_text = {HMPS_EXECUTABLE};
        argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
        std::vector<char*> argv;
        for (std::string& argument : argv_text)
            argv.push_back(argument.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, capture.file("child_out").c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawnattr_t attributes;
        posix_spawnattr_init(&attributes);
        posix_spawnattr_setpgroup(&attributes, 0);
        posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
        const int spawned =
            ::posix_spawn(&pid_, HMPS_EXECUTABLE, &actions, &attributes, argv.data(), environ);
        posix_spawnattr_destroy(&attributes);
        posix_spawn_file_actions_destroy(&actions);
        REQUIRE(spawned == 0);
    }
    ~Child() {
        if (pid_ > 0) {
            ::kill(-pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    pid_t pid() const { return pid_; }
    bool running() {
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
        pid_ = -1;
        status_ = status;
        return false;
    }
    // Waits until the condition holds while the child still runs; false if it ended first.
    bool wait_until(const std::function<bool()>& condition) {
        const auto deadline = Clock::now() + patience;
        while (Clock::now() < deadline) {
            if (condition()) return running();
            if (!running()) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        FAIL("the child did not reach the expected state in time");
        return false;
    }
    void signal(int number, bool whole_group) { ::kill(whole_group ? -pid_ : pid_, number); }
    // The exit code; FAILs when the child does not end in time or dies of a signal.
    int exit_code() {
        const auto deadline = Clock::now() + patience;
        while (running() && Clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        INFO(read_text(err_path_));
        REQUIRE(pid_ < 0);
        REQUIRE(WIFEXITED(status_));
        return WEXITSTATUS(status_);
    }
    std::string err() const { return read_text(err_path_); }

  private:
    pid_t pid_ = -1;
    int status_ = 0;
    std::string err_path_;
};

bool exists(const std::string& path) {
    std::error_code ignored;
    return fs::exists(path, ignored);
}

// Files anywhere under the directory whose name ends in ".tmp".
std::vector<std::string> temporaries(const fs::path& directory) {
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(directory))
        if (entry.path().extension() == ".tmp") found.push_back(entry.path().string());
    return found;
}

// The run's outputs after an interrupt: status, time reached and every timeseries row up to it.
// Returns the time reached.
double check_interrupted_run(const std::string& out) {
    const Json summary = parse_json(read_text(out + "/summary.json"));
    CHECK(summary["status"].string == "interrupted");
    const double reached = summary["time_reached"].number;
    CHECK(reached > 0.0);
    CHECK(reached < until);
    CHECK(summary["steps"].number > 0);
    const std::string csv = read_text(out + "/timeseries.csv");
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    const long columns = std::count(line.begin(), line.end(), ',') + 1;
    long rows = 0;
    double last_time = -1.0;
    while (std::getline(lines, line)) {
        CHECK(std::count(line.begin(), line.end(), ',') + 1 == columns); // complete rows
        const double time = std::stod(line.substr(0, line.find(',')));
        CHECK(time > last_time);
        last_time = time;
        ++rows;
    }
    // A row at t = 0 and one per output interval (until / 500) up to the time reached.
    const double interval = until / 500.0, dt = summary["dt"].number;
    CHECK(rows >= 2);
    CHECK(last_time <= reached * (1 + 1e-9)); // the csv holds 10 digits
    CHECK(reached - last_time < interval + 2 * dt);
    CHECK(rows == static_cast<long>(std::floor(last_time / interval + 0.5)) + 1);
    return reached;
}

// Frames up to the time reached: frame k shows t = k / fps, drawn once the run reached it.
long expected_frames(double reached) {
    return static_cast<long>(std::floor(reached * fps + 1e-6)) + 1;
}

// ffprobe's count of the decoded frames of the movie's video stream, -1 if it cannot read it.
long movie_frames(const std::string& movie) {
    const std::string command = "ffprobe -v error -count_frames -select_streams v:0 "
                                "-show_entries stream=nb_read_frames -of csv=p=0 " +
                                shell_quoted(movie) + " 2>&1";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe);
    char line[512] = {};
    const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
    const int status = ::pclose(pipe);
    INFO(line);
    long frames = -1;
    if (!read || status != 0 || std::sscanf(line, "%ld", &frames) != 1) return -1;
    return frames;
}

bool is_png(const std::string& path) {
    const std::string bytes = read_text(path);
    return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// The frame numbers in the folder; every file there is a frame.
std::vector<long> frame_numbers(const fs::path& folder) {
    static const std::regex name(R"(frame_(\d{6})\.png)");
    std::vector<long> numbers;
    for (const auto& entry : fs::directory_iterator(folder)) {
        std::smatch match;
        const std::string file = entry.path().filename().string();
        INFO(file);
        REQUIRE(std::regex_match(file, match, name));
        numbers.push_back(std::stol(match[1]));
    }
    std::sort(numbers.begin(), numbers.end());
    return numbers;
}

// The files the .pvd lists, in order.
std::vector<std::string> pvd_files(const std::string& pvd) {
    static const std::regex entry(R"(file="([^"]+)\")");
    const std::string text = read_text(pvd);
    std::vector<std::string> files;
    for (std::sregex_iterator it(text.begin(), text.end(), entry), end; it != end; ++it)
        files.push_back((*it)[1]);
    return files;
}

std::string signal_name(int number) {
    return number == SIGINT ? "SIGINT" : "SIGTERM";
}

// An earlier, longer render's 200 frames and VTK files in the folders a new render writes.
void write_earlier_render(const fs::path& frames, const std::string& vtk) {
    fs::create_directories(frames);
    fs::create_directories(vtk);
    for (long k = 0; k < 200; ++k) {
        write_text((frames / frame_file_name(k)).string(), "an earlier frame");
        char name[64];
        std::snprintf(name, sizeof name, "/cloth_drape_%06ld.vtp", k);
        write_text(vtk + name, "an earlier VTK file");
    }
}

} // namespace

TEST_CASE("an interrupted hmps run writes its summary and timeseries up to the time reached",
          "[interrupt][cli]") {
    for (const auto& [number, whole_group] : {std::pair{SIGINT, true}, std::pair{SIGTERM, false}}) {
        DYNAMIC_SECTION(signal_name(number) << (whole_group ? " to the group" : " to hmps")) {
            ScratchDirectory directory;
            const std::string out = directory.file("out");
            Child child(cloth_arguments("run", {"--out", out}), directory);
            // The output folder is made once the model is built, just before stepping.
            REQUIRE(child.wait_until([&] { return exists(out); }));
            std::this_thread::sleep_for(std::chrono::seconds(1));
            child.signal(number, whole_group);
            CHECK(child.exit_code() == 128 + number);
            CHECK_THAT(child.err(), Contains("stopped by " + signal_name(number)) &&
                                        Contains("outputs written up to there"));
            check_interrupted_run(out);
            CHECK(temporaries(directory.path()).empty());
        }
    }
}

TEST_CASE("an interrupted render keeps a gapless frame folder without an earlier render's frames "
          "and a .pvd of exactly the VTK files written",
          "[interrupt][cli][render]") {
    for (const auto& [number, whole_group] : {std::pair{SIGTERM, true}, std::pair{SIGINT, false}}) {
        DYNAMIC_SECTION(signal_name(number) << (whole_group ? " to the group" : " to hmps")) {
            ScratchDirectory directory;
            const fs::path frames = directory.path() / "frames";
            const std::string vtk = directory.file("vtk");
            write_earlier_render(frames, vtk);
            const std::string out = directory.file("out");
            Child child(cloth_arguments("render", {"--frames", frames.string(), "--size", "96x64",
                                                   "--vtk", vtk, "--out", out}),
                        directory);
            REQUIRE(
                child.wait_until([&] { return is_png((frames / frame_file_name(3)).string()); }));
            child.signal(number, whole_group);
            CHECK(child.exit_code() == 128 + number);
            const double reached = check_interrupted_run(out);
            const std::vector<long> numbers = frame_numbers(frames);
            REQUIRE(numbers.size() >= 4);
            for (std::size_t k = 0; k < numbers.size(); ++k) {
                CHECK(numbers[k] == static_cast<long>(k)); // no gap, nothing past the last
                CHECK(is_png((frames / frame_file_name(static_cast<long>(k))).string()));
            }
            CHECK(std::abs(static_cast<long>(numbers.size()) - expected_frames(reached)) <= 1);
            // Every VTK file is listed, and every listed file exists.
            const std::vector<std::string> listed = pvd_files(vtk + "/cloth_drape.pvd");
            std::vector<std::string> written;
            for (const auto& entry : fs::directory_iterator(vtk))
                if (entry.path().extension() == ".vtp")
                    written.push_back(entry.path().filename().string());
            std::sort(written.begin(), written.end());
            CHECK(listed == written);
            CHECK(listed.size() >= 4);
            CHECK(temporaries(directory.path()).empty());
        }
    }
}

TEST_CASE("an interrupted record closes a movie of every frame up to the time reached",
          "[interrupt][cli][movie]") {
    for (const auto& [number, whole_group] :
         {std::pair{SIGINT, true}, std::pair{SIGTERM, false}, std::pair{SIGINT, false}}) {
        DYNAMIC_SECTION(signal_name(number) << (whole_group ? " to the group" : " to hmps")) {
            ScratchDirectory directory;
            const std::string movie = directory.file("cloth.mp4");
            const std::string out = directory.file("out");
            Child child(cloth_arguments("record", {"-o", movie, "--size", "96x64", "--out", out}),
                        directory);
            // ffmpeg's temporary exists from the start; a second in, frames have gone in.
            REQUIRE(child.wait_until([&] { return !temporaries(directory.path()).empty(); }));
            std::this_thread::sleep_for(std::chrono::seconds(1));
            child.signal(number, whole_group);
            CHECK(child.exit_code() == 128 + number);
            const double reached = check_interrupted_run(out);
            const long frames = movie_frames(movie);
            CHECK(frames >= 2);
            CHECK(std::abs(frames - expected_frames(reached)) <= 1);
            CHECK(temporaries(directory.path()).empty());
        }
    }
}

TEST_CASE("a second signal aborts at once, leaving no temporary and the earlier movie intact",
          "[interrupt][cli][movie]") {
    ScratchDirectory directory;
    // An ffmpeg that takes the frames and then hangs instead of exiting at the end of its
    // input: the clean stop after the first signal waits for it, so the second one is
    // certain to come while the movie is still a temporary. Two signals sent at once would
    // merge into one (a pending signal is not queued twice).
    const std::string fake = directory.file("ffmpeg");
    write_text(fake, "#!/bin/sh\nfor last; do :; done\ncat >\"$last\"\nexec sleep 60\n");
    REQUIRE(::chmod(fake.c_str(), 0755) == 0);
    REQUIRE(::setenv("HMPS_FFMPEG", fake.c_str(), 1) == 0);
    const std::string movie = directory.file("cloth.mp4");
    write_text(movie, "an earlier movie");
    const std::string out = directory.file("out");
    Child child(cloth_arguments("record", {"-o", movie, "--size", "96x64", "--out", out}),
                directory);
    ::unsetenv("HMPS_FFMPEG");
    REQUIRE(child.wait_until([&] { return !temporaries(directory.path()).empty(); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    child.signal(SIGINT, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    CHECK(child.running()); // waiting for the hanging ffmpeg
    const auto start = Clock::now();
    child.signal(SIGINT, true);
    CHECK(child.exit_code() == 130);
    CHECK(Clock::now() - start < std::chrono::seconds(10)); // at once, not after ffmpeg's 60 s
    CHECK_THAT(child.err(), Contains("aborted by a second signal"));
    CHECK(read_text(movie) == "an earlier movie");
    CHECK(temporaries(directory.path()).empty());
    // Nothing half-written under a final name: a summary, if any, is a complete one.
    if (exists(out + "/summary.json")) CHECK_NOTHROW(parse_json(read_text(out + "/summary.json")));
}

TEST_CASE("a second render into a frame folder being written is refused naming the writer",
          "[interrupt][cli][render][errors]") {
    ScratchDirectory directory;
    const std::string frames = directory.file("frames");
    Child first(cloth_arguments("render", {"--frames", frames, "--size", "96x64", "--out",
                                           directory.file("out1")}),
                directory);
    REQUIRE(first.wait_until([&] { return exists(frames + "/" + frame_file_name(1)); }));
    const CommandResult second = run_hmps(cloth_arguments(
        "render", {"--frames", frames, "--size", "96x64", "--out", directory.file("out2")}));
    CHECK(second.exit_code == 2);
    CHECK_THAT(second.err,
               Contains("--frames " + frames) &&
                   Contains("is being written by process " + std::to_string(first.pid())));
    CHECK(std::count(second.err.begin(), second.err.end(), '\n') == 1);
    CHECK_FALSE(exists(directory.file("out2") + "/summary.json"));
    first.signal(SIGINT, false);
    CHECK(first.exit_code() == 130);
    const std::vector<long> numbers = frame_numbers(frames);
    for (std::size_t k = 0; k < numbers.size(); ++k)
        CHECK(numbers[k] == static_cast<long>(k));
    // Free again once the first render ended.
    CHECK(run_hmps(cloth_arguments("render", {"--frames", frames, "--size", "16x16", "--until",
                                              "0.05", "--out", directory.file("out2")}))
              .exit_code == 0);
}

TEST_CASE("two recordings of one movie each write their own temporary; the last complete one "
          "wins",
          "[interrupt][cli][movie]") {
    ScratchDirectory directory;
    const std::string movie = directory.file("cloth.mp4");
    const auto record = [&](const std::string& until_time, const std::string& out) {
        return cloth_arguments("record", {"-o", movie, "--size", "96x64", "--until", until_time,
                                          "--out", directory.file(out)});
    };
    Child longer(record("0.6", "a"), directory);
    REQUIRE(longer.wait_until([&] { return !temporaries(directory.path()).empty(); }));
    const CommandResult shorter = run_hmps(record("0.3", "b"));
    CHECK(shorter.exit_code == 0);
    CHECK(longer.exit_code() == 0);
    // Either movie, complete: 0.3 s or 0.6 s at 30 fps, both ends included.
    const long frames = movie_frames(movie);
    CHECK((frames == 10 || frames == 19));
    CHECK(temporaries(directory.path()).empty());
}

TEST_CASE("temporary names are unique per process and call", "[interrupt][output]") {
    const fs::path first = temporary_path("dir/summary.json");
    const fs::path second = temporary_path("dir/summary.json");
    CHECK(first != second);
    CHECK(first.parent_path() == "dir");
    CHECK_THAT(first.filename().string(),
               Contains("summary.json." + std::to_string(::getpid()) + "."));
    CHECK(first.extension() == ".tmp");
}

TEST_CASE("an abort by a second signal unlinks the registered temporaries and kills the "
          "registered child",
          "[interrupt]") {
    ScratchDirectory directory;
    const std::string registered = directory.file("movie.mp4.1.tmp");
    const std::string released = directory.file("summary.json.2.tmp");
    const std::string sleeper_file = directory.file("sleeper");
    const pid_t process = ::fork();
    REQUIRE(process >= 0);
    if (process == 0) {
        // Only async-signal-safe calls and atomics here, as in any child of a forked process.
        install_interrupt_handlers();
        const pid_t sleeper = ::fork();
        if (sleeper == 0) {
            ::pause();
            ::_exit(0);
        }
        const std::string pid_text = std::to_string(sleeper);
        const int pid_file = ::open(sleeper_file.c_str(), O_WRONLY | O_CREAT, 0644);
        if (::write(pid_file, pid_text.data(), pid_text.size()) < 0) ::_exit(3);
        ::close(pid_file);
        AbortKill kill_sleeper(sleeper);
        AbortCleanup cleanup(registered);
        { AbortCleanup done(released); }
        for (const std::string* path : {&registered, &released})
            ::close(::open(path->c_str(), O_WRONLY | O_CREAT, 0644));
        ::raise(SIGINT); // the first: a request, polled by the run
        if (!interrupt_requested()) ::_exit(1);
        ::raise(SIGINT); // the second: abort
        ::_exit(2);
    }
    int status = 0;
    REQUIRE(::waitpid(process, &status, 0) == process);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK_FALSE(exists(registered));
    CHECK(exists(released)); // renamed into place, say: no longer the abort's to remove
    // The sleeper is gone, or a zombie no one reaps: killed either way.
    const std::string proc = "/proc/" + read_text(sleeper_file) + "/stat";
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    const auto alive = [&] {
        if (!exists(proc)) return false;
        const std::string stat = read_text(proc);
        return stat.substr(stat.rfind(')') + 2, 1) != "Z";
    };
    while (alive() && Clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    CHECK_FALSE(alive());
}

TEST_CASE("Run stops between chunks of steps once an interrupt was requested",
          "[interrupt][session]") {
    clear_interrupt();
    Session session(cloth_drape, {"shell.spacing=0.1", "model.director_hourglass=true"});
    session.step(5);
    request_interrupt(SIGTERM);
    CHECK_THROWS_AS(session.step(5), Interrupted);
    CHECK(session.steps() == 5); // the state at the end of the last step, recorded
    CHECK(session.summary().interrupted);
    CHECK(interrupted_exit_code() == 143);
    clear_interrupt();
    session.step(5);
    CHECK(session.steps() == 10);
    CHECK_FALSE(session.summary().interrupted);
}

TEST_CASE("the static solvers stop at the next iteration when asked", "[interrupt][static]") {
    ScratchDirectory directory;
    write_text(directory.file("beam.toml"), static_beam_scene);
    const Scene scene = load_scene(directory.file("beam.toml"), {});
    for (bool newton : {true, false}) {
        DYNAMIC_SECTION((newton ? "Newton" : "relaxation")) {
            Setup setup = build_setup(scene);
            StaticSettings settings;
            settings.tolerance = 1e-12;
            int polls = 0;
            settings.stop_requested = [&] { return ++polls > 0; };
            const StaticResult result = newton
                                            ? newton_to_static(setup.model, setup.state, settings)
                                            : relax_to_static(setup.model, setup.state, settings);
            CHECK(result.stopped);
            CHECK_FALSE(result.converged);
            CHECK(polls == 1);
            // Newton: before the first iteration; relaxation: at the first residual check.
            CHECK(result.steps == (newton ? 0 : 10));
        }
    }
}

TEST_CASE("an interrupted snapshot writes no picture and leaves no temporary",
          "[interrupt][cli][render]") {
    ScratchDirectory directory;
    const std::string image = directory.file("late.png");
    std::vector<std::string> arguments =
        cloth_arguments("snapshot", {"--time", "2.5", "-o", image});
    // snapshot takes no --until: the time is its end.
    const auto until_flag = std::find(arguments.begin(), arguments.end(), "--until");
    arguments.erase(until_flag, until_flag + 2);
    Child child(arguments, directory);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    REQUIRE(child.running());
    child.signal(SIGTERM, false);
    CHECK(child.exit_code() == 143);
    CHECK_THAT(child.err(), Contains("stopped by SIGTERM") && Contains("nothing written"));
    CHECK_FALSE(exists(image));
    CHECK(temporaries(directory.path()).empty());
}

TEST_CASE("an interrupted static solve writes its outputs with status interrupted",
          "[interrupt][cli][static]") {
    ScratchDirectory directory;
    // The relaxation of a fine, thin beam to a tight tolerance takes far longer than the test.
    std::string scene = replaced(static_beam_scene, "static = true",
                                 "static = true\n[static]\nmethod = \"relaxation\"\n"
                                 "tolerance = 1e-12\nmax_iterations = 100000000");
    scene = replaced(scene, "spacing = 0.2", "spacing = 0.02");
    scene = replaced(scene, "thickness = 0.4", "thickness = 0.01");
    write_text(directory.file("beam.toml"), scene);
    const std::string out = directory.file("out"), vtk = directory.file("vtk");
    Child child({"run", directory.file("beam.toml"), "--out", out, "--vtk", vtk, "--quiet"},
                directory);
    REQUIRE(child.wait_until([&] { return exists(vtk + "/beam_000000.vtp"); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    child.signal(SIGINT, true);
    CHECK(child.exit_code() == 130);
    const Json summary = parse_json(read_text(out + "/summary.json"));
    CHECK(summary["status"].string == "interrupted");
    CHECK_FALSE(summary["static"]["converged"].boolean);
    CHECK(summary["static"]["iterations"].number > 0);
    // The reference and the state reached, both listed.
    CHECK(pvd_files(vtk + "/beam.pvd") ==
          std::vector<std::string>{"beam_000000.vtp", "beam_000001.vtp"});
    CHECK(temporaries(directory.path()).empty());
}

TEST_CASE("a render aborted by a second signal keeps a gapless frame folder and VTK series",
          "[interrupt][cli][render]") {
    ScratchDirectory directory;
    const fs::path frames = directory.path() / "frames";
    const std::string vtk = directory.file("vtk");
    write_earlier_render(frames, vtk);
    // Large frames: after the first signal the queued ones take long to encode, so the second
    // signal comes while the clean stop is still under way.
    Child child(cloth_arguments("render", {"--frames", frames.string(), "--size", "2048x2048",
                                           "--vtk", vtk, "--out", directory.file("out")}),
                directory);
    REQUIRE(child.wait_until([&] { return is_png((frames / frame_file_name(2)).string()); }));
    child.signal(SIGINT, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    child.signal(SIGINT, true);
    CHECK(child.exit_code() == 130);
    CHECK_THAT(child.err(), Contains("aborted by a second signal"));
    const std::vector<long> numbers = frame_numbers(frames);
    REQUIRE(numbers.size() >= 3);
    for (std::size_t k = 0; k < numbers.size(); ++k) {
        CHECK(numbers[k] == static_cast<long>(k));
        CHECK(is_png((frames / frame_file_name(static_cast<long>(k))).string()));
    }
    std::vector<std::string> written;
    for (const auto& entry : fs::directory_iterator(vtk))
        if (entry.path().extension() == ".vtp") written.push_back(entry.path().filename().string());
    std::sort(written.begin(), written.end());
    CHECK(pvd_files(vtk + "/cloth_drape.pvd") == written);
    CHECK(temporaries(directory.path()).empty());
}
