// The OpenMP policy hmps sets for itself: a short barrier spin unless the user's environment
// chose one, reported in summary.json, and one thread for a run too small to split.
#include "app/openmp_environment.hpp"
#include "app_test_support.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

using namespace hmps;
using namespace hmps::test;

namespace {

const std::string cantilever = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

// summary.json of `hmps run` of the cantilever to t = 0.5 s, with the environment prefix env
// (an `env` command line) and the extra arguments.
Json run_cantilever(const ScratchDirectory& directory, const std::string& env,
                    const std::string& extra = "") {
    const std::string command = env + " " + shell_quoted(HMPS_EXECUTABLE) + " run " +
                                shell_quoted(cantilever) + " --until 0.5 --quiet --out " +
                                shell_quoted(directory.file("out")) + " " + extra +
                                " >/dev/null 2>&1 </dev/null";
    REQUIRE(std::system(command.c_str()) == 0);
    return parse_json(read_text(directory.file("out/summary.json")));
}

} // namespace

TEST_CASE("hmps spins briefly at its barriers unless the environment says otherwise, and says "
          "which in summary.json",
          "[cli][threads]") {
    ScratchDirectory directory;
    const std::string clean = "env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY";
    CHECK(run_cantilever(directory, clean)["barrier_wait"].string ==
          std::string("GOMP_SPINCOUNT=") + barrier_spin_count);
    CHECK(run_cantilever(directory, clean + " OMP_WAIT_POLICY=passive")["barrier_wait"].string ==
          "OMP_WAIT_POLICY=passive");
    CHECK(run_cantilever(directory, clean + " GOMP_SPINCOUNT=7")["barrier_wait"].string ==
          "GOMP_SPINCOUNT=7");
}

TEST_CASE("only a command that may step on several threads starts itself again", "[cli][threads]") {
    const auto may = [](std::vector<std::string> words) {
        std::vector<char*> argv;
        for (std::string& word : words)
            argv.push_back(word.data());
        return may_use_threads(static_cast<int>(argv.size()), argv.data());
    };
    CHECK(may({"hmps", "run", "scene.toml"}));
    CHECK(may({"hmps", "serve", "scene.toml", "--threads", "2"}));
    CHECK_FALSE(may({"hmps", "serve", "scene.toml"}));
    CHECK(may({"hmps", "record", "scene.toml", "-o", "a.mp4", "--threads", "2"}));
    CHECK(may({"hmps", "render", "scene.toml", "--threads=3"}));
    CHECK_FALSE(may({"hmps", "record", "scene.toml", "-o", "a.mp4"}));
    CHECK_FALSE(may({"hmps", "snapshot", "scene.toml", "--threads", "1"}));
    CHECK_FALSE(may({"hmps", "--version"}));
    CHECK_FALSE(may({"hmps", "render", "--threads"}));
}

TEST_CASE("the thread default picks one thread for the 961-master cantilever, and --threads "
          "overrides it",
          "[cli][threads]") {
    ScratchDirectory directory;
    const Json summary = run_cantilever(directory, "env OMP_NUM_THREADS=2");
    CHECK(summary["masters"].number == 961);
    CHECK(summary["threads"].number == 1);
    CHECK(run_cantilever(directory, "env", "--threads 2")["threads"].number == 2);
}
