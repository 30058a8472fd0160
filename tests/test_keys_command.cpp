// `hmps keys [PATTERN]`, `hmps keys --help` and `hmps run --replay FILE` on the command line.
#include "app_test_support.hpp"

#include "app/cli.hpp"
#include "app/errors.hpp"
#include "app/parameters.hpp"

#include <catch2/catch.hpp>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

namespace {

// The key column of every table row in the Markdown.
std::vector<std::string> listed_keys(const std::string& markdown) {
    std::vector<std::string> keys;
    std::size_t at = 0;
    while ((at = markdown.find("\n| `", at)) != std::string::npos) {
        const std::size_t start = at + 4, end = markdown.find('`', start);
        keys.push_back(markdown.substr(start, end - start));
        at = end;
    }
    return keys;
}

} // namespace

TEST_CASE("hmps keys PATTERN lists only the keys that contain or match it", "[cli][docs]") {
    const CommandResult damping = run_hmps({"keys", "damping"});
    REQUIRE(damping.exit_code == 0);
    CHECK(damping.out == keys_markdown("damping"));
    CHECK(listed_keys(damping.out) ==
          std::vector<std::string>{"damping.mass", "damping.strain_rate", "damping.start"});
    CHECK_THAT(damping.out, Contains("| Takes effect |") && Contains("| live |"));

    // A glob matches whole names; entry keys are named by their array.
    CHECK(listed_keys(keys_markdown("*.friction")) == std::vector<std::string>{"contact.friction"});
    const std::vector<std::string> ramps = listed_keys(keys_markdown("load.ramp*"));
    CHECK(ramps == std::vector<std::string>{"ramp", "ramp.start", "ramp.duration", "ramp.end"});
    CHECK_THAT(keys_markdown("load.ramp*"),
               Contains("Each `[[load]]` entry") && !Contains("Each `[[constraint]]` entry"));
    std::size_t every = scene_key_table().keys.size();
    for (const KeyTable* table : entry_key_tables())
        every += table->keys.size();
    CHECK(listed_keys(keys_markdown()).size() == every); // without a pattern

    const CommandResult none = run_hmps({"keys", "no_such_key"});
    CHECK(none.exit_code == 2);
    CHECK_THAT(none.err, Contains("keys: no key matches \"no_such_key\"; allowed:"));
    CHECK(run_hmps({"keys", "a", "b"}).exit_code == 2);
    CHECK(run_hmps({"keys", "--colour"}).exit_code == 2);
}

TEST_CASE("hmps keys --help explains patterns and lists the keys per effect", "[cli][docs]") {
    const CommandResult help = run_hmps({"keys", "--help"});
    REQUIRE(help.exit_code == 0);
    CHECK_THAT(help.out, Contains("Usage: hmps keys [PATTERN]") && Contains("glob") &&
                             Contains(keys_by_effect_markdown()));
    CHECK(parse_command_line({"keys", "-h"}).help);
    CHECK(parse_command_line({"keys", "camera"}).options.key_pattern == "camera");
}

TEST_CASE("run takes a --replay flag naming a file", "[cli]") {
    CHECK(parse_command_line({"run", "s.toml", "--replay", "c.jsonl"}).options.replay == "c.jsonl");
    CHECK_THROWS_AS(parse_command_line({"run", "s.toml", "--replay"}), InputError);
    CHECK_THROWS_AS(parse_command_line({"render", "s.toml", "--frames", "f", "--replay", "c"}),
                    InputError);
    CHECK_THAT(run_hmps({"run", "--help"}).out, Contains("--replay FILE"));
    ScratchDirectory directory;
    const CommandResult missing =
        run_hmps({"run", std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml", "--replay",
                  directory.file("none.jsonl"), "--out", directory.file("out"), "-q"});
    CHECK(missing.exit_code == 2);
    CHECK_THAT(missing.err, Contains("none.jsonl: cannot read the changes file"));
    write_text(directory.file("beam.toml"), static_beam_scene);
    const CommandResult static_solve = run_hmps(
        {"run", directory.file("beam.toml"), "--replay", directory.file("none.jsonl"), "-q"});
    CHECK(static_solve.exit_code == 2);
    CHECK_THAT(static_solve.err, Contains("--replay: ") && Contains("static solve"));
}
