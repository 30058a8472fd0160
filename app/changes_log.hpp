// changes.jsonl: the parameter changes of a steered run, one JSON object per line, in the
// order they were made:
//   {"step": 120, "time": 0.0123, "key": "damping.mass", "value": "2.5", "effect": "live"}
//   {"step": 400, "time": 0.0411, "action": "reset"}
// step is the step count when the change was made (it acts from step + 1 on), time the
// simulated time then (for reading; a replay goes by step), value the TOML text given to
// Session::set. `hmps run SCENE --replay changes.jsonl` makes the same changes at the same
// steps, which gives the same run bit for bit.
#pragma once

#include "parameters.hpp"

#include <string>
#include <vector>

namespace hmps {

struct ParameterChange {
    long long step = 0;
    double time = 0.0; // s
    std::string key, value;
    Effect effect = Effect::restart;
    bool reset = false; // Session::reset() rather than a key: the run started again at t = 0
    int line = 0;       // in the file it was read from, for messages
};

// The lines of changes.jsonl, each ending in a newline; empty without changes.
std::string changes_jsonl(const std::vector<ParameterChange>& changes);

// Reads a changes.jsonl. Throws InputError "FILE:LINE: what; allowed: ..." for a file that
// cannot be read, a malformed line, or steps that go back without a restart between.
std::vector<ParameterChange> read_changes(const std::string& path);
// The same from the text of such a file; path names it in the messages.
std::vector<ParameterChange> parse_changes(const std::string& text, const std::string& path);

} // namespace hmps
