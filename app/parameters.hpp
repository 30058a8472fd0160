// The registry of scene keys: every key is declared here once (type, unit, default, allowed
// values, description). The scene reader validates through it, `hmps keys` prints it and
// scenes/README.md embeds that printout, so the documentation cannot drift from the reader.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hmps {

struct Scene;

// range: the string "auto" or an array [min, max] with min < max. point: [x, y] or [x, y, z].
// switch: the string "auto", true or false.
enum class ValueKind {
    number,
    integer,
    boolean,
    string,
    choice,
    vec2,
    vec3,
    point,
    table,
    range,
    automatic_boolean
};

// One end of an allowed interval.
struct Limit {
    double value = 0.0;
    bool inclusive = true;
};

enum class Presence {
    required,    // must be given
    defaulted,   // default_value is the TOML value used when the key is absent
    derived,     // default_value says how the value follows from other keys
    alternative, // may be absent; `rule` states how it pairs with its alternatives
};

// When a changed value takes effect in a running session (Session::set).
enum class Effect {
    display,            // the next frame: nothing is simulated again
    live,               // the next step, without a restart (app/live_parameters.hpp)
    rebuild_keep_state, // the model is rebuilt on the same lattice, the state carried over
    restart,            // the run is rebuilt at t = 0
};

// The Scene field a single-field key fills, by its kind: number -> 1 double, vec2 -> 2,
// vec3 -> 3; integer -> an int (saturating) or a long long; boolean -> a bool;
// automatic_boolean -> an optional<bool> (nullopt: "auto"). The reader fills bound keys in one
// loop, Session::get reads them back. Keys whose value is converted (degrees, choices) or is
// read only under a condition on other keys have none and are read by hand.
struct Binding {
    double* (*numbers)(Scene&) = nullptr;
    int* (*int_value)(Scene&) = nullptr;
    long long* (*long_value)(Scene&) = nullptr;
    bool* (*flag)(Scene&) = nullptr;
    std::optional<bool>* (*automatic)(Scene&) = nullptr;
    bool bound() const { return numbers || int_value || long_value || flag || automatic; }
};

struct KeySpec {
    std::string_view path; // dotted, relative to its KeyTable: "shell.spacing", "box.min"
    ValueKind kind = ValueKind::number;
    std::string_view unit = ""; // SI; "-" for dimensionless
    Presence presence = Presence::required;
    std::string_view default_value = "";
    std::optional<Limit> min = {}, max = {}; // numbers, integers and each vector component
    std::span<const std::string_view> choices = {};
    std::string_view rule = ""; // a further condition, part of "allowed"
    // The variants that use the key, comma-separated ("cylinder,sphere_cap"): the value of the
    // table's variant key (`type`, or `geometry` for shell.*); empty: every variant.
    std::string_view only_for = "";
    std::string_view description = "";
    Effect effect = Effect::restart;
    Binding bind = {};
};

struct KeyTable {
    // Empty for the scene's ordinary tables; "constraint", "load", "obstacle" or "probe" for
    // the keys of each entry of that array of tables.
    std::string_view array;
    std::string_view heading; // Markdown line printed above the table
    std::span<const KeySpec> keys;
};

const KeyTable& scene_key_table();
const KeyTable& constraint_key_table();
const KeyTable& load_key_table();
const KeyTable& obstacle_key_table();
const KeyTable& probe_key_table();
// The key tables of the arrays of tables ([[constraint]], [[load]], ...), in document order.
std::span<const KeyTable* const> entry_key_tables();
// Nullptr when no array of tables has that name.
const KeyTable* entry_key_table(std::string_view array);

// Whether the key is used by the variant (spec.only_for empty, or the variant is listed).
bool used_by(const KeySpec& spec, std::string_view variant);
// The key that chooses the variants of a key: "geometry" for shell.*, otherwise "type".
std::string_view variant_key(const KeySpec& spec);

// Nullptr when the table has no such key. With only_for empty, any variant of the key matches.
const KeySpec* find_key(const KeyTable& table, std::string_view path,
                        std::string_view only_for = {});
// The key the reader relies on; a missing one is a programming error (std::logic_error).
const KeySpec& key_spec(const KeyTable& table, std::string_view path,
                        std::string_view only_for = {});
// True when some key of the table lies below this dotted prefix ("shell", "box").
bool is_key_prefix(const KeyTable& table, std::string_view prefix);

// The known key or table name closest to a mistyped one, or empty when nothing is close.
std::string closest_key(const KeyTable& table, std::string_view typed);

// Whether a number (or one vector component) lies within the key's min and max.
bool within_limits(const KeySpec& spec, double value);

// What a key accepts, for error messages and the documentation: "0 < x <= 1".
std::string allowed_values(const KeySpec& spec);

// Every key table as Markdown, as printed by `hmps keys`. With a pattern, only the keys whose
// path (an entry key as "load.acceleration") contains it, or matches it as a glob with `*`
// and `?`; the tables without such a key are left out.
std::string keys_markdown(std::string_view pattern = {});
// Whether any key matches the pattern as keys_markdown() filters.
bool any_key_matches(std::string_view pattern);

// The value of a bound key (spec.bind.bound()) in the scene as TOML text: numbers to 17
// digits, vectors as [x, y, z], "auto" for an automatic switch.
std::string bound_value_text(const KeySpec& spec, const Scene& scene);

// "display", "live", "rebuild-keep-state" or "restart".
std::string_view effect_name(Effect effect);

// The keys of each effect as Markdown lists (scenes/README.md embeds it): what a running
// session can change without starting again.
std::string keys_by_effect_markdown();

} // namespace hmps
