// What `hmps run`, `render`, `record` and `snapshot` do once their flags are parsed: each
// opens a Session on the scene and drives it; all of them return the exit code.
#pragma once

#include "cli.hpp"

#include <ostream>

namespace hmps {

struct Console {
    std::ostream& out; // results, unless --quiet
    std::ostream& err; // the progress bar and failure messages
    bool progress;     // draw the progress bar (stderr is a terminal, not --quiet)
};

// Each throws InputError for bad input (exit 2); a numerical failure returns 3 after writing
// the outputs up to it.
int execute_run(const CommandOptions& options, const Console& console);
int execute_render(const CommandOptions& options, const Console& console);
int execute_record(const CommandOptions& options, const Console& console);
int execute_snapshot(const CommandOptions& options, const Console& console);

} // namespace hmps
