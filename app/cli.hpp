// The command line: `hmps run SCENE [options]`, `hmps keys`, `hmps --help`.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace hmps {

enum ExitCode : int {
    exit_ok = 0,
    exit_internal = 1,
    exit_bad_input = 2,
    exit_numerical_failure = 3
};

struct RunOptions {
    std::string scene;
    std::vector<std::string> overrides; // --set KEY=VALUE, in order
    std::optional<double> until;        // s, > 0
    std::optional<std::string> out;     // default out/<scene name>
    std::optional<int> threads;         // >= 1
    bool quiet = false;
};

enum class CommandKind { help, run_help, keys, run };
struct Command {
    CommandKind kind = CommandKind::help;
    RunOptions run;
};

// arguments without the program name. Throws InputError naming the flag and what it allows.
Command parse_command_line(const std::vector<std::string>& arguments);

std::string usage_text();     // hmps --help
std::string run_usage_text(); // hmps run --help

// Parses and executes; results on out, errors ("hmps: error: ...", one line) and the
// progress bar (only when stderr_is_terminal) on err. Returns the exit code.
int run_command_line(const std::vector<std::string>& arguments, std::ostream& out,
                     std::ostream& err, bool stderr_is_terminal);

} // namespace hmps
