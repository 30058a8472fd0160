// A seeded scene-file fuzzer: mutations of the shipped scenes (deleted and duplicated lines,
// wrong types, huge, tiny, negative, NaN and infinite numbers, truncation, junk bytes), each
// run by the real hmps binary in a child process under a wall-time budget and an
// address-space cap. Every case must end in exit 0, 2 or 3 within its budget: never a signal,
// an internal error, a sanitizer report or a hang.
//
// HMPS_FUZZ_CASES (default 300) sets the number of cases, HMPS_FUZZ_SEED (default fixed) the
// seed; a failing case prints both, its index and the mutated file, so
//   HMPS_FUZZ_SEED=S HMPS_FUZZ_CASES=N ./build/hmps_tests "[fuzz]"
// reproduces it. Cases run two at a time. HMPS_FUZZ_EXECUTABLE runs another hmps binary (a
// sanitized one: build-san/hmps), and HMPS_FUZZ_ADDRESS_CAP_GB sets the cap (0: none, as an
// AddressSanitizer binary needs).
#include "app_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <regex>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace hmps::test;
namespace fs = std::filesystem;

namespace {

constexpr double case_budget_s = 20.0;
// A cap for the child's address space, far above what any unmutated scene needs: a mutation
// asking for more must be refused (exit 2) before it allocates. AddressSanitizer reserves
// terabytes of shadow address space, so under it the cap is left to its own allocator.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::uint64_t default_cap_gb = 0;
#else
constexpr std::uint64_t default_cap_gb = 4;
#endif

struct BaseScene {
    std::string name, text;
};

// The shipped scenes, every spacing four times coarser so that each case runs in well under
// a second unless a mutation makes it bigger.
std::vector<BaseScene> base_scenes() {
    std::vector<BaseScene> scenes;
    for (const char* folder : {"scenes", "scenes/benchmarks"})
        for (const fs::directory_entry& entry :
             fs::directory_iterator(fs::path(HMPS_SOURCE_DIR) / folder))
            if (entry.path().extension() == ".toml") {
                const std::string text = read_text(entry.path().string());
                std::string coarse;
                const std::regex spacing(R"(^(\s*spacing\s*=\s*)([0-9.eE+-]+))");
                std::size_t start = 0;
                while (start < text.size()) {
                    std::size_t end = text.find('\n', start);
                    end = end == std::string::npos ? text.size() : end + 1;
                    std::string line = text.substr(start, end - start);
                    std::smatch match;
                    if (std::regex_search(line, match, spacing))
                        line = match[1].str() + std::to_string(4 * std::stod(match[2].str())) +
                               match.suffix().str();
                    coarse += line;
                    start = end;
                }
                scenes.push_back({fs::relative(entry.path(), HMPS_SOURCE_DIR).string(), coarse});
            }
    std::sort(scenes.begin(), scenes.end(),
              [](const BaseScene& a, const BaseScene& b) { return a.name < b.name; });
    return scenes;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        end = end == std::string::npos ? text.size() : end + 1;
        lines.push_back(text.substr(start, end - start));
        start = end;
    }
    return lines;
}

std::string join(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines)
        text += line;
    return text;
}

class Mutator {
  public:
    explicit Mutator(std::uint64_t seed) : random_(seed) {}

    std::string mutate(std::string text) {
        const int count = pick(1, 3);
        for (int k = 0; k < count; ++k)
            text = mutate_once(text);
        return text;
    }

  private:
    int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random_); }
    template <class T, std::size_t N> const T& choose(const std::array<T, N>& values) {
        return values[static_cast<std::size_t>(pick(0, static_cast<int>(N) - 1))];
    }

    // The offsets of number tokens (outside comments), for number mutations.
    std::vector<std::pair<std::size_t, std::size_t>> numbers(const std::string& text) {
        static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
        std::vector<std::pair<std::size_t, std::size_t>> found;
        std::size_t line_start = 0;
        for (const std::string& line : split_lines(text)) {
            const std::string code = line.substr(0, line.find('#'));
            for (auto it = std::sregex_iterator(code.begin(), code.end(), number);
                 it != std::sregex_iterator(); ++it)
                found.emplace_back(line_start + static_cast<std::size_t>(it->position()),
                                   static_cast<std::size_t>(it->length()));
            line_start += line.size();
        }
        return found;
    }

    std::string mutate_once(const std::string& text) {
        static const std::array<const char*, 16> extreme_numbers = {"1e300",
                                                                    "-1e300",
                                                                    "1e30",
                                                                    "-1",
                                                                    "0",
                                                                    "-0.0",
                                                                    "nan",
                                                                    "inf",
                                                                    "-inf",
                                                                    "5e-324",
                                                                    "1e-300",
                                                                    "2147483648",
                                                                    "9223372036854775807",
                                                                    "1e12",
                                                                    "-1e12",
                                                                    "1e-9"};
        static const std::array<const char*, 8> wrong_types = {
            "\"text\"", "true", "[1, 2]", "{ a = 1 }", "[]", "1979-05-27", "[[1], [2]]", "\"\""};
        std::vector<std::string> lines = split_lines(text);
        if (lines.empty()) return text;
        const std::size_t line =
            static_cast<std::size_t>(pick(0, static_cast<int>(lines.size()) - 1));
        switch (pick(0, 6)) {
        case 0: // delete a line
            lines.erase(lines.begin() + static_cast<long>(line));
            return join(lines);
        case 1: // duplicate a line
            lines.insert(lines.begin() + static_cast<long>(line), lines[line]);
            return join(lines);
        case 2:
        case 3: { // an extreme number in place of one
            const auto found = numbers(text);
            if (found.empty()) return text;
            const auto [at, length] =
                found[static_cast<std::size_t>(pick(0, static_cast<int>(found.size()) - 1))];
            return text.substr(0, at) + choose(extreme_numbers) + text.substr(at + length);
        }
        case 4: { // a value of the wrong type
            const std::size_t equals = lines[line].find('=');
            if (equals == std::string::npos) return text;
            lines[line] = lines[line].substr(0, equals + 1) + " " + choose(wrong_types) + "\n";
            return join(lines);
        }
        case 5: // truncation
            return text.substr(0, static_cast<std::size_t>(pick(0, static_cast<int>(text.size()))));
        default: { // junk bytes
            std::string junk;
            for (int k = pick(1, 8); k > 0; --k)
                junk += static_cast<char>(pick(0, 255));
            const std::size_t at = static_cast<std::size_t>(pick(0, static_cast<int>(text.size())));
            return text.substr(0, at) + junk + text.substr(at);
        }
        }
    }

    std::mt19937_64 random_;
};

struct Case {
    int index = 0;
    std::string base, text;
    fs::path directory;
    pid_t pid = -1;
    std::chrono::steady_clock::time_point start;
};

bool is_static(const std::string& text) {
    static const std::regex static_line(R"((^|\n)\s*static\s*=\s*true)");
    return std::regex_search(text, static_line);
}

// Starts hmps run on the case's file in a child process: one OpenMP thread (cases run side
// by side), its address space capped, a tiny --until for scenes run in time. Everything the
// child needs is prepared before fork(), which then only redirects, caps and execs.
pid_t start_case(const Case& c, const std::string& executable, rlim_t address_space_cap) {
    const std::string file = (c.directory / "case.toml").string();
    write_text(file, c.text);
    std::vector<std::string> arguments = {
        executable, "run", file, "--out", (c.directory / "out").string(), "--quiet"};
    if (!is_static(c.text)) arguments.insert(arguments.end(), {"--until", "0.002"});
    std::vector<std::string> environment = {"OMP_NUM_THREADS=1", "OMP_WAIT_POLICY=passive"};
    for (char** variable = environ; *variable; ++variable)
        if (std::string(*variable).rfind("OMP_", 0) != 0) environment.emplace_back(*variable);
    std::vector<char*> argv, envp;
    for (std::string& argument : arguments)
        argv.push_back(argument.data());
    argv.push_back(nullptr);
    for (std::string& variable : environment)
        envp.push_back(variable.data());
    envp.push_back(nullptr);
    const std::string out = (c.directory / "stdout").string();
    const std::string err = (c.directory / "stderr").string();
    const pid_t pid = ::fork();
    if (pid != 0) return pid;
    const rlimit cap{address_space_cap, address_space_cap};
    ::setrlimit(RLIMIT_AS, &cap);
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(126);
    ::dup2(in_fd, STDIN_FILENO);
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
}

// "" when the case ended as it should, else what went wrong.
std::string verdict(const Case& c, int status, bool timed_out) {
    const std::string err = read_text((c.directory / "stderr").string());
    if (timed_out)
        return "no exit within " + std::to_string(case_budget_s) + " s (killed)\nstderr: " + err;
    if (WIFSIGNALED(status))
        return "killed by signal " + std::to_string(WTERMSIG(status)) + "\nstderr: " + err;
    const int code = WEXITSTATUS(status);
    if (code != 0 && code != 2 && code != 3)
        return "exit " + std::to_string(code) + "\nstderr: " + err;
    if (err.find("runtime error") != std::string::npos ||
        err.find("AddressSanitizer") != std::string::npos ||
        err.find("LeakSanitizer") != std::string::npos)
        return "a sanitizer report (exit " + std::to_string(code) + ")\nstderr: " + err;
    return "";
}

std::uint64_t environment_number(const char* name, std::uint64_t fallback) {
    const char* value = std::getenv(name);
    return value && *value ? std::strtoull(value, nullptr, 10) : fallback;
}

} // namespace

TEST_CASE("mutated scene files end in exit 0, 2 or 3 within their budget, never a crash or hang",
          "[fuzz]") {
    const std::uint64_t seed = environment_number("HMPS_FUZZ_SEED", 20261219);
    const int cases = static_cast<int>(environment_number("HMPS_FUZZ_CASES", 300));
    constexpr std::size_t workers = 2;
    const char* other = std::getenv("HMPS_FUZZ_EXECUTABLE");
    const std::string executable = other && *other ? other : HMPS_EXECUTABLE;
    const std::uint64_t cap_gb = environment_number("HMPS_FUZZ_ADDRESS_CAP_GB", default_cap_gb);
    const rlim_t address_space_cap = cap_gb == 0 ? RLIM_INFINITY : rlim_t{cap_gb} << 30;
    std::printf("scene fuzzer: seed %llu, %d cases (HMPS_FUZZ_SEED, HMPS_FUZZ_CASES) of %s\n",
                static_cast<unsigned long long>(seed), cases, executable.c_str());
    const std::vector<BaseScene> scenes = base_scenes();
    REQUIRE(scenes.size() >= 10);
    ScratchDirectory scratch;
    std::vector<Case> running;
    int next = 0, failures = 0, exits[4] = {0, 0, 0, 0};
    const auto started = std::chrono::steady_clock::now();
    while (next < cases || !running.empty()) {
        while (next < cases && running.size() < workers) {
            Case c;
            c.index = next++;
            // Each case's mutations come from its own seed: a case reproduces alone.
            Mutator mutator(seed * 1000003 + static_cast<std::uint64_t>(c.index));
            const BaseScene& base = scenes[static_cast<std::size_t>(c.index) % scenes.size()];
            c.base = base.name;
            c.text = mutator.mutate(base.text);
            c.directory = scratch.path() / std::to_string(c.index);
            fs::create_directories(c.directory);
            c.start = std::chrono::steady_clock::now();
            c.pid = start_case(c, executable, address_space_cap);
            REQUIRE(c.pid > 0);
            running.push_back(std::move(c));
        }
        ::usleep(2000);
        for (auto it = running.begin(); it != running.end();) {
            int status = 0;
            const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
            const bool timed_out = done == 0 && std::chrono::duration<double>(
                                                    std::chrono::steady_clock::now() - it->start)
                                                        .count() > case_budget_s;
            if (done == 0 && !timed_out) {
                ++it;
                continue;
            }
            if (timed_out) {
                ::kill(it->pid, SIGKILL);
                ::waitpid(it->pid, &status, 0);
            }
            const std::string problem = verdict(*it, status, timed_out);
            if (problem.empty()) {
                const int code = WEXITSTATUS(status);
                ++exits[code == 0 ? 0 : code == 2 ? 2 : 3];
            } else {
                ++failures;
                FAIL_CHECK("case " << it->index << " (HMPS_FUZZ_SEED=" << seed << ", a mutation of "
                                   << it->base << "): " << problem << "\n--- the mutated file ---\n"
                                   << it->text << "\n--- end ---");
            }
            std::error_code ignored;
            fs::remove_all(it->directory, ignored);
            it = running.erase(it);
        }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("scene fuzzer: %d cases in %.1f s: %d exit 0, %d exit 2, %d exit 3, %d failed\n",
                cases, wall, exits[0], exits[2], exits[3], failures);
    CHECK(failures == 0);
}
