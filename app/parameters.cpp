#include "parameters.hpp"

#include "number_format.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace hmps {
namespace {

constexpr Limit above(double value) {
    return {value, false};
}
constexpr Limit at_least(double value) {
    return {value, true};
}
constexpr Limit below(double value) {
    return {value, false};
}
constexpr Limit at_most(double value) {
    return {value, true};
}

constexpr std::string_view geometry_choices[] = {"rectangle"};
constexpr std::string_view rotation_choices[] = {"small", "finite"};
constexpr std::string_view initial_choices[] = {"rest", "cantilever_mode", "uniform", "spin",
                                                "random"};
constexpr std::string_view support_choices[] = {"clamp", "pin", "free"};
constexpr std::string_view edge_choices[] = {"x-", "x+", "y-", "y+"};
constexpr std::string_view field_choices[] = {"none",
                                              "displacement",
                                              "vertical_displacement",
                                              "membrane_energy_density",
                                              "bending_energy_density",
                                              "von_mises",
                                              "director_angle"};
constexpr std::string_view projection_choices[] = {"perspective", "orthographic"};

const KeySpec scene_keys[] = {
    {.path = "scene.name",
     .kind = ValueKind::string,
     .presence = Presence::derived,
     .default_value = "file stem",
     .rule = "non-empty, no `/`",
     .description = "Name of the run; the default output directory is `out/<name>`."},
    {.path = "scene.duration",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "10.0",
     .min = above(0),
     .description = "Simulated time (`--until` replaces it for one run)."},
    {.path = "shell.geometry",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"rectangle\"",
     .choices = geometry_choices,
     .description = "Reference mid-surface: a flat plate on [0, size_x] x [0, size_y] at z = 0, "
                    "normal +z."},
    {.path = "shell.size",
     .kind = ValueKind::vec2,
     .unit = "m",
     .min = above(0),
     .description = "Plate side lengths `[size_x, size_y]`."},
    {.path = "shell.spacing",
     .unit = "m",
     .min = above(0),
     .rule = "<= min(shell.size)",
     .description = "Requested master spacing; rounded to the nearest spacing that divides "
                    "each side (the summary reports the actual one)."},
    {.path = "shell.thickness", .unit = "m", .min = above(0), .description = "Shell thickness h."},
    {.path = "material.young", .unit = "Pa", .min = above(0), .description = "Young's modulus E."},
    {.path = "material.poisson",
     .unit = "-",
     .min = above(-1),
     .max = below(0.5),
     .description = "Poisson's ratio nu."},
    {.path = "material.density",
     .unit = "kg/m^3",
     .min = above(0),
     .description = "Mass density rho."},
    {.path = "model.rotations",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"small\"",
     .choices = rotation_choices,
     .description = "Director kinematics: `small` is the seed's theta model, valid while "
                    "|theta| stays below `model.theta_max`; `finite` keeps directors on the unit "
                    "sphere (large deflection, cloth)."},
    {.path = "model.theta_max",
     .unit = "rad",
     .presence = Presence::defaulted,
     .default_value = "0.3",
     .min = above(0),
     .max = at_most(0.9),
     .description = "Largest |theta| the small-rotation model accepts; passing it stops the run "
                    "as a numerical failure."},
    {.path = "model.rotary_inertia_scaling",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Rotary inertia rho A max(h^3/12, h dx^2/12) instead of rho A h^3/12, so "
                    "rotation no longer limits the time step of thin shells (h < dx)."},
    {.path = "time.safety",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.9",
     .min = above(0),
     .max = at_most(1),
     .description = "Time step as a fraction of the stable step estimate; above 1 the "
                    "scheme is unstable."},
    {.path = "checks.energy_growth",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.05",
     .min = above(0),
     .max = at_most(10),
     .description = "Drift of the total energy, as a fraction of the initial total energy, "
                    "that counts as numerical failure."},
    {.path = "checks.interval",
     .kind = ValueKind::integer,
     .unit = "steps",
     .presence = Presence::defaulted,
     .default_value = "10",
     .min = at_least(1),
     .description = "Steps between health checks (non-finite values, rotation bound, energy "
                    "drift); every output sample is checked too."},
    {.path = "output.interval",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Time between timeseries samples; 0 = automatic: end time / 500."},
    {.path = "initial.type",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"rest\"",
     .choices = initial_choices,
     .description = "Initial condition. Each of the other `initial` keys belongs to one type; "
                    "giving it with another type is an error."},
    {.path = "initial.amplitude",
     .unit = "m/s",
     .only_for = "cantilever_mode",
     .description = "Tip velocity V0 of v_z = V0 f(x)/f(L), f the first Euler-Bernoulli "
                    "cantilever mode along x from the `x-` edge over L = size_x."},
    {.path = "initial.velocity",
     .kind = ValueKind::vec3,
     .unit = "m/s",
     .only_for = "uniform",
     .description = "Velocity of every master."},
    {.path = "initial.rate",
     .unit = "rad/s",
     .only_for = "spin",
     .description = "Angular speed of a rigid rotation."},
    {.path = "initial.axis",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[0.0, 0.0, 1.0]",
     .rule = "non-zero (normalised by the reader)",
     .only_for = "spin",
     .description = "Direction of the rotation axis."},
    {.path = "initial.center",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "plate centre",
     .only_for = "spin",
     .description = "A point on the rotation axis."},
    {.path = "initial.seed",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1",
     .min = at_least(0),
     .only_for = "random",
     .description = "Random generator seed: the same seed gives the same perturbation."},
    {.path = "initial.displacement",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "random",
     .description = "Displacement amplitude a: uniform in [-a, a] per component."},
    {.path = "initial.velocity",
     .unit = "m/s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "random",
     .description = "Velocity amplitude, uniform per component."},
    {.path = "initial.rotation",
     .unit = "rad",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "random",
     .description = "Director tilt amplitude per tangent component."},
    {.path = "initial.angular_velocity",
     .unit = "rad/s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "random",
     .description = "Director angular velocity amplitude."},
    {.path = "render.width",
     .kind = ValueKind::integer,
     .unit = "px",
     .presence = Presence::defaulted,
     .default_value = "1280",
     .min = at_least(16),
     .max = at_most(8192),
     .description = "Frame width (`--size WxH` replaces width and height for one run; an `.mp4` "
                    "needs an even width and height)."},
    {.path = "render.height",
     .kind = ValueKind::integer,
     .unit = "px",
     .presence = Presence::defaulted,
     .default_value = "720",
     .min = at_least(16),
     .max = at_most(8192),
     .description = "Frame height."},
    {.path = "render.fps",
     .unit = "1/s",
     .presence = Presence::defaulted,
     .default_value = "30.0",
     .min = above(0),
     .max = at_most(1000),
     .description = "Frames per second of movie time (`--fps`)."},
    {.path = "render.time_scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .description = "Simulated seconds per second of movie time (`--time-scale`): frames are "
                    "taken every time_scale / fps simulated seconds, from t = 0 to the end time."},
    {.path = "render.background",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[1.0, 1.0, 1.0]",
     .min = at_least(0),
     .max = at_most(1),
     .description = "Background colour `[r, g, b]`."},
    {.path = "render.surface",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the shaded mid-surface."},
    {.path = "render.masters",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Draw the masters as spheres."},
    {.path = "render.slaves",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Draw the slaves (bond midpoints) as points."},
    {.path = "render.directors",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw each master's director as a line."},
    {.path = "render.ground",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw a ground grid below the shell."},
    {.path = "render.markers",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Mark clamped and pinned masters and the probes."},
    {.path = "render.colour_bar",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the colour bar of `render.field` (none without a field)."},
    {.path = "render.overlay",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the text panel: scene, time, step, energies, energy error and a plot "
                    "of the first probe."},
    {.path = "render.field",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"vertical_displacement\"",
     .choices = field_choices,
     .description = "Per-master quantity that colours the surface (`none`: plain colour): "
                    "|r - X| (m), r_z - X_z (m), membrane or bending energy per reference area "
                    "(J/m^2), von Mises stress of N/h (Pa), angle between d and D (rad)."},
    {.path = "render.range",
     .kind = ValueKind::range,
     .presence = Presence::defaulted,
     .default_value = "\"auto\"",
     .description = "Colour-map range in the field's unit: `\"auto\"` follows each frame's "
                    "extremes, `[min, max]` is fixed (a movie then does not flicker)."},
    {.path = "render.director_length",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Drawn length of the directors; 0 = half the spacing."},
    {.path = "render.displacement_scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .description = "Drawn displacements and director rotations are this many times the real "
                    "ones (display only; colours, outputs and the physics stay true)."},
    {.path = "render.samples",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1",
     .min = at_least(1),
     .max = at_most(16),
     .description = "Multisampling per pixel (1 = off), up to the GL context's maximum (4 with "
                    "Mesa's llvmpipe). In software it about doubles the drawing time (1280x720: "
                    "13 ms a frame at 1, 24 ms at 4), so 1 keeps movies well faster than real "
                    "time; 4 suits stills."},
    {.path = "render.png_compression",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1",
     .min = at_least(0),
     .max = at_most(9),
     .description = "Deflate level of PNG frames and snapshots. With stb's encoder levels 0 to 5 "
                    "make the same file; 9 is about 20 % slower for a 4 % smaller one (1280x720 "
                    "frame: 24 ms, 306 kB at 1; 29 ms, 293 kB at 9)."},
    {.path = "camera.azimuth",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "-60.0",
     .description = "Orbit camera: direction from the target to the eye, measured from +x about "
                    "+z."},
    {.path = "camera.elevation",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "30.0",
     .min = at_least(-90),
     .max = at_most(90),
     .description = "Orbit camera: angle of the eye above the x-y plane."},
    {.path = "camera.distance",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Orbit camera: distance from the target; 0 = fit the shell in view."},
    {.path = "camera.target",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "centre of the reference bounding box",
     .description = "Point the camera looks at."},
    {.path = "camera.position",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "from the orbit",
     .rule = "not at the target",
     .description = "Eye position; when given, the camera looks from it at the target with "
                    "`camera.up` and the orbit keys are not used."},
    {.path = "camera.up",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[0.0, 0.0, 1.0]",
     .rule = "only with `camera.position`; not parallel to the view direction",
     .description = "Up direction of the look-at camera."},
    {.path = "camera.fov",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "35.0",
     .min = at_least(1),
     .max = at_most(170),
     .description = "Vertical field of view of the perspective projection."},
    {.path = "camera.projection",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"perspective\"",
     .choices = projection_choices,
     .description = "`perspective`, or `orthographic`: parallel projection, no "
                    "foreshortening."},
};

const KeySpec constraint_keys[] = {
    {.path = "type",
     .kind = ValueKind::choice,
     .choices = support_choices,
     .description = "`clamp` fixes position and director, `pin` fixes the position only, `free` "
                    "releases masters an earlier entry fixed."},
    {.path = "edge",
     .kind = ValueKind::choice,
     .presence = Presence::alternative,
     .choices = edge_choices,
     .rule = "exactly one of `edge`, `box`",
     .description = "Side of the plate: `x-` is x = 0, `x+` is x = size_x, `y-` is y = 0, "
                    "`y+` is y = size_y."},
    {.path = "box",
     .kind = ValueKind::table,
     .presence = Presence::alternative,
     .rule = "exactly one of `edge`, `box`",
     .description = "The masters whose reference (x, y) lies in [min, max], bounds included, "
                    "any z."},
    {.path = "box.min",
     .kind = ValueKind::vec2,
     .unit = "m",
     .rule = "<= box.max",
     .description = "Lower corner `[x, y]` in reference coordinates."},
    {.path = "box.max",
     .kind = ValueKind::vec2,
     .unit = "m",
     .description = "Upper corner `[x, y]` in reference coordinates."},
};

const KeySpec probe_keys[] = {
    {.path = "name",
     .kind = ValueKind::string,
     .rule = "unique; letters, digits, `_`",
     .description = "Names the probe's columns (`<name>_uz`, ...) and its summary entry."},
    {.path = "at",
     .kind = ValueKind::vec2,
     .unit = "m",
     .rule = "on the plate",
     .description = "Reference point `[x, y]`; the probe follows the master nearest to it."},
};

const KeyTable scene_table{"", "Scene tables (`[scene]`, `[shell]`, ...): keys as `table.key`.",
                           scene_keys};
const KeyTable constraint_table{
    "constraint",
    "Each `[[constraint]]` entry. Entries apply in order; a later entry overrides earlier ones on "
    "the masters it selects, and an entry that selects no master is an error.",
    constraint_keys};
const KeyTable probe_table{"probe", "Each `[[probe]]` entry.", probe_keys};

std::string quoted_choices(const KeySpec& spec) {
    std::string text = "one of";
    for (std::size_t i = 0; i < spec.choices.size(); ++i)
        text += (i == 0 ? " \"" : ", \"") + std::string(spec.choices[i]) + "\"";
    return text;
}

std::string interval_text(const KeySpec& spec) {
    const auto lower = [](const Limit& l) { return l.inclusive ? " <= " : " < "; };
    if (spec.min && spec.max)
        return format_number(spec.min->value) + lower(*spec.min) + "x" + lower(*spec.max) +
               format_number(spec.max->value);
    if (spec.min) return (spec.min->inclusive ? ">= " : "> ") + format_number(spec.min->value);
    if (spec.max) return (spec.max->inclusive ? "<= " : "< ") + format_number(spec.max->value);
    return "";
}

// Edit distance counting a swap of neighbours as one edit (optimal string alignment), the
// commonest typo; small enough for a few dozen short keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
        for (std::size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                                d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::string markdown_cell(std::string_view text) {
    std::string cell;
    for (char c : text)
        cell += c == '|' ? std::string("\\|") : std::string(1, c);
    return cell;
}

std::string default_cell(const KeySpec& spec) {
    switch (spec.presence) {
    case Presence::required:
        return "required";
    case Presence::defaulted:
        return "`" + std::string(spec.default_value) + "`";
    case Presence::derived:
        return std::string(spec.default_value);
    case Presence::alternative:
        return "-";
    }
    return "";
}

std::string kind_name(ValueKind kind) {
    switch (kind) {
    case ValueKind::number:
        return "number";
    case ValueKind::integer:
        return "integer";
    case ValueKind::boolean:
        return "bool";
    case ValueKind::string:
        return "string";
    case ValueKind::choice:
        return "enum";
    case ValueKind::vec2:
        return "[x, y]";
    case ValueKind::vec3:
        return "[x, y, z]";
    case ValueKind::table:
        return "table";
    case ValueKind::range:
        return "\"auto\" or [min, max]";
    }
    return "";
}

} // namespace

const KeyTable& scene_key_table() {
    return scene_table;
}
const KeyTable& constraint_key_table() {
    return constraint_table;
}
const KeyTable& probe_key_table() {
    return probe_table;
}

const KeySpec* find_key(const KeyTable& table, std::string_view path, std::string_view only_for) {
    for (const KeySpec& spec : table.keys)
        if (spec.path == path &&
            (only_for.empty() || spec.only_for.empty() || spec.only_for == only_for))
            return &spec;
    return nullptr;
}

const KeySpec& key_spec(const KeyTable& table, std::string_view path, std::string_view only_for) {
    if (const KeySpec* spec = find_key(table, path, only_for)) return *spec;
    throw std::logic_error("no scene key " + std::string(path) + " in the registry");
}

bool is_key_prefix(const KeyTable& table, std::string_view prefix) {
    return std::any_of(table.keys.begin(), table.keys.end(), [&](const KeySpec& spec) {
        return spec.path.size() > prefix.size() && spec.path.starts_with(prefix) &&
               spec.path[prefix.size()] == '.';
    });
}

std::string closest_key(const KeyTable& table, std::string_view typed) {
    std::string best;
    std::size_t best_distance = std::max<std::size_t>(2, typed.size() / 3) + 1;
    const auto consider = [&](std::string_view candidate) {
        const std::size_t distance = edit_distance(typed, candidate);
        if (distance < best_distance) {
            best_distance = distance;
            best = candidate;
        }
    };
    for (const KeySpec& spec : table.keys) {
        consider(spec.path);
        // Table names too, so a mistyped section ("shel") finds its table ("shell").
        for (std::size_t dot = spec.path.find('.'); dot != std::string_view::npos;
             dot = spec.path.find('.', dot + 1))
            consider(spec.path.substr(0, dot));
    }
    return best;
}

bool within_limits(const KeySpec& spec, double value) {
    const bool below_min =
        spec.min && (spec.min->inclusive ? value < spec.min->value : value <= spec.min->value);
    const bool above_max =
        spec.max && (spec.max->inclusive ? value > spec.max->value : value >= spec.max->value);
    return !below_min && !above_max;
}

std::string allowed_values(const KeySpec& spec) {
    std::string text;
    const auto append = [&](const std::string& part) {
        if (part.empty()) return;
        text += text.empty() ? part : "; " + part;
    };
    switch (spec.kind) {
    case ValueKind::choice:
        append(quoted_choices(spec));
        break;
    case ValueKind::boolean:
        append("true or false");
        break;
    case ValueKind::vec2:
    case ValueKind::vec3:
        append(interval_text(spec).empty() ? "" : "each " + interval_text(spec));
        break;
    case ValueKind::table:
        append("a table");
        break;
    case ValueKind::range:
        append("\"auto\", or [min, max] with min < max");
        break;
    default:
        append(interval_text(spec));
        break;
    }
    append(std::string(spec.rule));
    if (text.empty()) append(spec.kind == ValueKind::string ? "any string" : "any finite value");
    return text;
}

std::string keys_markdown() {
    std::string text;
    for (const KeyTable* table : {&scene_table, &constraint_table, &probe_table}) {
        if (!text.empty()) text += "\n";
        text += std::string(table->heading) + "\n\n";
        text += "| Key | Type | Unit | Default | Allowed | Description |\n";
        text += "|---|---|---|---|---|---|\n";
        for (const KeySpec& spec : table->keys) {
            std::string description(spec.description);
            if (!spec.only_for.empty())
                description =
                    "With `type = \"" + std::string(spec.only_for) + "\"`: " + description;
            text += "| `" + std::string(spec.path) + "` | " + markdown_cell(kind_name(spec.kind)) +
                    " | " + markdown_cell(spec.unit) + " | " + markdown_cell(default_cell(spec)) +
                    " | " + markdown_cell(allowed_values(spec)) + " | " +
                    markdown_cell(description) + " |\n";
        }
    }
    return text;
}

} // namespace hmps
