#include "overrides.hpp"

#include "errors.hpp"
#include "parameters.hpp"

#include <cctype>
#include <optional>

namespace hmps {
namespace {

struct PathSegment {
    std::string name;
    std::optional<std::size_t> index;
};

[[noreturn]] void fail(const std::string& key, const std::string& what,
                       const std::string& allowed = "") {
    throw InputError("--set " + key + ": " + what +
                     (allowed.empty() ? "" : "; allowed: " + allowed));
}

bool is_name_character(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

std::vector<PathSegment> parse_path(const std::string& key) {
    std::vector<PathSegment> segments;
    std::size_t i = 0;
    while (true) {
        PathSegment segment;
        while (i < key.size() && is_name_character(key[i]))
            segment.name += key[i++];
        if (segment.name.empty())
            fail(key, "malformed key", "dotted names such as shell.spacing or constraint[0].type");
        if (i < key.size() && key[i] == '[') {
            const std::size_t close = key.find(']', i);
            const std::string digits =
                close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
            if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
                fail(key, "malformed index",
                     "a non-negative integer in brackets, as in constraint[0].type");
            segment.index = std::stoul(digits);
            i = close + 1;
        }
        segments.push_back(segment);
        if (i == key.size()) return segments;
        if (key[i] != '.')
            fail(key, "malformed key", "dotted names such as shell.spacing or constraint[0].type");
        ++i;
    }
}

std::string join(const std::vector<PathSegment>& segments, std::size_t first, bool with_index) {
    std::string path;
    for (std::size_t i = first; i < segments.size(); ++i) {
        if (!path.empty()) path += '.';
        path += segments[i].name;
        if (with_index && segments[i].index) {
            // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::to_string().
            path += '[';
            path += std::to_string(*segments[i].index);
            path += ']';
        }
    }
    return path;
}

const KeyTable* array_key_table(std::string_view name) {
    return entry_key_table(name);
}

std::string unknown_key_message(const KeyTable& table, std::string_view path,
                                std::string_view shown_prefix) {
    const std::string suggestion = closest_key(table, path);
    if (suggestion.empty()) return "unknown key";
    return "unknown key (did you mean " + std::string(shown_prefix) + suggestion + "?)";
}

// Checks the key against the registry; the first segment alone indexes an array of tables.
void check_key(const std::string& key, const std::vector<PathSegment>& segments) {
    const std::string allowed = "the keys listed by `hmps keys`";
    if (const KeyTable* entries = array_key_table(segments[0].name)) {
        const std::string array(entries->array);
        if (!segments[0].index)
            fail(key, "[[" + array + "]] is an array of tables; index its entry",
                 array + "[0]." + std::string(entries->keys[0].path));
        const std::string shown = array + "[" + std::to_string(*segments[0].index) + "].";
        if (segments.size() == 1)
            fail(key, "names a whole [[" + array + "]] entry, not a key",
                 shown + std::string(entries->keys[0].path) + " and the other keys of [[" + array +
                     "]]");
        for (std::size_t i = 1; i < segments.size(); ++i)
            if (segments[i].index)
                fail(key, "only the [[" + array + "]] entry takes an index", allowed);
        const std::string path = join(segments, 1, false);
        if (!find_key(*entries, path))
            fail(key, unknown_key_message(*entries, path, shown), allowed);
        return;
    }
    for (const PathSegment& segment : segments)
        if (segment.index) fail(key, segment.name + " is not an array of tables", allowed);
    const std::string path = join(segments, 0, false);
    if (find_key(scene_key_table(), path)) return;
    if (is_key_prefix(scene_key_table(), path)) fail(key, "names a table, not a key", allowed);
    fail(key, unknown_key_message(scene_key_table(), path, ""), allowed);
}

// The value as TOML, or as a string when it does not parse as one TOML value.
toml::table parse_value(const std::string& value) {
    try {
        toml::table parsed = toml::parse("v = " + value);
        if (parsed.size() == 1 && parsed.contains("v")) return parsed;
    } catch (const toml::parse_error&) {
    }
    toml::table as_string;
    as_string.insert("v", value);
    return as_string;
}

toml::table& child_table(toml::table& parent, const std::string& name, const std::string& key) {
    toml::node* node = parent.get(name);
    if (!node) return *parent.insert(name, toml::table{}).first->second.as_table();
    if (toml::table* table = node->as_table()) return *table;
    fail(key, "the scene defines " + name + " as a value, not a table", "overrides of keys");
}

toml::table& array_entry(toml::table& scene, const PathSegment& segment, const std::string& key) {
    toml::node* node = scene.get(segment.name);
    if (!node) node = &scene.insert(segment.name, toml::array{}).first->second;
    toml::array* entries = node->as_array();
    if (!entries)
        fail(key, "the scene defines " + segment.name + " as a value, not [[" + segment.name + "]]",
             "overrides of [[" + segment.name + "]] entries");
    const std::size_t index = *segment.index;
    if (index > entries->size())
        fail(key,
             "index " + std::to_string(index) + " is past the end: the scene has " +
                 std::to_string(entries->size()) + " [[" + segment.name + "]] entries",
             "0 to " + std::to_string(entries->size()) + " (the last appends an entry)");
    if (index == entries->size()) entries->push_back(toml::table{});
    toml::table* entry = (*entries)[index].as_table();
    if (!entry)
        fail(key, segment.name + "[" + std::to_string(index) + "] is not a table", "tables");
    return *entry;
}

std::string trimmed(const std::string& text) {
    const std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

} // namespace

std::vector<std::string> apply_overrides(toml::table& scene,
                                         const std::vector<std::string>& overrides) {
    std::vector<std::string> applied;
    for (const std::string& override_text : overrides) {
        const std::size_t equals = override_text.find('=');
        if (equals == std::string::npos)
            throw InputError("--set " + override_text +
                             ": expected KEY=VALUE; allowed: e.g. --set shell.spacing=0.5");
        const std::string key = trimmed(override_text.substr(0, equals));
        const std::string value = trimmed(override_text.substr(equals + 1));
        const std::vector<PathSegment> segments = parse_path(key);
        check_key(key, segments);

        toml::table* container = &scene;
        std::size_t next = 0;
        if (segments[0].index) {
            container = &array_entry(scene, segments[0], key);
            next = 1;
        }
        for (; next + 1 < segments.size(); ++next)
            container = &child_table(*container, segments[next].name, key);
        toml::table parsed = parse_value(value);
        container->insert_or_assign(segments.back().name, *parsed.get("v"));
        applied.push_back(join(segments, 0, true));
    }
    return applied;
}

KeyReference key_reference(const std::string& key) {
    const std::string name = trimmed(key);
    const std::vector<PathSegment> segments = parse_path(name);
    check_key(name, segments);
    KeyReference reference;
    reference.canonical = join(segments, 0, true);
    if (const KeyTable* entries = array_key_table(segments[0].name)) {
        reference.table = entries;
        reference.index = segments[0].index;
        reference.path = join(segments, 1, false);
    } else {
        reference.table = &scene_key_table();
        reference.path = join(segments, 0, false);
    }
    return reference;
}

} // namespace hmps
