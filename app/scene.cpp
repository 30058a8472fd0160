#include "scene.hpp"

#include "errors.hpp"
#include "keywords.hpp"
#include "number_format.hpp"
#include "overrides.hpp"
#include "parameters.hpp"

#include "engine/solid_fields.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace hmps {
namespace {

std::string node_type_name(const toml::node& node) {
    switch (node.type()) {
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a number";
    case toml::node_type::boolean:
        return "a bool";
    default:
        return "a date/time";
    }
}

std::string with_unit(const KeySpec& spec, const std::string& text) {
    if (spec.unit.empty() || spec.unit == "-") return text;
    return text + " (" + std::string(spec.unit) + ")";
}

std::string join_path(const std::string& prefix, std::string_view name) {
    return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

// What chooses a key's variant, for messages: "initial type", "geometry", "constraint type".
std::string variant_phrase(const KeyTable& table, const KeySpec& spec) {
    if (!table.array.empty()) return std::string(table.array) + " type";
    return spec.path.starts_with("shell.") ? "geometry" : "initial type";
}

// The values of a point key: [x, y] (z = 0) or [x, y, z].
struct PointValue {
    std::array<double, 3> value{};
    std::size_t components = 3;
};

// Names of the keys directly below a prefix of a key table ("shell" -> "geometry, size, ...").
std::string keys_below(const KeyTable& table, const std::string& prefix) {
    std::vector<std::string> names;
    for (const KeySpec& spec : table.keys) {
        std::string_view rest = spec.path;
        if (!prefix.empty()) {
            if (!rest.starts_with(prefix + ".")) continue;
            rest.remove_prefix(prefix.size() + 1);
        }
        const std::string name(rest.substr(0, rest.find('.')));
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    if (prefix.empty() && table.array.empty())
        for (const KeyTable* entries : entry_key_tables())
            names.push_back("[[" + std::string(entries->array) + "]]");
    std::string text;
    for (const std::string& name : names)
        text += (text.empty() ? "" : ", ") + name;
    return text;
}

// Turns nodes into error locations; knows which keys came from --set.
class Locator {
  public:
    Locator(std::string file, std::vector<std::string> overridden)
        : file_(std::move(file)), overridden_(std::move(overridden)) {}

    const std::string& file() const { return file_; }

    // "FILE:LINE:COL", or "FILE: --set KEY" for a value (or a table inside one) from --set.
    std::string where(const std::string& shown_path, const toml::source_region& source) const {
        for (const std::string& key : overridden_)
            if (shown_path == key || shown_path.starts_with(key + "."))
                return file_ + ": --set " + key;
        if (source.begin.line > 0)
            return file_ + ":" + std::to_string(source.begin.line) + ":" +
                   std::to_string(source.begin.column);
        // A table that exists only because --set created it.
        for (const std::string& key : overridden_)
            if (key.starts_with(shown_path + ".")) return file_ + ": --set " + key;
        return file_;
    }

    [[noreturn]] void fail(const std::string& shown_path, const toml::source_region& source,
                           const std::string& what, const std::string& allowed = "") const {
        const std::string location = where(shown_path, source);
        // "--set KEY" already names the key.
        const bool names_key = location.ends_with("--set " + shown_path);
        throw InputError(location + ": " + (names_key ? "" : shown_path + ": ") + what +
                         (allowed.empty() ? "" : "; allowed: " + allowed));
    }

  private:
    std::string file_;
    std::vector<std::string> overridden_;
};

// Typed, range-checked access to the keys of one TOML table described by one key table.
class TableReader {
  public:
    TableReader(const Locator& locator, const toml::table& table, const KeyTable& keys,
                std::string shown_prefix)
        : locator_(locator), table_(table), keys_(keys), shown_prefix_(std::move(shown_prefix)) {}

    std::string shown(std::string_view path) const { return join_path(shown_prefix_, path); }
    bool has(std::string_view path) const { return table_.at_path(path).node() != nullptr; }

    [[noreturn]] void fail(std::string_view path, const std::string& what,
                           const std::string& allowed = "") const {
        const toml::node* node = table_.at_path(path).node();
        locator_.fail(shown(path), node ? node->source() : table_.source(), what, allowed);
    }

    double number(std::string_view path, std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        return checked_number(spec, value_node(spec, only_for), shown(path));
    }

    long long integer(std::string_view path, std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node& node = value_node(spec, only_for);
        if (!node.is_integer()) type_error(spec, node, shown(path));
        const long long value = *node.value<long long>();
        check_range(spec, static_cast<double>(value), node, shown(path));
        return value;
    }

    bool boolean(std::string_view path, std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node& node = value_node(spec, only_for);
        if (!node.is_boolean()) type_error(spec, node, shown(path));
        return *node.value<bool>();
    }

    std::optional<std::string> optional_text(std::string_view path,
                                             std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node* node = lookup(spec, only_for);
        if (!node) return std::nullopt;
        if (!node->is_string()) type_error(spec, *node, shown(path));
        return *node->value<std::string>();
    }
    std::string text(std::string_view path, std::string_view only_for = {}) {
        return optional_text(path, only_for).value();
    }

    // The chosen option's index in the key's choices.
    std::size_t choice(std::string_view path, std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node& node = value_node(spec, only_for);
        if (!node.is_string()) type_error(spec, node, shown(path));
        const std::string value = *node.value<std::string>();
        const auto found = std::find(spec.choices.begin(), spec.choices.end(), value);
        if (found == spec.choices.end())
            locator_.fail(shown(path), node.source(), "unknown value \"" + value + "\"",
                          allowed_values(spec));
        return static_cast<std::size_t>(found - spec.choices.begin());
    }

    template <std::size_t N>
    std::optional<std::array<double, N>> optional_vector(std::string_view path,
                                                         std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node* node = lookup(spec, only_for);
        if (!node) return std::nullopt;
        const toml::array* array = node->as_array();
        if (!array || array->size() != N) type_error(spec, *node, shown(path));
        std::array<double, N> value{};
        for (std::size_t i = 0; i < N; ++i)
            value[i] = checked_number(spec, *array->get(i), shown(path));
        return value;
    }
    template <std::size_t N>
    std::array<double, N> vector(std::string_view path, std::string_view only_for = {}) {
        return optional_vector<N>(path, only_for).value();
    }

    std::optional<PointValue> optional_point(std::string_view path,
                                             std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node* node = lookup(spec, only_for);
        if (!node) return std::nullopt;
        const toml::array* array = node->as_array();
        if (!array || (array->size() != 2 && array->size() != 3))
            type_error(spec, *node, shown(path));
        PointValue point;
        point.components = array->size();
        for (std::size_t i = 0; i < point.components; ++i)
            point.value[i] = checked_number(spec, *array->get(i), shown(path));
        return point;
    }
    PointValue point(std::string_view path, std::string_view only_for = {}) {
        return optional_point(path, only_for).value();
    }

    // A unit vector from a non-zero vector key.
    std::array<double, 3> direction(std::string_view path, std::string_view only_for = {}) {
        std::array<double, 3> v = vector<3>(path, only_for);
        const double length = std::hypot(v[0], v[1], v[2]);
        // Shorter, the length itself is rounded to a few bits and the squares of the
        // components underflow: rotate_axis = [5e-324, 5e-324, 5e-324] normalised to a
        // vector 0.87 long, and the placement "rotation" built from it shrank the shell.
        constexpr double shortest = 1e-150;
        if (!(length >= shortest))
            fail(path,
                 length > 0.0 ? "is too short to give a direction (length below 1e-150)"
                              : "is zero",
                 allowed_values(key_spec(keys_, path, only_for)));
        for (double& component : v)
            component /= length;
        return v;
    }

    // An "auto"-or-bool key: nullopt for "auto".
    std::optional<bool> automatic_boolean(std::string_view path) {
        const KeySpec& spec = key_spec(keys_, path);
        const toml::node& node = value_node(spec);
        if (node.is_boolean()) return *node.value<bool>();
        if (const auto text = node.value<std::string>()) {
            if (*text == "auto") return std::nullopt;
            locator_.fail(shown(path), node.source(), "unknown value \"" + *text + "\"",
                          allowed_values(spec));
        }
        type_error(spec, node, shown(path));
    }

    // A range key: nullopt for "auto", else [min, max] with min < max.
    std::optional<std::array<double, 2>> range(std::string_view path) {
        const KeySpec& spec = key_spec(keys_, path);
        const toml::node& node = value_node(spec);
        if (const auto text = node.value<std::string>()) {
            if (*text == "auto") return std::nullopt;
            locator_.fail(shown(path), node.source(), "unknown value \"" + *text + "\"",
                          allowed_values(spec));
        }
        const toml::array* array = node.as_array();
        if (!array || array->size() != 2) type_error(spec, node, shown(path));
        const std::array<double, 2> bounds{checked_number(spec, *array->get(0), shown(path)),
                                           checked_number(spec, *array->get(1), shown(path))};
        if (!(bounds[0] < bounds[1]))
            locator_.fail(shown(path), node.source(),
                          "[" + format_number(bounds[0]) + ", " + format_number(bounds[1]) +
                              "] is empty: min must be below max",
                          allowed_values(spec));
        return bounds;
    }

    // Stores a bound key's value (or its default) in the Scene field it is bound to.
    void read_bound(const KeySpec& spec, Scene& scene) {
        const Binding& bind = spec.bind;
        switch (spec.kind) {
        case ValueKind::number:
            *bind.numbers(scene) = number(spec.path);
            break;
        case ValueKind::vec2:
            std::ranges::copy(vector<2>(spec.path), bind.numbers(scene));
            break;
        case ValueKind::vec3:
            std::ranges::copy(vector<3>(spec.path), bind.numbers(scene));
            break;
        case ValueKind::integer: {
            const long long value = integer(spec.path);
            if (bind.long_value)
                *bind.long_value(scene) = value;
            else // the limits keep it from below; a huge count means "as many as fit"
                *bind.int_value(scene) =
                    static_cast<int>(std::min<long long>(value, std::numeric_limits<int>::max()));
            break;
        }
        case ValueKind::boolean:
            *bind.flag(scene) = boolean(spec.path);
            break;
        case ValueKind::automatic_boolean:
            *bind.automatic(scene) = automatic_boolean(spec.path);
            break;
        default:
            throw std::logic_error("scene key " + std::string(spec.path) +
                                   " is bound but its kind is read by hand");
        }
    }

  private:
    // For keys read as always present: the key's node or its registry default.
    const toml::node& value_node(const KeySpec& spec, std::string_view variant = {}) {
        if (const toml::node* node = lookup(spec, variant)) return *node;
        throw std::logic_error("scene key " + std::string(spec.path) + " has no default");
    }

    // The key's node; its registry default when absent; nullptr when absent without one.
    const toml::node* lookup(const KeySpec& spec, std::string_view variant = {}) {
        if (const toml::node* node = table_.at_path(spec.path).node()) return node;
        switch (spec.presence) {
        case Presence::required:
            missing(spec, variant);
        case Presence::defaulted:
            defaults_.push_back(toml::parse("v = " + std::string(spec.default_value)));
            return defaults_.back().get("v");
        case Presence::derived:
        case Presence::alternative:
            return nullptr;
        }
        return nullptr;
    }

    [[noreturn]] void missing(const KeySpec& spec, std::string_view variant) const {
        const std::string_view path = spec.path;
        const std::size_t dot = path.rfind('.');
        const toml::node* parent =
            dot == std::string_view::npos ? nullptr : table_.at_path(path.substr(0, dot)).node();
        std::string context;
        if (!keys_.array.empty())
            context = "in this [[" + std::string(keys_.array) + "]] entry";
        else if (dot != std::string_view::npos)
            context = "in [" + std::string(path.substr(0, dot)) + "]";
        if (!spec.only_for.empty())
            context = "for " + variant_phrase(keys_, spec) + " \"" +
                      std::string(variant.empty() ? spec.only_for : variant) + "\"";
        const std::string parent_path =
            dot == std::string_view::npos ? shown_prefix_ : shown(path.substr(0, dot));
        const std::string location =
            locator_.where(parent_path, parent ? parent->source() : table_.source());
        throw InputError(location + ": " + shown(path) + ": missing required key " + context +
                         "; allowed: " + with_unit(spec, allowed_values(spec)));
    }

    [[noreturn]] void type_error(const KeySpec& spec, const toml::node& node,
                                 const std::string& shown_path) const {
        std::string expected;
        switch (spec.kind) {
        case ValueKind::number:
            expected = "a number";
            break;
        case ValueKind::integer:
            expected = "an integer";
            break;
        case ValueKind::boolean:
            expected = "true or false";
            break;
        case ValueKind::string:
        case ValueKind::choice:
            expected = "a string";
            break;
        case ValueKind::vec2:
            expected = "an array of 2 numbers [x, y]";
            break;
        case ValueKind::vec3:
            expected = "an array of 3 numbers [x, y, z]";
            break;
        case ValueKind::table:
            expected = "a table";
            break;
        case ValueKind::range:
            expected = "\"auto\" or an array of 2 numbers [min, max]";
            break;
        case ValueKind::point:
            expected = "an array of 2 or 3 numbers [x, y] or [x, y, z]";
            break;
        case ValueKind::automatic_boolean:
            expected = "\"auto\", true or false";
            break;
        }
        std::string got = node_type_name(node);
        if (const toml::array* array = node.as_array())
            got = "an array of " + std::to_string(array->size());
        locator_.fail(shown_path, node.source(), "expected " + expected + ", got " + got,
                      with_unit(spec, allowed_values(spec)));
    }

    double checked_number(const KeySpec& spec, const toml::node& node,
                          const std::string& shown_path) const {
        if (!node.is_number()) {
            if (spec.kind == ValueKind::vec2 || spec.kind == ValueKind::vec3)
                locator_.fail(shown_path, node.source(),
                              "expected numbers, got " + node_type_name(node),
                              with_unit(spec, allowed_values(spec)));
            type_error(spec, node, shown_path);
        }
        const double value = *node.value<double>();
        if (!std::isfinite(value))
            locator_.fail(shown_path, node.source(), "must be finite",
                          with_unit(spec, allowed_values(spec)));
        check_range(spec, value, node, shown_path);
        return value;
    }

    void check_range(const KeySpec& spec, double value, const toml::node& node,
                     const std::string& shown_path) const {
        if (!within_limits(spec, value))
            locator_.fail(shown_path, node.source(), format_number(value) + " is out of range",
                          with_unit(spec, allowed_values(spec)));
    }

    const Locator& locator_;
    const toml::table& table_;
    const KeyTable& keys_;
    std::string shown_prefix_;
    std::deque<toml::table> defaults_; // parsed registry defaults (stable addresses)
};

// Rejects every key the registry does not know, before any value is read, so a typo is
// reported as a typo rather than as the missing key it was meant to be.
class KnownKeyCheck {
  public:
    explicit KnownKeyCheck(const Locator& locator) : locator_(locator) {}

    void check_scene(const toml::table& scene) {
        for (auto&& [key, node] : scene) {
            const std::string name(key.str());
            if (entry_key_table(name)) {
                check_entries(name, node, key.source());
                continue;
            }
            check_key(scene_key_table(), "", name, "", node, key.source());
        }
    }

  private:
    void check_entries(const std::string& name, const toml::node& node,
                       const toml::source_region& key_source) {
        const KeyTable& keys = *entry_key_table(name);
        const toml::array* entries = node.as_array();
        const bool all_tables =
            entries && std::all_of(entries->begin(), entries->end(),
                                   [](const toml::node& entry) { return entry.is_table(); });
        if (!all_tables)
            locator_.fail(name, key_source, "expected an array of tables, written [[" + name + "]]",
                          "[[" + name + "]] entries with keys " + keys_below(keys, ""));
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const std::string prefix = name + "[" + std::to_string(i) + "]";
            for (auto&& [key, value] : *entries->get(i)->as_table())
                check_key(keys, "", std::string(key.str()), prefix, value, key.source());
        }
    }

    // parent: registry path of the enclosing table ("" at the top, "shell", "box").
    void check_key(const KeyTable& keys, const std::string& parent, const std::string& name,
                   const std::string& shown_prefix, const toml::node& node,
                   const toml::source_region& key_source) {
        const std::string path = join_path(parent, name);
        const std::string shown = join_path(shown_prefix, path);
        const KeySpec* spec = find_key(keys, path);
        const bool is_table = is_key_prefix(keys, path);
        if (!spec && !is_table && path.starts_with("solid.")) {
            const std::string shell_path = "shell." + path.substr(6);
            if (find_key(keys, shell_path) || is_key_prefix(keys, shell_path))
                locator_.fail(shown, key_source, "is a [shell] key, not used by a [solid]",
                              "only with [shell]; [solid] keys: " + keys_below(keys, "solid"));
        }
        if (!spec && !is_table) {
            const std::string suggestion = closest_key(keys, path);
            const std::string where_allowed =
                parent.empty() && keys.array.empty() ? "tables " : "keys here: ";
            locator_.fail(shown, key_source,
                          suggestion.empty() ? "unknown key"
                                             : "unknown key (did you mean " +
                                                   join_path(shown_prefix, suggestion) + "?)",
                          where_allowed + keys_below(keys, parent));
        }
        if (!is_table) return;
        const toml::table* table = node.as_table();
        if (!table)
            locator_.fail(shown, node.source(), "expected a table, got " + node_type_name(node),
                          "a table with keys " + keys_below(keys, path));
        for (auto&& [key, value] : *table)
            check_key(keys, path, std::string(key.str()), shown_prefix, value, key.source());
    }

    const Locator& locator_;
};

std::string read_scene_file(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code error;
    if (!fs::exists(path, error)) throw InputError(path + ": cannot read scene file: no such file");
    if (fs::is_directory(path, error))
        throw InputError(path + ": cannot read scene file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    if (!in || in.bad())
        throw InputError(path + ": cannot read scene file: " + std::strerror(errno));
    return content.str();
}

// A copied toml::table loses its source positions, so each load parses the text again.
toml::table parse_scene_text(const std::string& text, const std::string& path) {
    try {
        return toml::parse(text, std::string_view(path));
    } catch (const toml::parse_error& error) {
        std::string description(error.description());
        std::replace(description.begin(), description.end(), '\n', ' ');
        throw InputError(path + ":" + std::to_string(error.source().begin.line) + ":" +
                         std::to_string(error.source().begin.column) +
                         ": TOML syntax error: " + description);
    }
}

// The registry's edge choices: the rectangle's four sides, then the polar rims and lips.
constexpr std::size_t rectangle_edges = 4;

Edge edge_of(std::size_t choice) {
    constexpr Edge edges[] = {Edge::x_min, Edge::x_max, Edge::y_min, Edge::y_max};
    return edges[choice];
}

PolarEdge polar_edge_of(std::size_t choice) {
    constexpr PolarEdge edges[] = {PolarEdge::inner, PolarEdge::outer, PolarEdge::slit_start,
                                   PolarEdge::slit_end};
    return edges[choice - rectangle_edges];
}

bool is_polar(GeometryKind kind) {
    return kind == GeometryKind::annulus || kind == GeometryKind::disc;
}

// Flat before placement, at z = 0: points may be given as [x, y].
bool is_flat(GeometryKind kind) {
    return kind == GeometryKind::rectangle || is_polar(kind);
}

// The edges a polar shell has, for messages.
std::string polar_edge_rule(const ShellSpec& shell) {
    if (!is_polar(shell.kind)) return "box, plane or at";
    std::string rule = shell.kind == GeometryKind::annulus ? "\"inner\", \"outer\"" : "\"outer\"";
    if (shell.slit) rule += ", \"phi-\", \"phi+\"";
    return rule + ", or box, plane or at";
}

std::string polar_edge_reason(const ShellSpec& shell, PolarEdge edge) {
    if (!is_polar(shell.kind)) return "selects a rim of an annulus or disc; this geometry has none";
    if (edge == PolarEdge::inner) return "selects the inner rim of an annulus; a disc has none";
    return "selects a lip of the slit; this " +
           std::string(shell.kind == GeometryKind::annulus ? "annulus" : "disc") +
           " has none (shell.slit = false)";
}

BlockFace face_of(std::size_t choice) {
    constexpr BlockFace faces[] = {BlockFace::x_min, BlockFace::x_max, BlockFace::y_min,
                                   BlockFace::y_max, BlockFace::z_min, BlockFace::z_max};
    return faces[choice];
}

// What a [solid] scene takes instead of a shell-only setting.
constexpr const char* solid_tables =
    "only with [shell]; a [solid] scene takes [scene] (run in time), [solid], [material], "
    "[time], [checks], [output], [initial], [[constraint]] (clamped faces), [[probe]], "
    "[render], [camera]";

constexpr double degree = std::numbers::pi / 180.0;

// Row-major rotation by angle (rad) about a unit axis (Rodrigues).
void axis_angle_rotation(const std::array<double, 3>& n, double angle, double r[9]) {
    const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
    const double rotation[9] = {
        c + t * n[0] * n[0],        t * n[0] * n[1] - s * n[2], t * n[0] * n[2] + s * n[1],
        t * n[0] * n[1] + s * n[2], c + t * n[1] * n[1],        t * n[1] * n[2] - s * n[0],
        t * n[0] * n[2] - s * n[1], t * n[1] * n[2] + s * n[0], c + t * n[2] * n[2]};
    std::copy(rotation, rotation + 9, r);
}

std::string vector_text(const double* v, std::size_t n) {
    std::string text = "[";
    for (std::size_t i = 0; i < n; ++i)
        text += (i == 0 ? "" : ", ") + format_number(v[i]);
    return text + "]";
}

class SceneReader {
  public:
    SceneReader(const Locator& locator, const toml::table& root)
        : locator_(locator), root_(root), keys_(locator, root, scene_key_table(), "") {}

    Scene read() {
        KnownKeyCheck(locator_).check_scene(root_);
        Scene scene;
        scene.file = locator_.file();
        const bool solid = solid_scene();
        if (solid) reject_shell_settings();
        read_bound_keys(scene, solid);
        read_scene(scene);
        if (solid)
            read_solid(scene);
        else
            read_shell(scene);
        if (!solid) read_model(scene);
        if (solid) {
            read_solid_constraints(scene);
        } else {
            read_constraints(scene);
            read_loads(scene);
            read_damping_and_contact(scene);
        }
        read_initial(scene);
        read_probes(scene);
        read_render(scene.render);
        if (solid) check_solid_colour_field(scene.render);
        read_camera(scene, scene.render.camera);
        return scene;
    }

  private:
    // Every key bound to one Scene field (parameters.hpp, Binding), in one loop; the rules that
    // involve other keys are checked by the readers below. A key without a default that is
    // absent leaves its field as it is.
    void read_bound_keys(Scene& scene, bool solid) {
        for (const KeySpec& spec : scene_key_table().keys) {
            if (!spec.bind.bound() || spec.path.starts_with(solid ? "shell." : "solid.")) continue;
            const bool always =
                spec.presence == Presence::required || spec.presence == Presence::defaulted;
            if (always || keys_.has(spec.path)) keys_.read_bound(spec, scene);
        }
    }

    // True for a [solid] scene; exactly one of [shell] and [solid] is required.
    bool solid_scene() const {
        const toml::node* shell = root_.get("shell");
        const toml::node* solid = root_.get("solid");
        const std::string allowed = "exactly one of [shell] (a surface) and [solid] (a 3-D block)";
        if (shell && solid)
            locator_.fail("solid", solid->source(), "the scene has a [shell] too", allowed);
        if (!shell && !solid)
            throw InputError(locator_.where("shell", root_.source()) +
                             ": shell: missing: the scene has neither [shell] nor [solid]; "
                             "allowed: " +
                             allowed);
        return solid != nullptr;
    }

    // The shell's own tables and entries have no meaning for a block.
    void reject_shell_settings() const {
        for (const char* table : {"model", "damping", "contact", "self_contact", "static"})
            if (const toml::table* keys = root_[table].as_table())
                for (auto&& [key, node] : *keys)
                    locator_.fail(std::string(table) + "." + std::string(key.str()), key.source(),
                                  "is a [shell] setting, not used by a [solid]", solid_tables);
        for (const char* array : {"load", "obstacle"})
            if (const toml::array* entries = root_[array].as_array(); entries && !entries->empty())
                locator_.fail(std::string(array) + "[0]", entries->get(0)->source(),
                              "[[" + std::string(array) +
                                  "]] is a [shell] entry, not used by a "
                                  "[solid]",
                              solid_tables);
        if (const toml::node* node = root_.at_path("scene.static").node();
            node && node->value_or(false))
            locator_.fail("scene.static", node->source(),
                          "a [solid] scene runs in time (no static solve yet)", solid_tables);
    }

    // The energy densities, membrane stress and director angle are shell quantities.
    void check_solid_colour_field(const RenderSettings& settings) {
        const std::optional<Field> field = settings.draw.colour_field;
        if (field && !solid_has_field(*field))
            keys_.fail("render.field", "is a shell quantity, not defined for a [solid] block",
                       "\"none\", \"displacement\" or \"vertical_displacement\" with [solid]");
    }

    void read_solid(Scene& scene) {
        keys_.choice("solid.geometry"); // "block", the only one so far
        SolidSceneSpec solid;
        std::ranges::copy(keys_.vector<3>("solid.size"), solid.size);
        solid.spacing = keys_.number("solid.spacing");
        const double shortest = std::min({solid.size[0], solid.size[1], solid.size[2]});
        if (solid.spacing > shortest)
            keys_.fail("solid.spacing",
                       format_number(solid.spacing) + " m is larger than the block's shortest side",
                       "<= min(solid.size) = " + format_number(shortest) + " (m)");
        scene.solid = solid;
    }

    // A block is held by clamped faces: `type = "clamp"` and `face`, nothing else.
    void read_solid_constraints(Scene& scene) {
        const toml::array* entries = root_["constraint"].as_array();
        if (!entries) return;
        const KeyTable& keys = constraint_key_table();
        const std::string face_rule = allowed_values(key_spec(keys, "face"));
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const std::string label = "constraint[" + std::to_string(i) + "]";
            const toml::table& table = *entries->get(i)->as_table();
            TableReader entry(locator_, table, keys, label);
            const std::string_view type = key_spec(keys, "type").choices[entry.choice("type")];
            if (type != "clamp")
                entry.fail("type", "\"" + std::string(type) + "\" is a [shell] constraint",
                           "\"clamp\" with a face in a [solid] scene");
            for (const char* key : {"edge", "box", "plane", "at"})
                if (entry.has(key))
                    entry.fail(key, "is a [shell] selection, not used by a [solid]",
                               "face = \"x-\", \"x+\", \"y-\", \"y+\", \"z-\" or \"z+\" in "
                               "a [solid] scene");
            check_variant_keys(&table, keys, "", label, "type", type, "constraint type");
            if (!entry.has("face"))
                locator_.fail(label, table.source(), "gives no face", face_rule);
            ConstraintSpec constraint;
            constraint.label = label;
            constraint.location = locator_.where(label, table.source());
            constraint.kind = ConstraintKind::clamp;
            constraint.selection.face = face_of(entry.choice("face", type));
            scene.constraints.push_back(constraint);
        }
    }

    void read_scene(Scene& scene) {
        const std::optional<std::string> name = keys_.optional_text("scene.name");
        scene.name = name.value_or(std::filesystem::path(locator_.file()).stem().string());
        if (name && (name->empty() || name->find('/') != std::string::npos))
            keys_.fail("scene.name", "\"" + *name + "\" cannot name an output directory",
                       allowed_values(key_spec(scene_key_table(), "scene.name")));
        if (scene.static_solve) {
            if (keys_.has("scene.duration"))
                keys_.fail("scene.duration",
                           "is not used by a static solve (scene.static = true): it iterates "
                           "to equilibrium, up to static.max_iterations iterations",
                           "no scene.duration with scene.static = true");
            scene.static_method = static_cast<StaticMethod>(keys_.choice("static.method"));
            if (scene.static_linear && scene.static_method != StaticMethod::newton)
                keys_.fail("static.method",
                           "\"" + std::string(method_name(scene.static_method)) +
                               "\" cannot give the linear response: static.linear solves "
                               "K0 u = f with the Newton tangent",
                           "\"newton\" with static.linear = true");
            if (scene.static_load_scale == 0.0)
                keys_.fail("static.load_scale", "is 0: no load to solve for",
                           allowed_values(key_spec(scene_key_table(), "static.load_scale")));
            read_arc_length_keys(scene);
        } else {
            for (const char* key :
                 {"static.tolerance", "static.max_iterations", "static.load_steps", "static.linear",
                  "static.method", "static.load_scale", "static.write_increments",
                  "static.arc_length", "static.max_load_factor", "static.arc_steps"})
                if (keys_.has(key))
                    keys_.fail(key, "is used only by a static solve", "with scene.static = true");
            scene.duration = keys_.number("scene.duration");
        }
    }

    static std::string_view method_name(StaticMethod method) {
        return key_spec(scene_key_table(), "static.method")
            .choices[static_cast<std::size_t>(method)];
    }

    // The arc-length keys go with static.method = "arc_length" only, and load_steps not with it:
    // its steps follow static.arc_length.
    void read_arc_length_keys(const Scene& scene) {
        if (scene.static_method == StaticMethod::arc_length) {
            if (keys_.has("static.load_steps"))
                keys_.fail("static.load_steps",
                           "is not used by static.method = \"arc_length\", whose steps follow "
                           "the path by static.arc_length",
                           "static.arc_length, static.max_load_factor and static.arc_steps "
                           "with arc_length");
            return;
        }
        for (const char* key : {"static.arc_length", "static.max_load_factor", "static.arc_steps"})
            if (keys_.has(key))
                keys_.fail(key,
                           "is used only by static.method = \"arc_length\" (this scene's is \"" +
                               std::string(method_name(scene.static_method)) + "\")",
                           "with static.method = \"arc_length\"");
    }

    void read_shell(Scene& scene) {
        const KeySpec& geometry_spec = key_spec(scene_key_table(), "shell.geometry");
        const std::size_t choice = keys_.choice("shell.geometry");
        const std::string_view geometry = geometry_spec.choices[choice];
        check_variant_keys(root_["shell"].as_table(), scene_key_table(), "shell", "", "geometry",
                           geometry, "geometry");
        ShellSpec& shell = scene.shell;
        shell.kind = geometry_keywords[choice].value;
        if (shell.kind != GeometryKind::mesh)
            scene.spacing = keys_.number("shell.spacing", geometry);
        switch (shell.kind) {
        case GeometryKind::rectangle: {
            const auto size = keys_.vector<2>("shell.size", geometry);
            scene.size[0] = size[0];
            scene.size[1] = size[1];
            const double shorter_side = std::min(size[0], size[1]);
            if (scene.spacing > shorter_side)
                keys_.fail("shell.spacing",
                           format_number(scene.spacing) +
                               " m is larger than the plate's shorter side",
                           "<= min(shell.size) = " + format_number(shorter_side) + " (m)");
            break;
        }
        case GeometryKind::cylinder:
            shell.radius = keys_.number("shell.radius", geometry);
            shell.length = keys_.number("shell.length", geometry);
            shell.angle = keys_.number("shell.angle", geometry) * degree;
            break;
        case GeometryKind::sphere_cap:
        case GeometryKind::hemisphere: {
            shell.radius = keys_.number("shell.radius", geometry);
            const double extent = shell.kind == GeometryKind::hemisphere
                                      ? 90.0
                                      : keys_.number("shell.extent", geometry);
            const double hole = keys_.number("shell.hole", geometry);
            if (hole >= extent)
                keys_.fail("shell.hole",
                           format_number(hole) + " deg is not below the extent " +
                               format_number(extent) + " deg",
                           "0 <= hole < extent (deg)");
            const double azimuth = keys_.number("shell.azimuth", geometry);
            if (azimuth < 360.0 && hole == 0.0)
                keys_.fail("shell.azimuth",
                           format_number(azimuth) +
                               " deg: a cap without a hole must span the full azimuth",
                           "360 without shell.hole, (0, 360] with one (deg)");
            shell.extent = extent * degree;
            shell.hole = hole * degree;
            shell.azimuth = azimuth * degree;
            break;
        }
        case GeometryKind::annulus:
        case GeometryKind::disc:
            read_polar(scene, geometry);
            break;
        case GeometryKind::mesh: {
            const std::string file = keys_.text("shell.file", geometry);
            if (file.empty())
                keys_.fail("shell.file", "is empty",
                           allowed_values(key_spec(scene_key_table(), "shell.file", geometry)));
            const std::filesystem::path path(file);
            shell.mesh_file =
                path.is_absolute()
                    ? file
                    : (std::filesystem::path(locator_.file()).parent_path() / path).string();
            shell.mesh_scale = keys_.number("shell.scale", geometry);
            const toml::node* node = root_.at_path("shell.file").node();
            shell.location = locator_.where("shell.file", node->source());
            break;
        }
        }
        const auto axis = keys_.direction("shell.rotate_axis");
        axis_angle_rotation(axis, keys_.number("shell.rotate_angle") * degree, shell.rotation);
    }

    // An annulus (inner_radius, outer_radius) or a disc (radius), optionally slit.
    void read_polar(Scene& scene, std::string_view geometry) {
        ShellSpec& shell = scene.shell;
        const bool annulus = shell.kind == GeometryKind::annulus;
        if (annulus) {
            shell.inner_radius = keys_.number("shell.inner_radius", geometry);
            shell.radius = keys_.number("shell.outer_radius", geometry);
            if (shell.inner_radius >= shell.radius)
                keys_.fail("shell.inner_radius",
                           format_number(shell.inner_radius) + " m is not below the outer radius " +
                               format_number(shell.radius) + " m",
                           "0 < inner_radius < outer_radius (m)");
        } else {
            shell.radius = keys_.number("shell.radius", geometry);
        }
        shell.slit = keys_.boolean("shell.slit", geometry);
        const double width = shell.radius - shell.inner_radius;
        if (scene.spacing > width)
            keys_.fail(
                "shell.spacing",
                format_number(scene.spacing) + " m is larger than the " +
                    (annulus ? "annulus's width" : "disc's radius"),
                "<= " + std::string(annulus ? "outer_radius - inner_radius" : "shell.radius") +
                    " = " + format_number(width) + " (m)");
    }

    void read_model(Scene& scene) {
        scene.rotations =
            keys_.choice("model.rotations") == 0 ? Rotations::small : Rotations::finite;
        scene.transverse_shear = keys_.choice("model.transverse_shear") == 0
                                     ? TransverseShear::bond
                                     : TransverseShear::stencil;
        scene.across_bond =
            keys_.choice("model.across_bond") == 0 ? AcrossBond::chords : AcrossBond::stencil;
        if (scene.transverse_shear == TransverseShear::stencil &&
            keys_.has("model.shear_stabilization"))
            keys_.fail("model.shear_stabilization",
                       "is used only with the bond shear: the stencil shear has none",
                       "model.transverse_shear = \"bond\"");
    }

    // Rejects every key of the table (below the registry prefix) that the chosen variant does
    // not use, naming the keys it does use.
    void check_variant_keys(const toml::table* table, const KeyTable& keys,
                            const std::string& prefix, const std::string& shown_prefix,
                            std::string_view chooser, std::string_view variant,
                            const std::string& what) const {
        if (!table) return;
        for (auto&& [key, node] : *table) {
            if (key.str() == chooser) continue;
            const std::string path = join_path(prefix, key.str());
            const bool used =
                std::any_of(keys.keys.begin(), keys.keys.end(), [&](const KeySpec& s) {
                    return (s.path == path || s.path.starts_with(path + ".")) &&
                           used_by(s, variant);
                });
            if (!used)
                locator_.fail(join_path(shown_prefix, path), key.source(),
                              "not used by " + what + " \"" + std::string(variant) + "\"",
                              "with " + std::string(chooser) + " = \"" + std::string(variant) +
                                  "\": " + keys_for(keys, prefix, chooser, variant));
        }
    }

    static std::string keys_for(const KeyTable& keys, const std::string& prefix,
                                std::string_view chooser, std::string_view variant) {
        std::vector<std::string> names;
        for (const KeySpec& spec : keys.keys) {
            std::string_view rest = spec.path;
            if (!prefix.empty()) {
                if (!rest.starts_with(prefix + ".")) continue;
                rest.remove_prefix(prefix.size() + 1);
            }
            const std::string name(rest.substr(0, rest.find('.')));
            if (name == chooser || !used_by(spec, variant)) continue;
            if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
        }
        std::string text;
        for (const std::string& name : names)
            text += (text.empty() ? "" : ", ") + name;
        return text.empty() ? "no other keys" : text;
    }

    // The entry's `edge`, `box`, `plane` or `at` (exactly one).
    Selection read_selection(const Scene& scene, TableReader& entry, const toml::table& table,
                             const std::string& label, std::string_view variant) {
        const std::string rule(key_spec(constraint_key_table(), "box").rule);
        if (entry.has("face"))
            entry.fail("face", "selects a face of a [solid] block; this scene has a [shell]",
                       "edge, box, plane or at");
        std::vector<std::string> given;
        for (const char* key : {"edge", "box", "plane", "at"})
            if (entry.has(key)) given.push_back(key);
        if (given.size() != 1)
            locator_.fail(label, table.source(),
                          given.empty() ? "gives no selection (neither edge, box, plane nor at)"
                                        : "gives both " + given[0] + " and " + given[1],
                          rule);
        const bool rectangle = scene.shell.kind == GeometryKind::rectangle;
        Selection selection;
        if (entry.has("edge")) {
            const std::size_t choice = entry.choice("edge", variant);
            if (choice < rectangle_edges) {
                if (!rectangle)
                    entry.fail("edge", "selects a side of a rectangle; this geometry has none",
                               polar_edge_rule(scene.shell));
                selection.edge = edge_of(choice);
            } else {
                selection.polar_edge = polar_edge_of(choice);
                const bool polar = is_polar(scene.shell.kind);
                const bool fits = polar &&
                                  (selection.polar_edge != PolarEdge::inner ||
                                   scene.shell.kind == GeometryKind::annulus) &&
                                  (selection.polar_edge == PolarEdge::inner ||
                                   selection.polar_edge == PolarEdge::outer || scene.shell.slit);
                if (!fits)
                    entry.fail(
                        "edge",
                        "\"" +
                            std::string(key_spec(constraint_key_table(), "edge").choices[choice]) +
                            "\" " + polar_edge_reason(scene.shell, *selection.polar_edge),
                        rectangle ? "\"x-\", \"x+\", \"y-\" or \"y+\", or box, plane or at"
                                  : polar_edge_rule(scene.shell));
            }
        } else if (entry.has("box")) {
            const PointValue lo = entry.point("box.min", variant);
            const PointValue hi = entry.point("box.max", variant);
            if (lo.components != hi.components)
                entry.fail("box.max",
                           "has " + std::to_string(hi.components) + " components, box.min " +
                               std::to_string(lo.components),
                           "both [x, y] or both [x, y, z]");
            for (std::size_t i = 0; i < lo.components; ++i)
                if (lo.value[i] > hi.value[i])
                    entry.fail("box.min",
                               "box.min " + vector_text(lo.value.data(), lo.components) +
                                   " exceeds box.max " +
                                   vector_text(hi.value.data(), hi.components),
                               "box.min <= box.max componentwise");
            constexpr double all_z = std::numeric_limits<double>::infinity();
            Box box{{lo.value[0], lo.value[1], -all_z}, {hi.value[0], hi.value[1], all_z}};
            if (lo.components == 3) box.lo[2] = lo.value[2], box.hi[2] = hi.value[2];
            selection.box = box;
        } else if (entry.has("plane")) {
            Plane plane;
            std::ranges::copy(entry.vector<3>("plane.point", variant), plane.point);
            std::ranges::copy(entry.direction("plane.normal", variant), plane.normal);
            selection.plane = plane;
        } else {
            const PointValue at = entry.point("at", variant);
            if (at.components == 2 && !is_flat(scene.shell.kind))
                entry.fail("at", "[x, y] is a point of a flat shell", "[x, y, z] (m)");
            selection.at = at.value;
            selection.at_on_plate = at.components == 2;
        }
        return selection;
    }

    template <class Read>
    void for_each_entry(const std::string& array, const KeyTable& keys, Read read) {
        const toml::array* entries = root_[array].as_array();
        if (!entries) return;
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const std::string label = array + "[" + std::to_string(i) + "]";
            const toml::table& table = *entries->get(i)->as_table();
            TableReader entry(locator_, table, keys, label);
            const std::string_view type = key_spec(keys, "type").choices[entry.choice("type")];
            check_variant_keys(&table, keys, "", label, "type", type, array + " type");
            read(entry, table, label, type);
        }
    }

    void read_constraints(Scene& scene) {
        for_each_entry(
            "constraint", constraint_key_table(),
            [&](TableReader& entry, const toml::table& table, const std::string& label,
                std::string_view type) {
                ConstraintSpec constraint;
                constraint.label = label;
                constraint.location = locator_.where(label, table.source());
                constraint.kind = constraint_keywords[entry.choice("type")].value;
                constraint.selection = read_selection(scene, entry, table, label, type);
                if (constraint.kind == ConstraintKind::symmetry ||
                    constraint.kind == ConstraintKind::diaphragm) {
                    if (entry.has("normal"))
                        std::ranges::copy(entry.direction("normal", type), constraint.normal);
                    else if (constraint.selection.plane)
                        std::copy_n(constraint.selection.plane->normal, 3, constraint.normal);
                    else
                        locator_.fail(label, table.source(),
                                      "normal: missing: a " + std::string(type) +
                                          " needs a normal unless its selection is a plane",
                                      "normal = [x, y, z], or plane = {point, normal}");
                } else if (constraint.kind == ConstraintKind::prescribed) {
                    std::ranges::copy(entry.vector<3>("velocity", type), constraint.velocity);
                    constraint.ramp = read_ramp(entry, type);
                    if (entry.has("stop")) constraint.stop = entry.number("stop", type);
                    constraint.hold_director = entry.choice("hold", type) == 1;
                }
                scene.constraints.push_back(constraint);
            });
    }

    static Ramp read_ramp(TableReader& entry, std::string_view type) {
        Ramp ramp;
        ramp.start = entry.number("ramp.start", type);
        ramp.duration = entry.number("ramp.duration", type);
        return ramp;
    }

    void read_loads(Scene& scene) {
        for_each_entry(
            "load", load_key_table(),
            [&](TableReader& entry, const toml::table& table, const std::string& label,
                std::string_view type) {
                const LoadKeyword& keyword = load_keywords[entry.choice("type")];
                LoadEntry load;
                load.label = label;
                load.location = locator_.where(label, table.source());
                load.type = keyword.value;
                if (keyword.vector_key.empty())
                    load.pressure = entry.number("pressure", type);
                else
                    std::ranges::copy(entry.vector<3>(keyword.vector_key, type), load.vector);
                if (keyword.selects_masters)
                    load.selection = read_selection(scene, entry, table, label, type);
                // A line load shares its force by the lengths between its masters ordered
                // along one axis, which a closed circle does not have.
                const std::optional<PolarEdge> rim = load.selection.polar_edge;
                if (load.type == LoadKind::line &&
                    (rim == PolarEdge::inner || rim == PolarEdge::outer))
                    entry.fail("edge", "a line load runs along a straight line; a rim is a circle",
                               "\"phi-\" or \"phi+\" (a slit's lip), or a box or plane "
                               "along a straight line");
                load.ramp = read_ramp(entry, type);
                if (entry.has("ramp.end")) {
                    load.ramp.end = entry.number("ramp.end", type);
                    if (!(load.ramp.end > load.ramp.start + load.ramp.duration))
                        entry.fail("ramp.end",
                                   "must come after the ramp is complete (" +
                                       format_number(load.ramp.start + load.ramp.duration) + " s)",
                                   "ramp.end > ramp.start + ramp.duration");
                }
                scene.loads.push_back(load);
            });
    }

    void read_obstacles(Scene& scene) {
        for_each_entry(
            "obstacle", obstacle_key_table(),
            [&](TableReader& entry, const toml::table&, const std::string&, std::string_view type) {
                Obstacle obstacle;
                obstacle.kind = obstacle_keywords[entry.choice("type")].value;
                switch (obstacle.kind) {
                case ObstacleKind::plane:
                    std::ranges::copy(entry.vector<3>("point", type), obstacle.center);
                    std::ranges::copy(entry.direction("normal", type), obstacle.axis);
                    break;
                case ObstacleKind::sphere:
                    std::ranges::copy(entry.vector<3>("center", type), obstacle.center);
                    obstacle.radius = entry.number("radius", type);
                    break;
                case ObstacleKind::box: {
                    const auto lo = entry.vector<3>("min", type);
                    const auto hi = entry.vector<3>("max", type);
                    for (int i = 0; i < 3; ++i) {
                        if (!(lo[i] < hi[i]))
                            entry.fail("min",
                                       "min " + vector_text(lo.data(), 3) + " is not below max " +
                                           vector_text(hi.data(), 3),
                                       "min < max componentwise");
                        obstacle.center[i] = 0.5 * (lo[i] + hi[i]);
                        obstacle.half_extent[i] = 0.5 * (hi[i] - lo[i]);
                    }
                    break;
                }
                case ObstacleKind::cylinder:
                    std::ranges::copy(entry.vector<3>("center", type), obstacle.center);
                    std::ranges::copy(entry.direction("axis", type), obstacle.axis);
                    obstacle.radius = entry.number("radius", type);
                    obstacle.half_extent[0] = 0.5 * entry.number("length", type);
                    break;
                }
                scene.obstacles.push_back(obstacle);
            });
    }

    void read_damping_and_contact(Scene& scene) {
        read_obstacles(scene);
        if (scene.self_contact.enabled && scene.static_solve &&
            scene.static_method != StaticMethod::relaxation)
            keys_.fail("self_contact.enabled",
                       std::string("cannot be true in ") +
                           (scene.static_method == StaticMethod::newton
                                ? "a Newton static solve"
                                : "an arc-length static solve") +
                           ": its tangent couples only stencil neighbours",
                       "static.method = \"relaxation\" with self-contact");
        if (!scene.self_contact.enabled) {
            for (const char* key : {"self_contact.distance", "self_contact.stiffness"})
                if (keys_.has(key))
                    keys_.fail(key, "is used only with self_contact.enabled = true",
                               "self_contact.enabled = true");
        }
        if (scene.obstacles.empty() && !scene.self_contact.enabled) {
            for (const char* key : {"contact.stiffness", "contact.friction", "contact.distance"})
                if (keys_.has(key))
                    keys_.fail(key, "is unused: the scene has no [[obstacle]] and no self-contact",
                               "an [[obstacle]] or self_contact.enabled = true");
        }
    }

    void read_initial(Scene& scene) {
        const KeySpec& type_spec = key_spec(scene_key_table(), "initial.type");
        const std::string_view type = type_spec.choices[keys_.choice("initial.type")];
        check_variant_keys(root_["initial"].as_table(), scene_key_table(), "initial", "", "type",
                           type, "initial type");
        if (scene.solid && type != "rest" && type != "uniform" && type != "cantilever_mode")
            keys_.fail("initial.type", "\"" + std::string(type) + "\" is a [shell] start",
                       "\"rest\", \"uniform\" or \"cantilever_mode\" with [solid]");
        if (type == "rest") {
            scene.initial = RestStart{};
        } else if (type == "cantilever_mode") {
            if (!scene.solid && scene.shell.kind != GeometryKind::rectangle)
                keys_.fail(
                    "initial.type",
                    "\"cantilever_mode\" is the mode of a rectangular plate clamped at x = 0",
                    "another initial type for this geometry");
            scene.initial = CantileverModeStart{keys_.number("initial.amplitude", type)};
        } else if (type == "uniform") {
            UniformStart start;
            std::ranges::copy(keys_.vector<3>("initial.velocity", type), start.velocity);
            scene.initial = start;
        } else if (type == "checkerboard") {
            CheckerboardStart start;
            std::ranges::copy(keys_.vector<3>("initial.velocity", type), start.velocity);
            scene.initial = start;
        } else if (type == "spin") {
            scene.initial = read_spin(type);
        } else {
            RandomPerturbation random;
            random.seed = static_cast<std::uint64_t>(keys_.integer("initial.seed", type));
            random.displacement = keys_.number("initial.displacement", type);
            random.velocity = keys_.number("initial.velocity", type);
            random.rotation = keys_.number("initial.rotation", type);
            random.angular_velocity = keys_.number("initial.angular_velocity", type);
            scene.initial = random;
        }
    }

    SpinStart read_spin(std::string_view type) {
        SpinStart spin;
        spin.rate = keys_.number("initial.rate", type);
        const auto axis = keys_.direction("initial.axis", type);
        std::ranges::copy(axis, spin.axis);
        spin.center = keys_.optional_vector<3>("initial.center", type);
        return spin;
    }

    void read_probes(Scene& scene) {
        const toml::array* entries = root_["probe"].as_array();
        if (!entries) return;
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const std::string label = "probe[" + std::to_string(i) + "]";
            TableReader entry(locator_, *entries->get(i)->as_table(), probe_key_table(), label);
            ProbeSpec probe;
            probe.name = entry.text("name");
            const std::string rule = allowed_values(key_spec(probe_key_table(), "name"));
            const bool valid_name =
                !probe.name.empty() &&
                std::all_of(probe.name.begin(), probe.name.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                });
            if (!valid_name)
                entry.fail("name", "\"" + probe.name + "\" is not a valid probe name", rule);
            for (std::size_t j = 0; j < scene.probes.size(); ++j)
                if (scene.probes[j].name == probe.name)
                    entry.fail("name",
                               "duplicate probe name \"" + probe.name + "\" (probe[" +
                                   std::to_string(j) + "] has it)",
                               rule);
            const PointValue at = entry.point("at");
            if (at.components == 2) {
                if (scene.solid)
                    entry.fail("at", "[x, y] is a point of a [shell] rectangle",
                               "[x, y, z] (m) in a [solid] block");
                if (!is_flat(scene.shell.kind))
                    entry.fail("at", "[x, y] is a point of a flat shell", "[x, y, z] (m)");
                const auto& p = at.value;
                if (is_polar(scene.shell.kind)) {
                    const double r = std::hypot(p[0], p[1]);
                    const double inner = scene.shell.inner_radius, outer = scene.shell.radius;
                    if (r < inner || r > outer)
                        entry.fail("at",
                                   "[" + format_number(p[0]) + ", " + format_number(p[1]) +
                                       "] lies outside the plate",
                                   format_number(inner) +
                                       " <= |[x, y]| <= " + format_number(outer) + " (m)");
                } else if (p[0] < 0 || p[0] > scene.size[0] || p[1] < 0 || p[1] > scene.size[1])
                    entry.fail("at",
                               "[" + format_number(p[0]) + ", " + format_number(p[1]) +
                                   "] lies outside the plate",
                               "0 <= x <= " + format_number(scene.size[0]) +
                                   ", 0 <= y <= " + format_number(scene.size[1]) + " (m)");
            }
            std::ranges::copy(at.value, probe.at);
            probe.on_plate = at.components == 2;
            scene.probes.push_back(probe);
        }
    }

    void read_render(RenderSettings& settings) {
        render::DrawOptions& draw = settings.draw;
        const auto background = keys_.vector<3>("render.background");
        draw.background = {static_cast<float>(background[0]), static_cast<float>(background[1]),
                           static_cast<float>(background[2])};
        draw.colour_field = field_keywords[keys_.choice("render.field")].value;
        const auto range = keys_.range("render.range");
        draw.automatic_range = !range;
        if (range) {
            draw.range_min = (*range)[0];
            draw.range_max = (*range)[1];
        }
    }

    void read_camera(const Scene& scene, render::Camera& camera) {
        camera.projection = keys_.choice("camera.projection") == 0
                                ? render::Projection::perspective
                                : render::Projection::orthographic;
        const auto target = keys_.optional_vector<3>("camera.target");
        camera.auto_target = !target;
        // Without a target the renderer centres its view near the shell's centre; the plate's
        // centre (or the placement's origin for other geometries) stands in for it in the
        // look-at checks below.
        std::array<double, 3> centre{scene.shell.translate[0], scene.shell.translate[1],
                                     scene.shell.translate[2]};
        if (scene.solid)
            centre = {scene.solid->size[0] / 2, scene.solid->size[1] / 2, scene.solid->size[2] / 2};
        else if (scene.shell.kind == GeometryKind::rectangle)
            centre = {scene.size[0] / 2, scene.size[1] / 2, 0.0};
        std::ranges::copy(target.value_or(centre), camera.target);

        const auto position = keys_.optional_vector<3>("camera.position");
        const std::string up_rule = allowed_values(key_spec(scene_key_table(), "camera.up"));
        if (!position) {
            if (keys_.has("camera.up"))
                keys_.fail("camera.up", "is used only with camera.position", up_rule);
            return;
        }
        camera.look_at = true;
        std::ranges::copy(*position, camera.position);
        const auto up = keys_.vector<3>("camera.up");
        std::ranges::copy(up, camera.up);
        const double view[3] = {camera.target[0] - camera.position[0],
                                camera.target[1] - camera.position[1],
                                camera.target[2] - camera.position[2]};
        const double view_length = std::hypot(view[0], view[1], view[2]);
        if (view_length == 0.0)
            keys_.fail("camera.position", "is the target: the camera has no view direction",
                       allowed_values(key_spec(scene_key_table(), "camera.position")));
        const double cross[3] = {view[1] * up[2] - view[2] * up[1],
                                 view[2] * up[0] - view[0] * up[2],
                                 view[0] * up[1] - view[1] * up[0]};
        const double up_length = std::hypot(up[0], up[1], up[2]);
        if (std::hypot(cross[0], cross[1], cross[2]) <= 1e-9 * view_length * up_length)
            keys_.fail("camera.up",
                       up_length == 0.0 ? "is zero" : "is parallel to the view direction", up_rule);
    }

    const Locator& locator_;
    const toml::table& root_;
    TableReader keys_;
};

} // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
    return SceneSource(path).load(overrides);
}

struct SceneSource::Parsed {
    std::string text;
};

SceneSource::SceneSource(std::string path)
    : path_(std::move(path)), parsed_(std::make_unique<const Parsed>(read_scene_file(path_))) {
    parse_scene_text(parsed_->text, path_); // syntax errors now, not at the first load()
}
SceneSource::~SceneSource() = default;
SceneSource::SceneSource(SceneSource&&) noexcept = default;
SceneSource& SceneSource::operator=(SceneSource&&) noexcept = default;

Scene SceneSource::load(const std::vector<std::string>& overrides) const {
    toml::table root = parse_scene_text(parsed_->text, path_);
    const Locator locator(path_, apply_overrides(root, overrides));
    return SceneReader(locator, root).read();
}

std::optional<std::string>
SceneSource::value_text(const std::string& key, const std::vector<std::string>& overrides) const {
    const KeyReference reference = key_reference(key);
    toml::table root = parse_scene_text(parsed_->text, path_);
    apply_overrides(root, overrides);
    if (const toml::node* node = root.at_path(reference.canonical).node()) {
        std::ostringstream text;
        node->visit([&](const auto& value) { text << value; });
        return text.str();
    }
    const KeySpec* spec = find_key(*reference.table, reference.path);
    if (spec && spec->presence == Presence::defaulted) return std::string(spec->default_value);
    return std::nullopt;
}

} // namespace hmps
