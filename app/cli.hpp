// The command line: `hmps run|render|record|snapshot|serve SCENE [options]`, `hmps keys [PATTERN]`,
// `hmps --help`, `hmps COMMAND --help`, `hmps --version`.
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

struct CommandOptions {
    std::string scene;
    // --set KEY=VALUE, and the flags that stand for scene keys (--size for render.width and
    // render.height, --fps, --time-scale), in command-line order: a later one wins.
    std::vector<std::string> overrides;
    std::optional<double> until;    // s, > 0
    std::optional<std::string> out; // default out/<scene name>
    std::optional<int> threads;     // >= 1
    bool quiet = false;
    std::optional<std::string> vtk;     // --vtk DIR
    std::optional<double> vtk_interval; // run: s, > 0; default output.interval's
    std::optional<std::string> frames;  // render: --frames DIR
    std::optional<std::string> output;  // record: the movie; snapshot: the image (-o FILE)
    std::optional<double> time;         // snapshot: s, >= 0

    std::optional<double> checkpoint_interval; // run: s, > 0
    std::optional<std::string> resume;         // run: --resume DIR
    std::optional<std::string> from;           // snapshot, render, record: --from DIR
    std::optional<std::string> replay;         // run: --replay FILE, a changes.jsonl
    std::string key_pattern;                   // keys: PATTERN, empty for every key

    // serve (app/serve.hpp): where to listen, how often and how well frames are sent.
    int port = 8765;                // 0: a free port, printed
    std::string bind = "127.0.0.1"; // the address to listen on
    double fps_cap = 0.0;           // frames/s of frames that only show progress; 0: by size
    int quality = 80;               // JPEG quality of moving frames, 50..95
    bool test_hooks = false;        // widget rectangles and the probe's pixel in the status
};

enum class CommandKind { help, keys, run, render, record, snapshot, serve, version };
struct Command {
    CommandKind kind = CommandKind::help;
    bool help = false; // `hmps COMMAND --help`
    CommandOptions options;
};

// arguments without the program name. Throws InputError naming the flag and what it allows.
Command parse_command_line(const std::vector<std::string>& arguments);

// Parses and executes; results on out, errors ("hmps: error: ...", one line) and the
// progress bar (only when stderr_is_terminal) on err. Returns the exit code.
int run_command_line(const std::vector<std::string>& arguments, std::ostream& out,
                     std::ostream& err, bool stderr_is_terminal);

} // namespace hmps
