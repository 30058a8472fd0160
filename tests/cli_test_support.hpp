// Helpers shared by the command-line tests: the shipped cantilever scene, parse errors, and
// the one-line error contract.
#pragma once

#include "app_test_support.hpp"

#include "app/cli.hpp"
#include "app/errors.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace hmps::test {

inline const std::string cantilever_path = std::string(HMPS_SOURCE_DIR) + "/scenes/cantilever.toml";

// The InputError message parse_command_line() gives for the arguments.
inline std::string parse_error(const std::vector<std::string>& arguments) {
    try {
        parse_command_line(arguments);
    } catch (const InputError& error) {
        return error.what();
    }
    FAIL("no InputError");
    return "";
}

// Exit 2 and one line on stderr, starting "hmps: error: ".
inline void check_one_line_error(const CommandResult& result) {
    INFO(result.err);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.err, Catch::Matchers::StartsWith("hmps: error: "));
    CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
}

} // namespace hmps::test
