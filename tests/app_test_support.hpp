// Shared helpers for the app tests: scratch directories, files, running the hmps executable,
// and a small JSON reader to check summary.json.
#pragma once

#include "app/errors.hpp"
#include "app/timeseries.hpp"
#include "engine/state.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace hmps::test {

// A fresh directory under the system temp dir, removed with everything in it.
class ScratchDirectory {
  public:
    ScratchDirectory() {
        std::string pattern =
            (std::filesystem::temp_directory_path() / "hmps-test-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~ScratchDirectory() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    ScratchDirectory(const ScratchDirectory&) = delete;
    ScratchDirectory& operator=(const ScratchDirectory&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

  private:
    std::filesystem::path path_;
};

// A small thick cantilever (nu = 0, a beam) under a tip line load, solved statically.
inline const std::string static_beam_scene = R"(
[scene]
name = "beam"
static = true
[shell]
size = [2.0, 0.4]
spacing = 0.2
thickness = 0.4
[material]
young = 1.0e7
poisson = 0.0
density = 1000.0
[[constraint]]
type = "clamp"
edge = "x-"
[[load]]
type = "line"
edge = "x+"
force = [0.0, 0.0, -25.0]
[[probe]]
name = "tip"
at = [2.0, 0.2]
)";

inline void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
}

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::ostringstream content;
    content << in.rdbuf();
    return content.str();
}

inline std::string source_file(const std::string& relative) {
    return read_text(std::string(HMPS_SOURCE_DIR) + "/" + relative);
}

// The text with its only occurrence of `from` replaced (fails the test if not exactly one).
inline std::string replaced(const std::string& text, const std::string& from,
                            const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    REQUIRE(text.find(from, at + 1) == std::string::npos);
    return text.substr(0, at) + to + text.substr(at + from.size());
}

// 1-based "LINE:COL" of a character offset in text.
inline std::string position_at(const std::string& text, std::size_t offset) {
    REQUIRE(offset < text.size());
    const std::size_t line_start = offset == 0 || text.rfind('\n', offset - 1) == std::string::npos
                                       ? 0
                                       : text.rfind('\n', offset - 1) + 1;
    const long line = std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n') + 1;
    return std::to_string(line) + ":" + std::to_string(offset - line_start + 1);
}

// "LINE:COL" of the first `needle` at or after the first occurrence of `after`.
inline std::string position_of(const std::string& text, const std::string& needle,
                               const std::string& after = "") {
    const std::size_t start = text.find(after);
    REQUIRE(start != std::string::npos);
    const std::size_t at = text.find(needle, start);
    REQUIRE(at != std::string::npos);
    return position_at(text, at);
}

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

// The column of the timeseries, by name (fails the test when there is none).
inline std::vector<double> column(const Timeseries& timeseries, const std::string& name) {
    const auto found = std::find(timeseries.columns.begin(), timeseries.columns.end(), name);
    REQUIRE(found != timeseries.columns.end());
    const std::size_t c = static_cast<std::size_t>(found - timeseries.columns.begin());
    std::vector<double> values;
    for (std::size_t r = 0; r < timeseries.rows(); ++r)
        values.push_back(timeseries.row(r)[c]);
    return values;
}

// The one-line InputError message (naming what is allowed) that load(path) throws for the
// scene text, written to a scratch file.
template <class Load> std::string scene_input_error(const std::string& text, const Load& load) {
    ScratchDirectory directory;
    write_text(directory.file("scene.toml"), text);
    try {
        load(directory.file("scene.toml"));
        FAIL("no InputError");
    } catch (const InputError& error) {
        const std::string message = error.what();
        INFO(message);
        CHECK(message.find('\n') == std::string::npos);
        CHECK_THAT(message, Catch::Matchers::Contains("allowed"));
        return message;
    }
    return "";
}

inline std::string shell_quoted(const std::string& argument) {
    std::string quoted = "'";
    for (char c : argument)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

// Runs the hmps executable with the arguments, capturing stdout, stderr and the exit code.
inline CommandResult run_hmps(const std::vector<std::string>& arguments) {
    ScratchDirectory capture;
    std::string command = shell_quoted(HMPS_EXECUTABLE);
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on " " + std::string.
    for (const std::string& argument : arguments) {
        command += ' ';
        command += shell_quoted(argument);
    }
    command += " >" + shell_quoted(capture.file("out"));
    command += " 2>" + shell_quoted(capture.file("err"));
    command += " </dev/null";
    const int status = std::system(command.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_text(capture.file("out"));
    result.err = read_text(capture.file("err"));
    return result;
}

// Just enough JSON to check summary.json: objects, arrays, strings, numbers, bools, null.
struct Json {
    enum class Kind { null, boolean, number, string, array, object } kind = Kind::null;
    bool boolean = false;
    double number = 0.0;
    std::string string;
    std::vector<Json> array;
    std::map<std::string, Json> object;

    bool has(const std::string& key) const { return kind == Kind::object && object.count(key) > 0; }
    const Json& operator[](const std::string& key) const {
        if (!has(key)) throw std::runtime_error("JSON: no key " + key);
        return object.at(key);
    }
};

class JsonParser {
  public:
    explicit JsonParser(const std::string& text) : text_(text) {}

    Json document() {
        Json value = parse_value();
        skip_space();
        if (at_ != text_.size()) throw std::runtime_error("JSON: trailing characters");
        return value;
    }

  private:
    void skip_space() {
        while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
            ++at_;
    }
    char peek() {
        skip_space();
        if (at_ >= text_.size()) throw std::runtime_error("JSON: unexpected end");
        return text_[at_];
    }
    void expect(char c) {
        if (peek() != c) throw std::runtime_error(std::string("JSON: expected ") + c);
        ++at_;
    }
    bool consume_word(const std::string& word) {
        if (text_.compare(at_, word.size(), word) != 0) return false;
        at_ += word.size();
        return true;
    }
    std::string parse_string() {
        expect('"');
        std::string value;
        while (at_ < text_.size() && text_[at_] != '"') {
            if (text_[at_] == '\\') {
                ++at_;
                const char escaped = text_.at(at_);
                if (escaped == 'u') { // only the ASCII range, which is all the writer emits
                    value += static_cast<char>(std::stoi(text_.substr(at_ + 1, 4), nullptr, 16));
                    at_ += 4;
                } else {
                    value += escaped == 'n'   ? '\n'
                             : escaped == 't' ? '\t'
                             : escaped == 'r' ? '\r'
                                              : escaped;
                }
            } else {
                value += text_[at_];
            }
            ++at_;
        }
        expect('"');
        return value;
    }
    // After '{' or '[': true when the next item is followed by another.
    bool more_items(char close) {
        if (peek() == ',') {
            ++at_;
            return true;
        }
        expect(close);
        return false;
    }
    Json parse_value() {
        Json value;
        const char c = peek();
        if (c == '{') {
            value.kind = Json::Kind::object;
            ++at_;
            if (peek() == '}') {
                ++at_;
                return value;
            }
            do {
                const std::string key = parse_string();
                expect(':');
                value.object[key] = parse_value();
            } while (more_items('}'));
        } else if (c == '[') {
            value.kind = Json::Kind::array;
            ++at_;
            if (peek() == ']') {
                ++at_;
                return value;
            }
            do
                value.array.push_back(parse_value());
            while (more_items(']'));
        } else if (c == '"') {
            value.kind = Json::Kind::string;
            value.string = parse_string();
        } else if (consume_word("true")) {
            value.kind = Json::Kind::boolean;
            value.boolean = true;
        } else if (consume_word("false")) {
            value.kind = Json::Kind::boolean;
        } else if (!consume_word("null")) {
            std::size_t used = 0;
            value.kind = Json::Kind::number;
            value.number = std::stod(text_.substr(at_), &used);
            at_ += used;
        }
        return value;
    }

    const std::string& text_;
    std::size_t at_ = 0;
};

inline Json parse_json(const std::string& text) {
    return JsonParser(text).document();
}

// Two states with the same bits in everything a later step or an output reads.
inline void check_same_state(const State& a, const State& b) {
    CHECK(a.time == b.time);
    CHECK(a.step == b.step);
    CHECK(a.position == b.position);
    CHECK(a.velocity == b.velocity);
    CHECK(a.director == b.director);
    CHECK(a.theta == b.theta);
    CHECK(a.theta_rate == b.theta_rate);
    CHECK(a.angular_velocity == b.angular_velocity);
    CHECK(a.force == b.force);
    CHECK(a.external_work == b.external_work);
    CHECK(a.dissipated == b.dissipated);
}

} // namespace hmps::test
