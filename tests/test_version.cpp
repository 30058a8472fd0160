// `hmps --version` and summary.json name the release and the git commit the program was built
// from (embedded at build time by cmake/version.cmake).
#include "cli_test_support.hpp"

#include "app/version.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <regex>

using namespace hmps;
using namespace hmps::test;

namespace {

// Whether `git` knows the commit in the source tree (false without git or a checkout).
bool git_has_commit(const std::string& hash) {
    const std::string command = "git -C " + shell_quoted(HMPS_SOURCE_DIR) + " cat-file -e " +
                                shell_quoted(hash + "^{commit}") + " 2>/dev/null";
    return std::system(command.c_str()) == 0;
}

bool git_checkout() {
    const std::string command =
        "git -C " + shell_quoted(HMPS_SOURCE_DIR) + " rev-parse --git-dir >/dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

// The version and the commit `hmps --version` prints (the executable's own, which a build
// of the hmps target alone may have made later than this test program).
struct Printed {
    std::string version, commit;
};

Printed printed_version() {
    const CommandResult result = run_hmps({"--version"});
    REQUIRE(result.exit_code == 0);
    const std::regex format(R"(hmps (\d+\.\d+\.\d+) \(commit ([0-9A-Za-z._-]+)\)\n)");
    std::smatch parts;
    INFO(result.out);
    REQUIRE(std::regex_match(result.out, parts, format));
    return {parts[1], parts[2]};
}

} // namespace

TEST_CASE("hmps --version prints the version and the commit on one line", "[cli][version]") {
    const CommandResult result = run_hmps({"--version"});
    CHECK(result.exit_code == 0);
    CHECK(result.err.empty());
    const Printed printed = printed_version();
    CHECK(printed.version == std::string(build_version()));
    CHECK(run_hmps({"version"}).out == result.out);
    // The same line from the library the tests link.
    CHECK(version_line() ==
          "hmps " + std::string(build_version()) + " (commit " + std::string(build_commit()) + ")");
}

TEST_CASE("the embedded commit is the source tree's, or unknown outside a checkout",
          "[cli][version]") {
    const std::string commit = printed_version().commit;
    if (!git_checkout()) {
        CHECK(commit == "unknown");
        return;
    }
    // `git describe --always --dirty`: a hash (after TAG-N-g when tagged), "-dirty" for
    // uncommitted changes.
    const std::regex described(R"((?:.+-g)?([0-9a-f]{7,40})(-dirty)?)");
    std::smatch parts;
    REQUIRE(std::regex_match(commit, parts, described));
    CHECK(git_has_commit(parts[1]));
}

TEST_CASE("hmps --version takes no arguments", "[cli][version][errors]") {
    const CommandResult result = run_hmps({"--version", "now"});
    check_one_line_error(result);
    CHECK_THAT(result.err, Catch::Matchers::Contains("--version: unexpected argument \"now\""));
}

TEST_CASE("summary.json carries the version and the commit", "[cli][version]") {
    const ScratchDirectory out;
    const CommandResult result = run_hmps({"run", cantilever_path, "--set", "shell.spacing=2",
                                           "--until", "0.1", "--out", out.file("run"), "--quiet"});
    REQUIRE(result.exit_code == 0);
    const Json summary = parse_json(read_text(out.file("run/summary.json")));
    const Printed printed = printed_version();
    CHECK(summary["version"].string == printed.version);
    CHECK(summary["commit"].string == printed.commit);
}
