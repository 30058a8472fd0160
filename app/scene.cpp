#include "scene.hpp"

#include "errors.hpp"
#include "number_format.hpp"
#include "overrides.hpp"
#include "parameters.hpp"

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
        for (const KeyTable* entries : {&constraint_key_table(), &probe_key_table()})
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
        return checked_number(spec, value_node(spec), shown(path));
    }

    long long integer(std::string_view path, std::string_view only_for = {}) {
        const KeySpec& spec = key_spec(keys_, path, only_for);
        const toml::node& node = value_node(spec);
        if (!node.is_integer()) type_error(spec, node, shown(path));
        const long long value = *node.value<long long>();
        check_range(spec, static_cast<double>(value), node, shown(path));
        return value;
    }

    bool boolean(std::string_view path) {
        const KeySpec& spec = key_spec(keys_, path);
        const toml::node& node = value_node(spec);
        if (!node.is_boolean()) type_error(spec, node, shown(path));
        return *node.value<bool>();
    }

    std::optional<std::string> optional_text(std::string_view path) {
        const KeySpec& spec = key_spec(keys_, path);
        const toml::node* node = lookup(spec);
        if (!node) return std::nullopt;
        if (!node->is_string()) type_error(spec, *node, shown(path));
        return *node->value<std::string>();
    }
    std::string text(std::string_view path) { return optional_text(path).value(); }

    // The chosen option's index in the key's choices.
    std::size_t choice(std::string_view path) {
        const KeySpec& spec = key_spec(keys_, path);
        const toml::node& node = value_node(spec);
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
        const toml::node* node = lookup(spec);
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

  private:
    // For keys read as always present: the key's node or its registry default.
    const toml::node& value_node(const KeySpec& spec) {
        if (const toml::node* node = lookup(spec)) return *node;
        throw std::logic_error("scene key " + std::string(spec.path) + " has no default");
    }

    // The key's node; its registry default when absent; nullptr when absent without one.
    const toml::node* lookup(const KeySpec& spec) {
        if (const toml::node* node = table_.at_path(spec.path).node()) return node;
        switch (spec.presence) {
        case Presence::required:
            missing(spec);
        case Presence::defaulted:
            defaults_.push_back(toml::parse("v = " + std::string(spec.default_value)));
            return defaults_.back().get("v");
        case Presence::derived:
        case Presence::alternative:
            return nullptr;
        }
        return nullptr;
    }

    [[noreturn]] void missing(const KeySpec& spec) const {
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
            context = "for initial type \"" + std::string(spec.only_for) + "\"";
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
            if (name == "constraint" || name == "probe") {
                check_entries(name, node, key.source());
                continue;
            }
            check_key(scene_key_table(), "", name, "", node, key.source());
        }
    }

  private:
    void check_entries(const std::string& name, const toml::node& node,
                       const toml::source_region& key_source) {
        const KeyTable& keys = name == "constraint" ? constraint_key_table() : probe_key_table();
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

toml::table parse_scene_file(const std::string& path) {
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
    try {
        return toml::parse(content.str(), std::string_view(path));
    } catch (const toml::parse_error& error) {
        std::string description(error.description());
        std::replace(description.begin(), description.end(), '\n', ' ');
        throw InputError(path + ":" + std::to_string(error.source().begin.line) + ":" +
                         std::to_string(error.source().begin.column) +
                         ": TOML syntax error: " + description);
    }
}

Support support_of(std::size_t choice) {
    constexpr Support supports[] = {Support::clamp, Support::pin, Support::free};
    return supports[choice];
}

Edge edge_of(std::size_t choice) {
    constexpr Edge edges[] = {Edge::x_min, Edge::x_max, Edge::y_min, Edge::y_max};
    return edges[choice];
}

// render.field's choices in registry order: "none", then one per engine field.
std::optional<Field> field_of(std::size_t choice) {
    constexpr Field fields[] = {Field::displacement,
                                Field::vertical_displacement,
                                Field::membrane_energy_density,
                                Field::bending_energy_density,
                                Field::von_mises,
                                Field::director_angle};
    if (choice == 0) return std::nullopt;
    return fields[choice - 1];
}

class SceneReader {
  public:
    SceneReader(const Locator& locator, const toml::table& root)
        : locator_(locator), root_(root), keys_(locator, root, scene_key_table(), "") {}

    Scene read() {
        KnownKeyCheck(locator_).check_scene(root_);
        Scene scene;
        scene.file = locator_.file();
        read_scene(scene);
        read_shell(scene);
        read_material(scene);
        read_model(scene);
        read_stepping(scene);
        read_constraints(scene);
        read_initial(scene);
        read_probes(scene);
        read_render(scene.render);
        read_camera(scene, scene.render.camera);
        return scene;
    }

  private:
    void read_scene(Scene& scene) {
        const std::optional<std::string> name = keys_.optional_text("scene.name");
        scene.name = name.value_or(std::filesystem::path(locator_.file()).stem().string());
        if (name && (name->empty() || name->find('/') != std::string::npos))
            keys_.fail("scene.name", "\"" + *name + "\" cannot name an output directory",
                       allowed_values(key_spec(scene_key_table(), "scene.name")));
        scene.duration = keys_.number("scene.duration");
    }

    void read_shell(Scene& scene) {
        keys_.choice("shell.geometry"); // "rectangle" is the only geometry so far
        const auto size = keys_.vector<2>("shell.size");
        scene.size[0] = size[0];
        scene.size[1] = size[1];
        scene.spacing = keys_.number("shell.spacing");
        const double shorter_side = std::min(size[0], size[1]);
        if (scene.spacing > shorter_side)
            keys_.fail("shell.spacing",
                       format_number(scene.spacing) + " m is larger than the plate's shorter side",
                       "<= min(shell.size) = " + format_number(shorter_side) + " (m)");
        scene.thickness = keys_.number("shell.thickness");
    }

    void read_material(Scene& scene) {
        scene.material.young = keys_.number("material.young");
        scene.material.poisson = keys_.number("material.poisson");
        scene.material.density = keys_.number("material.density");
    }

    void read_model(Scene& scene) {
        scene.rotations =
            keys_.choice("model.rotations") == 0 ? Rotations::small : Rotations::finite;
        scene.theta_max = keys_.number("model.theta_max");
        scene.rotary_inertia_scaling = keys_.boolean("model.rotary_inertia_scaling");
    }

    void read_stepping(Scene& scene) {
        scene.safety = keys_.number("time.safety");
        scene.energy_growth = keys_.number("checks.energy_growth");
        scene.check_interval = static_cast<int>(
            std::min<long long>(keys_.integer("checks.interval"), std::numeric_limits<int>::max()));
        scene.output_interval = keys_.number("output.interval");
    }

    void read_constraints(Scene& scene) {
        const toml::array* entries = root_["constraint"].as_array();
        if (!entries) return;
        for (std::size_t i = 0; i < entries->size(); ++i) {
            const std::string label = "constraint[" + std::to_string(i) + "]";
            const toml::table& table = *entries->get(i)->as_table();
            TableReader entry(locator_, table, constraint_key_table(), label);
            ConstraintSpec constraint;
            constraint.label = label;
            constraint.location = locator_.where(label, table.source());
            constraint.support = support_of(entry.choice("type"));
            const std::string rule(key_spec(constraint_key_table(), "edge").rule);
            if (entry.has("edge") == entry.has("box"))
                locator_.fail(label, table.source(),
                              entry.has("edge") ? "gives both edge and box"
                                                : "gives neither edge nor box",
                              rule);
            if (entry.has("edge")) {
                constraint.edge = edge_of(entry.choice("edge"));
            } else {
                const auto lo = entry.vector<2>("box.min");
                const auto hi = entry.vector<2>("box.max");
                if (lo[0] > hi[0] || lo[1] > hi[1])
                    entry.fail("box.min", "box.min exceeds box.max in x or y",
                               "box.min <= box.max componentwise");
                constexpr double all_z = std::numeric_limits<double>::infinity();
                constraint.box = Box{{lo[0], lo[1], -all_z}, {hi[0], hi[1], all_z}};
            }
            scene.constraints.push_back(constraint);
        }
    }

    void read_initial(Scene& scene) {
        const KeySpec& type_spec = key_spec(scene_key_table(), "initial.type");
        const std::string_view type = type_spec.choices[keys_.choice("initial.type")];
        if (const toml::table* initial = root_["initial"].as_table())
            for (auto&& [key, node] : *initial) {
                const std::string path = "initial." + std::string(key.str());
                if (key.str() != "type" && !find_key(scene_key_table(), path, type))
                    locator_.fail(path, key.source(),
                                  "not used by initial type \"" + std::string(type) + "\"",
                                  "with type = \"" + std::string(type) + "\": " + keys_for(type));
            }
        if (type == "rest") {
            scene.initial = RestStart{};
        } else if (type == "cantilever_mode") {
            scene.initial = CantileverModeStart{keys_.number("initial.amplitude", type)};
        } else if (type == "uniform") {
            UniformStart start;
            std::ranges::copy(keys_.vector<3>("initial.velocity", type), start.velocity);
            scene.initial = start;
        } else if (type == "spin") {
            scene.initial = read_spin(scene, type);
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

    SpinStart read_spin(const Scene& scene, std::string_view type) {
        SpinStart spin;
        spin.rate = keys_.number("initial.rate", type);
        const auto axis = keys_.vector<3>("initial.axis", type);
        const double length = std::hypot(axis[0], axis[1], axis[2]);
        if (length == 0.0)
            keys_.fail("initial.axis", "the axis is zero",
                       allowed_values(key_spec(scene_key_table(), "initial.axis")));
        for (int i = 0; i < 3; ++i)
            spin.axis[i] = axis[i] / length;
        const auto center = keys_.optional_vector<3>("initial.center", type);
        const std::array<double, 3> plate_centre{scene.size[0] / 2, scene.size[1] / 2, 0.0};
        std::ranges::copy(center.value_or(plate_centre), spin.center);
        return spin;
    }

    static std::string keys_for(std::string_view type) {
        std::string text;
        for (const KeySpec& spec : scene_key_table().keys)
            if (spec.only_for == type)
                text += (text.empty() ? "" : ", ") +
                        std::string(spec.path.substr(std::string_view("initial.").size()));
        return text.empty() ? "no other keys" : text;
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
            const auto at = entry.vector<2>("at");
            if (at[0] < 0 || at[0] > scene.size[0] || at[1] < 0 || at[1] > scene.size[1])
                entry.fail("at",
                           "[" + format_number(at[0]) + ", " + format_number(at[1]) +
                               "] lies outside the plate",
                           "0 <= x <= " + format_number(scene.size[0]) +
                               ", 0 <= y <= " + format_number(scene.size[1]) + " (m)");
            probe.at[0] = at[0];
            probe.at[1] = at[1];
            scene.probes.push_back(probe);
        }
    }

    void read_render(RenderSettings& settings) {
        settings.width = static_cast<int>(keys_.integer("render.width"));
        settings.height = static_cast<int>(keys_.integer("render.height"));
        settings.fps = keys_.number("render.fps");
        settings.time_scale = keys_.number("render.time_scale");
        settings.png_compression = static_cast<int>(keys_.integer("render.png_compression"));
        render::DrawOptions& draw = settings.draw;
        const auto background = keys_.vector<3>("render.background");
        draw.background = {static_cast<float>(background[0]), static_cast<float>(background[1]),
                           static_cast<float>(background[2])};
        draw.surface = keys_.boolean("render.surface");
        draw.masters = keys_.boolean("render.masters");
        draw.slaves = keys_.boolean("render.slaves");
        draw.directors = keys_.boolean("render.directors");
        draw.ground = keys_.boolean("render.ground");
        draw.markers = keys_.boolean("render.markers");
        draw.colour_bar = keys_.boolean("render.colour_bar");
        draw.overlay = keys_.boolean("render.overlay");
        draw.colour_field = field_of(keys_.choice("render.field"));
        const auto range = keys_.range("render.range");
        draw.automatic_range = !range;
        if (range) {
            draw.range_min = (*range)[0];
            draw.range_max = (*range)[1];
        }
        draw.director_length = keys_.number("render.director_length");
        draw.displacement_scale = keys_.number("render.displacement_scale");
        draw.samples = static_cast<int>(keys_.integer("render.samples"));
    }

    void read_camera(const Scene& scene, render::Camera& camera) {
        camera.azimuth = keys_.number("camera.azimuth");
        camera.elevation = keys_.number("camera.elevation");
        camera.distance = keys_.number("camera.distance");
        camera.field_of_view = keys_.number("camera.fov");
        camera.projection = keys_.choice("camera.projection") == 0
                                ? render::Projection::perspective
                                : render::Projection::orthographic;
        const auto target = keys_.optional_vector<3>("camera.target");
        camera.auto_target = !target;
        // Without a target the renderer centres its view near the plate's centre, which stands
        // in for it in the look-at checks below.
        const std::array<double, 3> plate_centre{scene.size[0] / 2, scene.size[1] / 2, 0.0};
        std::ranges::copy(target.value_or(plate_centre), camera.target);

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
    toml::table root = parse_scene_file(path);
    const Locator locator(path, apply_overrides(root, overrides));
    return SceneReader(locator, root).read();
}

} // namespace hmps
