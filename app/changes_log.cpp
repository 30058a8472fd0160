#include "changes_log.hpp"

#include "errors.hpp"
#include "json_writer.hpp"
#include "number_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace hmps {
namespace {

constexpr const char* line_form =
    "one JSON object per line: {\"step\": N, \"time\": T, \"key\": \"KEY\", \"value\": "
    "\"TOML VALUE\", \"effect\": \"live\"}";

// A value of a flat JSON object: a string, or a number kept as its text.
struct JsonValue {
    bool is_string = false;
    std::string text;
};

// Parses one line as a flat JSON object of strings and numbers; nullopt with `error` set
// when it is not one.
class LineParser {
  public:
    explicit LineParser(const std::string& line) : line_(line) {}

    std::optional<std::map<std::string, JsonValue>> object(std::string& error) {
        std::map<std::string, JsonValue> members;
        skip_space();
        if (!take('{')) return fail(error, "expected '{'");
        skip_space();
        if (take('}')) return members;
        while (true) {
            skip_space();
            std::string key;
            if (!string(key)) return fail(error, "expected a quoted member name");
            skip_space();
            if (!take(':')) return fail(error, "expected ':' after \"" + key + "\"");
            skip_space();
            JsonValue value;
            if (peek() == '"') {
                value.is_string = true;
                if (!string(value.text)) return fail(error, "unterminated string");
            } else if (!number(value.text)) {
                return fail(error, "\"" + key + "\": expected a string or a number");
            }
            if (members.count(key)) return fail(error, "\"" + key + "\" given twice");
            members[key] = value;
            skip_space();
            if (take('}')) break;
            if (!take(',')) return fail(error, "expected ',' or '}'");
        }
        skip_space();
        if (pos_ != line_.size()) return fail(error, "text after the object");
        return members;
    }

  private:
    char peek() const { return pos_ < line_.size() ? line_[pos_] : '\0'; }
    bool take(char c) {
        if (peek() != c) return false;
        ++pos_;
        return true;
    }
    void skip_space() {
        while (pos_ < line_.size() &&
               (line_[pos_] == ' ' || line_[pos_] == '\t' || line_[pos_] == '\r'))
            ++pos_;
    }
    bool string(std::string& out) {
        if (!take('"')) return false;
        while (pos_ < line_.size()) {
            const char c = line_[pos_++];
            if (c == '"') return true;
            if (c != '\\') {
                out += c;
                continue;
            }
            if (pos_ >= line_.size()) return false;
            const char e = line_[pos_++];
            switch (e) {
            case 'n':
                out += '\n';
                break;
            case 't':
                out += '\t';
                break;
            case 'u': {
                if (pos_ + 4 > line_.size()) return false;
                const long code = std::strtol(line_.substr(pos_, 4).c_str(), nullptr, 16);
                if (code > 0x7f) return false; // the writer escapes only control characters
                out += static_cast<char>(code);
                pos_ += 4;
                break;
            }
            default:
                out += e; // \" \\ \/
            }
        }
        return false;
    }
    bool number(std::string& out) {
        const std::size_t start = pos_;
        while (pos_ < line_.size() && std::strchr("+-0123456789.eE", line_[pos_]))
            ++pos_;
        out = line_.substr(start, pos_ - start);
        return !out.empty();
    }
    std::nullopt_t fail(std::string& error, const std::string& what) {
        error = what + " at column " + std::to_string(pos_ + 1);
        return std::nullopt;
    }

    const std::string& line_;
    std::size_t pos_ = 0;
};

std::optional<Effect> effect_named(const std::string& name) {
    for (Effect effect :
         {Effect::display, Effect::live, Effect::rebuild_keep_state, Effect::restart})
        if (effect_name(effect) == name) return effect;
    return std::nullopt;
}

} // namespace

std::string changes_jsonl(const std::vector<ParameterChange>& changes) {
    std::string text;
    for (const ParameterChange& change : changes) {
        text += "{\"step\": " + std::to_string(change.step) +
                ", \"time\": " + format_number(change.time, "%.17g");
        if (change.reset)
            text += ", \"action\": \"reset\"}\n";
        else
            text += ", \"key\": " + json_quoted(change.key) +
                    ", \"value\": " + json_quoted(change.value) +
                    ", \"effect\": " + json_quoted(std::string(effect_name(change.effect))) + "}\n";
    }
    return text;
}

std::vector<ParameterChange> read_changes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(path + ": cannot read the changes file: " + std::strerror(errno) +
                         "; allowed: a changes.jsonl written by a run");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_changes(text.str(), path);
}

std::vector<ParameterChange> parse_changes(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    std::vector<ParameterChange> changes;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        const std::string where = path + ":" + std::to_string(number) + ": ";
        const auto fail = [&](const std::string& what) {
            throw InputError(where + what + "; allowed: " + line_form);
        };
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::string error;
        const auto members = LineParser(line).object(error);
        if (!members) fail(error);
        for (const auto& [name, value] : *members)
            if (name != "step" && name != "time" && name != "key" && name != "value" &&
                name != "effect" && name != "action")
                fail("unknown member \"" + name + "\"");
        ParameterChange change;
        change.line = number;
        if (members->count("action")) {
            const JsonValue& action = members->at("action");
            if (!action.is_string || action.text != "reset")
                fail("\"action\": \"" + action.text + "\" is not \"reset\"");
            for (const char* name : {"key", "value", "effect"})
                if (members->count(name)) fail("a reset has no \"" + std::string(name) + "\"");
            change.reset = true;
            change.effect = Effect::restart;
        }
        for (const char* name : {"step", "key", "value"})
            if (!members->count(name) && !(change.reset && name != std::string("step")))
                fail("missing \"" + std::string(name) + "\"");
        const JsonValue& step = members->at("step");
        char* end = nullptr;
        errno = 0;
        const long long steps = std::strtoll(step.text.c_str(), &end, 10);
        if (step.is_string || *end != '\0' || errno == ERANGE || steps < 0)
            fail("\"step\": " + step.text + " is not a step count (an integer >= 0)");
        change.step = steps;
        if (members->count("time")) {
            const JsonValue& time = members->at("time");
            change.time = std::strtod(time.text.c_str(), &end);
            if (time.is_string || *end != '\0' || !std::isfinite(change.time))
                fail("\"time\": " + time.text + " is not a finite number");
        }
        if (!change.reset) {
            const JsonValue& key = members->at("key");
            const JsonValue& value = members->at("value");
            if (!key.is_string || key.text.empty()) fail("\"key\" must be a non-empty string");
            if (!value.is_string) fail("\"value\" must be a string (the TOML text of the value)");
            change.key = key.text;
            change.value = value.text;
        }
        if (members->count("effect")) {
            const JsonValue& effect = members->at("effect");
            const auto named = effect_named(effect.text);
            if (!effect.is_string || !named)
                fail("\"effect\": \"" + effect.text +
                     "\" is not one of display, live, rebuild-keep-state, restart");
            change.effect = *named;
        }
        // A restart starts the steps again from 0; otherwise they never go back.
        if (!changes.empty() && changes.back().effect != Effect::restart &&
            change.step < changes.back().step)
            fail("step " + std::to_string(change.step) + " comes before the previous change's " +
                 std::to_string(changes.back().step));
        changes.push_back(change);
    }
    return changes;
}

} // namespace hmps
