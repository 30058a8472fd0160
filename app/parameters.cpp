#include "parameters.hpp"

#include "keywords.hpp"
#include "number_format.hpp"
#include "scene.hpp"

#include <fnmatch.h>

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

constexpr auto geometry_choices = keyword_names(geometry_keywords);
constexpr std::string_view rotation_choices[] = {"small", "finite"};
constexpr std::string_view transverse_shear_choices[] = {"bond", "stencil"};
constexpr std::string_view across_bond_choices[] = {"chords", "stencil"};
constexpr std::string_view initial_choices[] = {"rest", "cantilever_mode", "uniform",
                                                "spin", "random",          "checkerboard"};
constexpr auto support_choices = keyword_names(constraint_keywords);
constexpr std::string_view hold_choices[] = {"pin", "clamp"};
constexpr auto load_choices = keyword_names(load_keywords);
constexpr auto obstacle_choices = keyword_names(obstacle_keywords);
constexpr std::string_view edge_choices[] = {"x-",    "x+",    "y-",   "y+",
                                             "inner", "outer", "phi-", "phi+"};
constexpr std::string_view solid_geometry_choices[] = {"block"};
constexpr std::string_view face_choices[] = {"x-", "x+", "y-", "y+", "z-", "z+"};
constexpr auto field_choices = keyword_names(field_keywords);
constexpr std::string_view projection_choices[] = {"perspective", "orthographic"};
constexpr std::string_view static_method_choices[] = {"newton", "relaxation", "arc_length"};

const KeySpec scene_keys[] = {
    {.path = "scene.name",
     .kind = ValueKind::string,
     .presence = Presence::derived,
     .default_value = "file stem",
     .rule = "non-empty, no `/`",
     .description =
         "Name of the run; the default output directory is `out/<name>`. Restart: it names "
         "the output folder."},
    {.path = "scene.duration",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "10.0",
     .min = above(0),
     .rule = "not with scene.static = true",
     .description = "Simulated time (`--until` replaces it for one run). Live: the run ends at the "
                    "new time (an automatic output.interval follows it).",
     .effect = Effect::live},
    {.path = "scene.static",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "`true`: `hmps run` solves for static equilibrium (the loads at the end "
                    "of their ramps) instead of running in time; see static.method.",
     .bind = {.flag = [](Scene& s) { return &s.static_solve; }}},
    {.path = "static.method",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"newton\"",
     .choices = static_method_choices,
     .rule = "only with scene.static = true; `newton` with static.linear = true; "
             "`relaxation` with self-contact",
     .description = "`newton`: Newton iterations on the exact forces with a finite-difference "
                    "tangent and a sparse direct solve (a few iterations per load step; not "
                    "with self-contact). `relaxation`: dynamic relaxation with fictitious "
                    "masses and kinetic damping (no matrix; slow on thin shells). "
                    "`arc_length`: arc-length continuation (Riks, Crisfield), the load factor an "
                    "unknown, which follows the load-deflection path through limit points and "
                    "snap-back (see static.arc_length)."},
    {.path = "static.tolerance",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1e-6",
     .min = above(0),
     .max = below(1),
     .rule = "only with scene.static = true",
     .description = "Converged when the out-of-balance force is below this fraction of the "
                    "applied load (of the internal force without loads).",
     .bind = {.numbers = [](Scene& s) { return &s.static_tolerance; }}},
    {.path = "static.max_iterations",
     .kind = ValueKind::integer,
     .unit = "steps",
     .presence = Presence::defaulted,
     .default_value = "1000000",
     .min = at_least(1),
     .rule = "only with scene.static = true",
     .description = "Newton iterations, or relaxation steps, before the solve counts as not "
                    "converged (exit 3); a solve whose residual stops falling stops earlier.",
     .bind = {.long_value = [](Scene& s) { return &s.static_max_iterations; }}},
    {.path = "static.load_steps",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1",
     .min = at_least(1),
     .rule = "only with scene.static = true",
     .description = "The loads are applied in this many equal increments, each relaxed to the "
                    "tolerance before the next: large deflections (finite rotations) follow "
                    "the equilibrium path instead of jumping to the full load.",
     .bind = {.int_value = [](Scene& s) { return &s.static_load_steps; }}},
    {.path = "static.linear",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .rule = "only with scene.static = true",
     .description = "`true`: the linear (small-displacement) response, which linear shell "
                    "references quote: one solve of K0 u = f with the tangent at the reference. "
                    "`false`: the geometrically nonlinear equilibrium under the full loads.",
     .bind = {.flag = [](Scene& s) { return &s.static_linear; }}},
    {.path = "static.load_scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .rule = "non-zero; only with scene.static = true",
     .description = "The loads act at this multiple of their values (a negative one reverses "
                    "them); timeseries.csv's `load_factor` column counts it in.",
     .bind = {.numbers = [](Scene& s) { return &s.static_load_scale; }}},
    {.path = "static.write_increments",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .rule = "only with scene.static = true",
     .description = "`true`: with --vtk, a VTK frame of every converged load increment (the "
                    ".pvd's time is the increment's number), not only of the solution. Every "
                    "increment is a row of timeseries.csv either way.",
     .bind = {.flag = [](Scene& s) { return &s.static_write_increments; }}},
    {.path = "static.arc_length",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.1",
     .min = above(0),
     .rule = "only with static.method = \"arc_length\"",
     .description = "The first arc step's load-factor increment (of the loads times "
                    "static.load_scale): it sets the length of the arc along the path (in the "
                    "unknowns), which later steps keep; a step that needs many iterations or "
                    "fails shortens the next, easy ones let it grow back.",
     .bind = {.numbers = [](Scene& s) { return &s.static_arc_length; }}},
    {.path = "static.max_load_factor",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .rule = "only with static.method = \"arc_length\"",
     .description = "The arc-length path ends at the first step whose load factor (of the "
                    "loads times static.load_scale) reaches this; past a limit point the factor "
                    "falls before it rises again.",
     .bind = {.numbers = [](Scene& s) { return &s.static_max_load_factor; }}},
    {.path = "static.arc_steps",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "200",
     .min = at_least(1),
     .rule = "only with static.method = \"arc_length\"",
     .description = "Arc steps before a path that has not reached static.max_load_factor "
                    "counts as not converged (exit 3).",
     .bind = {.int_value = [](Scene& s) { return &s.static_arc_steps; }}},
    {.path = "shell.geometry",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"rectangle\"",
     .choices = geometry_choices,
     .description = "Reference mid-surface: `rectangle` a flat plate on [0, size_x] x "
                    "[0, size_y] at z = 0, normal +z; `cylinder` X = (x, R sin phi, R cos phi), "
                    "x in [0, length], phi in [-angle/2, angle/2] from +z, outward normal; "
                    "`sphere_cap` and `hemisphere` a cap about +z, polar angle in [hole, extent] "
                    "(hemisphere: extent 90), azimuth in [0, azimuth] from +x, outward normal; "
                    "`mesh` a triangle mesh from an OBJ file; `annulus` the flat ring "
                    "inner_radius <= |X| <= outer_radius at z = 0 and `disc` the flat disc |X| <= "
                    "radius, normal +z, polar angle phi from +x about +z, on a polar lattice "
                    "(rings one radial step apart, the arc step within sqrt 2 of it). Each "
                    "other shell key belongs to some geometries; giving it with another is an "
                    "error."},
    {.path = "shell.size",
     .kind = ValueKind::vec2,
     .unit = "m",
     .min = above(0),
     .only_for = "rectangle",
     .description = "Plate side lengths `[size_x, size_y]`."},
    {.path = "shell.radius",
     .unit = "m",
     .min = above(0),
     .only_for = "cylinder,sphere_cap,hemisphere,disc",
     .description = "Radius of the cylinder, sphere or disc."},
    {.path = "shell.inner_radius",
     .unit = "m",
     .min = above(0),
     .rule = "below shell.outer_radius",
     .only_for = "annulus",
     .description = "Radius r of the annulus's inner rim (`edge = \"inner\"`)."},
    {.path = "shell.outer_radius",
     .unit = "m",
     .min = above(0),
     .only_for = "annulus",
     .description = "Radius R of the annulus's outer rim (`edge = \"outer\"`)."},
    {.path = "shell.slit",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .only_for = "annulus,disc",
     .description = "`true`: the lattice is cut along phi = 0 from the inner rim (a disc's "
                    "centre) to the outer one: the masters on the cut are doubled into two lips "
                    "joined by no face, `edge = \"phi-\"` at phi = 0 and `edge = \"phi+\"` at "
                    "phi = 360 (a disc's centre is on both). A probe or `at` on the cut takes "
                    "the `phi-` lip."},
    {.path = "shell.length",
     .unit = "m",
     .min = above(0),
     .only_for = "cylinder",
     .description = "Length of the cylinder along x."},
    {.path = "shell.angle",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "360.0",
     .min = above(0),
     .max = at_most(360),
     .only_for = "cylinder",
     .description = "Arc of the cylinder, centred on +z; 360 closes it."},
    {.path = "shell.extent",
     .unit = "deg",
     .min = above(0),
     .max = below(180),
     .only_for = "sphere_cap",
     .description = "Polar angle of the cap's rim from the pole (+z)."},
    {.path = "shell.hole",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .rule = "below the extent",
     .only_for = "sphere_cap,hemisphere",
     .description = "Polar angle of a hole about the pole; 0 = none."},
    {.path = "shell.azimuth",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "360.0",
     .min = above(0),
     .max = at_most(360),
     .rule = "below 360 only with a hole",
     .only_for = "sphere_cap,hemisphere",
     .description = "Azimuthal extent from +x about +z; 90 is a quarter model."},
    {.path = "shell.file",
     .kind = ValueKind::string,
     .rule = "an OBJ file (v and f lines), relative to the scene file's directory",
     .only_for = "mesh",
     .description = "Triangle mesh: vertices become masters, faces (polygons are split into "
                    "triangles) are counter-clockwise about the intended normal."},
    {.path = "shell.scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .only_for = "mesh",
     .description = "Factor from the file's coordinates to metres."},
    {.path = "shell.spacing",
     .unit = "m",
     .min = above(0),
     .rule = "<= min(shell.size) for rectangles, <= the width of an annulus or the radius "
             "of a disc",
     .only_for = "rectangle,cylinder,sphere_cap,hemisphere,annulus,disc",
     .description = "Requested master spacing; rounded to the nearest spacing that divides "
                    "each side (an annulus's or disc's radial width; the summary reports the "
                    "actual one, the shortest edge). A mesh's spacing is its shortest edge."},
    {.path = "shell.thickness",
     .unit = "m",
     .min = above(0),
     .description = "Shell thickness h.",
     .bind = {.numbers = [](Scene& s) { return &s.thickness; }}},
    {.path = "shell.translate",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "[0.0, 0.0, 0.0]",
     .description = "Rigid placement after building: X -> R X + translate.",
     .bind = {.numbers = [](Scene& s) { return s.shell.translate; }}},
    {.path = "shell.rotate_axis",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[0.0, 0.0, 1.0]",
     .rule = "non-zero",
     .description = "Axis of the placement rotation R (through the origin, applied before "
                    "the translation)."},
    {.path = "shell.rotate_angle",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .description = "Angle of the placement rotation R about `rotate_axis` (right-handed)."},
    {.path = "solid.geometry",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"block\"",
     .choices = solid_geometry_choices,
     .rule = "a scene has exactly one of [shell] and [solid]",
     .description = "A 3-D particle solid instead of a shell (thick parts): `block` the box "
                    "[0, size_x] x [0, size_y] x [0, size_z], masters on a lattice through the "
                    "thickness too, St.Venant-Kirchhoff energy. It takes [material], [time], "
                    "[checks], [output], [scene] duration, clamps by `face`, [initial] `rest`, "
                    "`uniform` or `cantilever_mode`, and probes at [x, y, z]; the [shell] "
                    "tables ([model], [[load]], [damping], contact, static) are shell-only."},
    {.path = "solid.size",
     .kind = ValueKind::vec3,
     .unit = "m",
     .min = above(0),
     .description = "Block side lengths `[size_x, size_y, size_z]`."},
    {.path = "solid.spacing",
     .unit = "m",
     .min = above(0),
     .rule = "<= min(solid.size)",
     .description = "Requested master spacing; rounded per axis to the nearest spacing that "
                    "divides that side (the summary reports the smallest actual one). The cost "
                    "grows as spacing^-4 (masters ~ spacing^-3, steps ~ 1/spacing)."},
    {.path = "material.young",
     .unit = "Pa",
     .min = above(0),
     .description = "Young's modulus E.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.numbers = [](Scene& s) { return &s.material.young; }}},
    {.path = "material.poisson",
     .unit = "-",
     .min = above(-1),
     .max = below(0.5),
     .description = "Poisson's ratio nu.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.numbers = [](Scene& s) { return &s.material.poisson; }}},
    {.path = "material.density",
     .unit = "kg/m^3",
     .min = above(0),
     .description = "Mass density rho.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.numbers = [](Scene& s) { return &s.material.density; }}},
    {.path = "model.rotations",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"finite\"",
     .choices = rotation_choices,
     .description = "Director kinematics: `small` is the seed's theta model, valid while "
                    "|theta| stays below `model.theta_max`; `finite` keeps directors on the unit "
                    "sphere (large deflection, cloth)."},
    {.path = "model.transverse_shear",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"bond\"",
     .choices = transverse_shear_choices,
     .description = "Transverse shear strain of a slave: `bond` the component along its bond "
                    "from the bond's two masters (chord . mean director / length), which pure "
                    "bending leaves at zero, so thin shells (h << spacing) and triangle meshes "
                    "do not lock; `stencil` the seed's two components from the whole stencil, "
                    "which lock as h / spacing falls (kept for comparison; docs/formulation.md)."},
    {.path = "model.across_bond",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"chords\"",
     .choices = across_bond_choices,
     .description = "Membrane strain and curvature across a slave's bond (quadrilateral "
                    "lattices and meshes): `chords` from the stretch and turn of the chords "
                    "from the bond's ends to their neighbours, so a curved shell bends without "
                    "stretching (no membrane locking: the pinched hemisphere within 1.3 % at "
                    "spacing 0.5) and large rotations are measured to (k dx)^2 / 12; `stencil` "
                    "from the stencil's gradients, which stiffen a bent curved shell (kept for "
                    "comparison; docs/formulation.md)."},
    {.path = "model.shear_stabilization",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.01",
     .min = at_least(0),
     .max = at_most(10),
     .rule = "only with model.transverse_shear = \"bond\"",
     .description = "alpha of the bond shear's stiffness k_s G h * h^2 / (h^2 + alpha L^2), L "
                    "the bond length (Lyly, Stenberg & Vihinen 1993): a sheet thinner than its "
                    "spacing keeps its bending (the Kirchhoff limit) while its thickness-shear "
                    "modes, which the spacing cannot resolve, stop setting the time step; thick "
                    "shells (h >> L) are unchanged. 0: the plain Reissner-Mindlin shear.",
     .bind = {.numbers = [](Scene& s) { return &s.shear_stabilization; }}},
    {.path = "model.theta_max",
     .unit = "rad",
     .presence = Presence::defaulted,
     .default_value = "0.3",
     .min = above(0),
     .max = at_most(0.9),
     .description = "Largest |theta| the small-rotation model accepts; passing it stops the run "
                    "as a numerical failure. Live: it is only the health check's bound.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.theta_max; }}},
    {.path = "model.rotary_inertia_scaling",
     .kind = ValueKind::automatic_boolean,
     .presence = Presence::defaulted,
     .default_value = "\"auto\"",
     .description = "Rotary inertia rho A max(h^3/12, h dx^2/9) instead of rho A h^3/12, so "
                    "rotation no longer limits the time step of thin shells; `\"auto\"` "
                    "turns it on when h < dx (the actual spacing). The summary says which.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.automatic = [](Scene& s) { return &s.rotary_inertia_scaling; }}},
    {.path = "model.director_hourglass",
     .kind = ValueKind::automatic_boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Shear stiffness k_s G h for the part of the director field that is not "
                    "linear across a stencil (a director checkerboard, which the stencil means "
                    "cannot see and only bending, ~h^3, resists). A thin sheet (h < dx) held "
                    "at points needs it (scenes/cloth_hang.toml); it is off by default because "
                    "curvature that varies on the grid scale pays for it too (Sze's strip at "
                    "h/dx = 0.2: tip -1.8 % instead of -0.6 %). `\"auto\"` turns it on when "
                    "h < dx (the actual spacing). The summary says when it is on.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.automatic = [](Scene& s) { return &s.director_hourglass; }}},
    {.path = "time.safety",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.9",
     .min = at_least(0.01),
     .max = at_most(2),
     .description = "Time step as a fraction of the stable step estimate; above 1 the "
                    "scheme is unstable (allowed up to 2 to see the health checks catch it), "
                    "below 0.01 a run would take 100 times the steps it needs. Live: "
                    "the step changes from the next step on; time and the sample schedule follow.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.safety; }}},
    {.path = "checks.energy_growth",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.05",
     .min = above(0),
     .max = at_most(10),
     .description = "Drift of the energy balance (kinetic + strain + contact - external work "
                    "+ dissipated), as a fraction of the largest of the initial total energy "
                    "and the external and dissipated work so far, that counts as numerical "
                    "failure.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.energy_growth; }}},
    {.path = "checks.interval",
     .kind = ValueKind::integer,
     .unit = "steps",
     .presence = Presence::defaulted,
     .default_value = "10",
     .min = at_least(1),
     .description = "Steps between health checks (non-finite values, rotation bound, energy "
                    "drift); every output sample is checked too.",
     .effect = Effect::live,
     .bind = {.int_value = [](Scene& s) { return &s.check_interval; }}},
    {.path = "damping.mass",
     .unit = "1/s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Mass-proportional damping (air drag): dv/dt = -mass v, likewise for the "
                    "director rates.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.damping.mass; }}},
    {.path = "damping.strain_rate",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Kelvin-Voigt retardation time: viscous resultants strain_rate x the "
                    "elastic ones of the strain rates (rigid motion is undamped). Live: the lower "
                    "stable step is recomputed at once.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.damping.strain_rate; }}},
    {.path = "damping.start",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Time both damping terms switch on; before it the run is undamped (e.g. a "
                    "sudden load rings freely first).",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.damping.start; }}},
    {.path = "contact.stiffness",
     .unit = "N/m^3",
     .presence = Presence::derived,
     .default_value = "automatic (engine)",
     .min = above(0),
     .rule = "only with an [[obstacle]] or self_contact.enabled",
     .description = "Penalty: normal force per reference area and metre of penetration. Live: the "
                    "stable step is recomputed and the change of contact energy at the current "
                    "positions is booked as external work.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.contact.stiffness; }}},
    {.path = "contact.friction",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .rule = "only with an [[obstacle]] or self_contact.enabled",
     .description = "Coulomb friction coefficient.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.contact.friction; }}},
    {.path = "contact.distance",
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "h/2",
     .min = above(0),
     .rule = "only with an [[obstacle]] or self_contact.enabled",
     .description =
         "Skin between the mid-surface and an obstacle. Live: the stable step is recomputed and "
         "the change of contact energy at the current positions is booked as external work.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.contact.distance; }}},
    {.path = "self_contact.enabled",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Masters closer than `distance` that are not stencil neighbours repel. "
                    "Rebuild: it sizes the contact buffers and lowers the stable step.",
     .effect = Effect::rebuild_keep_state,
     .bind = {.flag = [](Scene& s) { return &s.self_contact.enabled; }}},
    {.path = "self_contact.distance",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .rule = "only with self_contact.enabled = true",
     .description = "Self-contact distance; 0 = automatic from h and the spacing. Live: the stable "
                    "step is recomputed and the change of contact energy at the current positions "
                    "is booked as external work.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.self_contact.distance; }}},
    {.path = "self_contact.stiffness",
     .unit = "N/m^3",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .rule = "only with self_contact.enabled = true",
     .description = "Self-contact penalty per reference area; 0 = `contact.stiffness`. Live: the "
                    "stable step is recomputed and the change of contact energy at the current "
                    "positions is booked as external work.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.self_contact.stiffness; }}},
    {.path = "output.interval",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Time between timeseries samples; 0 = automatic: end time / 500.",
     .effect = Effect::live,
     .bind = {.numbers = [](Scene& s) { return &s.output_interval; }}},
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
     .only_for = "uniform,checkerboard",
     .description = "Velocity of every master; `checkerboard`: +velocity and -velocity on "
                    "alternate masters (neighbours along a face edge differ), the shortest "
                    "wave of a quadrilateral lattice."},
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
                    "needs an even width and height).",
     .effect = Effect::display,
     .bind = {.int_value = [](Scene& s) { return &s.render.width; }}},
    {.path = "render.height",
     .kind = ValueKind::integer,
     .unit = "px",
     .presence = Presence::defaulted,
     .default_value = "720",
     .min = at_least(16),
     .max = at_most(8192),
     .description = "Frame height.",
     .effect = Effect::display,
     .bind = {.int_value = [](Scene& s) { return &s.render.height; }}},
    {.path = "render.fps",
     .unit = "1/s",
     .presence = Presence::defaulted,
     .default_value = "30.0",
     .min = above(0),
     .max = at_most(1000),
     .description = "Frames per second of movie time (`--fps`).",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.fps; }}},
    {.path = "render.time_scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .description = "Simulated seconds per second of movie time (`--time-scale`): frames are "
                    "taken every time_scale / fps simulated seconds, from t = 0 to the end time.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.time_scale; }}},
    {.path = "render.background",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[1.0, 1.0, 1.0]",
     .min = at_least(0),
     .max = at_most(1),
     .description = "Background colour `[r, g, b]`.",
     .effect = Effect::display},
    {.path = "render.surface",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the shaded mid-surface.",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.surface; }}},
    {.path = "render.masters",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Draw the masters as spheres.",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.masters; }}},
    {.path = "render.slaves",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "false",
     .description = "Draw the slaves (bond midpoints) as points (shells only).",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.slaves; }}},
    {.path = "render.directors",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw each master's director as a line (a [solid] block has none).",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.directors; }}},
    {.path = "render.ground",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw a ground grid below the shell.",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.ground; }}},
    {.path = "render.markers",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Mark clamped and pinned masters and the probes.",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.markers; }}},
    {.path = "render.colour_bar",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the colour bar of `render.field` (none without a field).",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.colour_bar; }}},
    {.path = "render.overlay",
     .kind = ValueKind::boolean,
     .presence = Presence::defaulted,
     .default_value = "true",
     .description = "Draw the text panel: scene, time, step, energies, energy error and a plot "
                    "of the first probe.",
     .effect = Effect::display,
     .bind = {.flag = [](Scene& s) { return &s.render.draw.overlay; }}},
    {.path = "render.field",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"vertical_displacement\"",
     .choices = field_choices,
     .description = "Per-master quantity that colours the surface (`none`: plain colour): "
                    "|r - X| (m), r_z - X_z (m), membrane or bending energy per reference area "
                    "(J/m^2), von Mises stress of N/h (Pa), angle between d and D (rad). A [solid] "
                    "block takes `none`, `displacement` or `vertical_displacement`.",
     .effect = Effect::display},
    {.path = "render.range",
     .kind = ValueKind::range,
     .presence = Presence::defaulted,
     .default_value = "\"auto\"",
     .description = "Colour-map range in the field's unit: `\"auto\"` spans every frame drawn "
                    "so far (it only widens, so a movie does not flicker), `[min, max]` is "
                    "fixed.",
     .effect = Effect::display},
    {.path = "render.director_length",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Drawn length of the directors; 0 = half the spacing.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.draw.director_length; }}},
    {.path = "render.displacement_scale",
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1.0",
     .min = above(0),
     .description = "Drawn displacements and director rotations are this many times the real "
                    "ones (display only; colours, outputs and the physics stay true).",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.draw.displacement_scale; }}},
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
                    "time; 4 suits stills.",
     .effect = Effect::display,
     .bind = {.int_value = [](Scene& s) { return &s.render.draw.samples; }}},
    {.path = "render.png_compression",
     .kind = ValueKind::integer,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "1",
     .min = at_least(0),
     .max = at_most(9),
     .description = "Deflate level of PNG frames and snapshots. With stb's encoder levels 0 to 5 "
                    "make the same file; 9 is about 20 % slower for a 4 % smaller one (1280x720 "
                    "frame: 24 ms, 306 kB at 1; 29 ms, 293 kB at 9).",
     .effect = Effect::display,
     .bind = {.int_value = [](Scene& s) { return &s.render.png_compression; }}},
    {.path = "camera.azimuth",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "-60.0",
     .description = "Orbit camera: direction from the target to the eye, measured from +x about "
                    "+z.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.camera.azimuth; }}},
    {.path = "camera.elevation",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "30.0",
     .min = at_least(-90),
     .max = at_most(90),
     .description = "Orbit camera: angle of the eye above the x-y plane.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.camera.elevation; }}},
    {.path = "camera.distance",
     .unit = "m",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Orbit camera: distance from the target; 0 = fit the shell in view.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.camera.distance; }}},
    {.path = "camera.target",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "centre of the reference bounding box",
     .description = "Point the camera looks at.",
     .effect = Effect::display},
    {.path = "camera.position",
     .kind = ValueKind::vec3,
     .unit = "m",
     .presence = Presence::derived,
     .default_value = "from the orbit",
     .rule = "not at the target",
     .description = "Eye position; when given, the camera looks from it at the target with "
                    "`camera.up` and the orbit keys are not used.",
     .effect = Effect::display},
    {.path = "camera.up",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::defaulted,
     .default_value = "[0.0, 0.0, 1.0]",
     .rule = "only with `camera.position`; not parallel to the view direction",
     .description = "Up direction of the look-at camera.",
     .effect = Effect::display},
    {.path = "camera.fov",
     .unit = "deg",
     .presence = Presence::defaulted,
     .default_value = "35.0",
     .min = at_least(1),
     .max = at_most(170),
     .description = "Vertical field of view of the perspective projection.",
     .effect = Effect::display,
     .bind = {.numbers = [](Scene& s) { return &s.render.camera.field_of_view; }}},
    {.path = "camera.projection",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"perspective\"",
     .choices = projection_choices,
     .description = "`perspective`, or `orthographic`: parallel projection, no "
                    "foreshortening.",
     .effect = Effect::display},
};

// The selection of masters, shared by [[constraint]] and the concentrated [[load]] types.
constexpr std::string_view selection_rule = "exactly one of `edge`, `box`, `plane`, `at`";
constexpr KeySpec edge_key{
    .path = "edge",
    .kind = ValueKind::choice,
    .presence = Presence::alternative,
    .choices = edge_choices,
    .rule = "`x-`, `x+`, `y-`, `y+` on rectangles; `outer` on annuli and discs, `inner` on "
            "annuli, `phi-`, `phi+` with shell.slit = true; exactly one of `edge`, `box`, "
            "`plane`, `at`",
    .description = "Side of the plate: `x-` is x = 0, `x+` is x = size_x, `y-` is y = 0, "
                   "`y+` is y = size_y; rim of an annulus or disc: `inner` (r = inner_radius), "
                   "`outer`; lip of the slit: `phi-` (phi = 0), `phi+` (phi = 360)."};
constexpr KeySpec box_key{
    .path = "box",
    .kind = ValueKind::table,
    .presence = Presence::alternative,
    .rule = selection_rule,
    .description = "The masters whose reference position lies in [min, max], bounds included "
                   "(corners given as [x, y] take any z)."};
constexpr KeySpec box_min_key{.path = "box.min",
                              .kind = ValueKind::point,
                              .unit = "m",
                              .rule = "<= box.max; as many components as box.max",
                              .description = "Lower corner in reference coordinates."};
constexpr KeySpec box_max_key{.path = "box.max",
                              .kind = ValueKind::point,
                              .unit = "m",
                              .description = "Upper corner in reference coordinates."};
constexpr KeySpec plane_key{
    .path = "plane",
    .kind = ValueKind::table,
    .presence = Presence::alternative,
    .rule = selection_rule,
    .description = "The masters within 1e-6 x the model size + 1e-3 x the spacing of a plane "
                   "through the reference positions."};
constexpr KeySpec plane_point_key{.path = "plane.point",
                                  .kind = ValueKind::vec3,
                                  .unit = "m",
                                  .description = "A point on the plane."};
constexpr KeySpec plane_normal_key{.path = "plane.normal",
                                   .kind = ValueKind::vec3,
                                   .unit = "-",
                                   .rule = "non-zero",
                                   .description = "Normal of the plane."};
constexpr KeySpec at_key{.path = "at",
                         .kind = ValueKind::point,
                         .unit = "m",
                         .presence = Presence::alternative,
                         .rule = "[x, y] on flat shells only (rectangle, annulus, disc); "
                                 "exactly one of `edge`, `box`, `plane`, `at`",
                         .description = "The one master nearest to this reference point "
                                        "([x, y]: z = 0)."};

constexpr KeySpec only_for(KeySpec spec, std::string_view variants) {
    spec.only_for = variants;
    return spec;
}

constexpr std::string_view concentrated = "point,line,moment";

const KeySpec constraint_keys[] = {
    {.path = "type",
     .kind = ValueKind::choice,
     .choices = support_choices,
     .description = "`clamp` fixes position and director, `pin` fixes the position only, `free` "
                    "releases masters an earlier entry fixed; `symmetry` holds u.n = 0 and keeps "
                    "the director in the plane (normal n); `diaphragm` holds the displacement "
                    "perpendicular to n (rigid in its plane); `prescribed` moves the masters "
                    "with a given velocity."},
    edge_key,
    box_key,
    box_min_key,
    box_max_key,
    plane_key,
    plane_point_key,
    plane_normal_key,
    at_key,
    {.path = "face",
     .kind = ValueKind::choice,
     .presence = Presence::alternative,
     .choices = face_choices,
     .rule = "[solid] scenes only, where it is the selection",
     .only_for = "clamp",
     .description = "Face of a [solid] block: `x-` is x = 0, `x+` is x = size_x, likewise y and "
                    "z. A [solid] constraint is a `clamp` of a face (its masters fixed)."},
    {.path = "normal",
     .kind = ValueKind::vec3,
     .unit = "-",
     .presence = Presence::derived,
     .default_value = "plane.normal",
     .rule = "non-zero; required unless the selection is a plane",
     .only_for = "symmetry,diaphragm",
     .description = "Normal n of the symmetry plane or of the diaphragm."},
    {.path = "velocity",
     .kind = ValueKind::vec3,
     .unit = "m/s",
     .only_for = "prescribed",
     .description = "Velocity of the selected masters once the ramp is complete."},
    {.path = "ramp",
     .kind = ValueKind::table,
     .presence = Presence::defaulted,
     .default_value = "{start = 0, duration = 0}",
     .only_for = "prescribed",
     .description = "The velocity factor: 0 before `start`, rising linearly to 1 over "
                    "`duration` (0 = at once)."},
    {.path = "ramp.start",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "prescribed",
     .description = "Time the ramp begins."},
    {.path = "ramp.duration",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .only_for = "prescribed",
     .description = "Time the ramp takes to reach 1."},
    {.path = "stop",
     .unit = "s",
     .presence = Presence::derived,
     .default_value = "never",
     .min = at_least(0),
     .only_for = "prescribed",
     .description = "Time the motion stops; the masters are then held where they are."},
    {.path = "hold",
     .kind = ValueKind::choice,
     .presence = Presence::defaulted,
     .default_value = "\"pin\"",
     .choices = hold_choices,
     .only_for = "prescribed",
     .description = "`pin` leaves the directors free, `clamp` holds them at their reference."},
};

const KeySpec load_keys[] = {
    {.path = "type",
     .kind = ValueKind::choice,
     .choices = load_choices,
     .description = "`gravity` and `surface` act on every master, `pressure` on every face "
                    "along its current normal (a follower load), `point`, `line` and `moment` "
                    "on the selected masters."},
    {.path = "acceleration",
     .kind = ValueKind::vec3,
     .unit = "m/s^2",
     .only_for = "gravity",
     .description = "Acceleration of gravity on every master's mass.",
     .effect = Effect::live},
    {.path = "traction",
     .kind = ValueKind::vec3,
     .unit = "N/m^2",
     .only_for = "surface",
     .description = "Force per reference area, fixed direction.",
     .effect = Effect::live},
    {.path = "pressure",
     .unit = "Pa",
     .only_for = "pressure",
     .description = "Pressure along the current normal (positive pushes along +director).",
     .effect = Effect::live},
    {.path = "force",
     .kind = ValueKind::vec3,
     .unit = "N",
     .only_for = "point",
     .description = "Total force, shared equally by the selected masters.",
     .effect = Effect::live},
    {.path = "force",
     .kind = ValueKind::vec3,
     .unit = "N/m",
     .only_for = "line",
     .description = "Force per reference length along the selected masters (at least 2).",
     .effect = Effect::live},
    {.path = "moment",
     .kind = ValueKind::vec3,
     .unit = "N m",
     .only_for = "moment",
     .description = "Total moment, fixed in space, shared by the selected masters in proportion to "
                    "their tributary areas (uniform per length along an edge).",
     .effect = Effect::live},
    only_for(edge_key, concentrated),
    only_for(box_key, concentrated),
    only_for(box_min_key, concentrated),
    only_for(box_max_key, concentrated),
    only_for(plane_key, concentrated),
    only_for(plane_point_key, concentrated),
    only_for(plane_normal_key, concentrated),
    only_for(at_key, concentrated),
    {.path = "ramp",
     .kind = ValueKind::table,
     .presence = Presence::defaulted,
     .default_value = "{start = 0, duration = 0}",
     .description = "The load factor: 0 before `start`, rising linearly to 1 over `duration` "
                    "(0 = a sudden load), 0 again from `end` on.",
     .effect = Effect::live},
    {.path = "ramp.start",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Time the ramp begins.",
     .effect = Effect::live},
    {.path = "ramp.duration",
     .unit = "s",
     .presence = Presence::defaulted,
     .default_value = "0.0",
     .min = at_least(0),
     .description = "Time the ramp takes to reach 1.",
     .effect = Effect::live},
    {.path = "ramp.end",
     .unit = "s",
     .presence = Presence::derived,
     .default_value = "never",
     .rule = "> ramp.start + ramp.duration",
     .description = "Time the load is switched off (factor 0 from then on): with duration 0 a "
                    "rectangular pulse of impulse force x (end - start).",
     .effect = Effect::live},
};

const KeySpec obstacle_keys[] = {
    {.path = "type",
     .kind = ValueKind::choice,
     .choices = obstacle_choices,
     .description = "A fixed rigid obstacle the shell's masters cannot penetrate (penalty, "
                    "see [contact])."},
    {.path = "point",
     .kind = ValueKind::vec3,
     .unit = "m",
     .only_for = "plane",
     .description = "A point on the plane."},
    {.path = "normal",
     .kind = ValueKind::vec3,
     .unit = "-",
     .rule = "non-zero",
     .only_for = "plane",
     .description = "Normal towards the free side."},
    {.path = "center",
     .kind = ValueKind::vec3,
     .unit = "m",
     .only_for = "sphere,cylinder",
     .description = "Centre of the sphere, or of the cylinder's axis segment."},
    {.path = "radius",
     .unit = "m",
     .min = above(0),
     .only_for = "sphere,cylinder",
     .description = "Radius."},
    {.path = "min",
     .kind = ValueKind::vec3,
     .unit = "m",
     .rule = "< max componentwise",
     .only_for = "box",
     .description = "Lower corner of the axis-aligned box."},
    {.path = "max",
     .kind = ValueKind::vec3,
     .unit = "m",
     .only_for = "box",
     .description = "Upper corner of the axis-aligned box."},
    {.path = "axis",
     .kind = ValueKind::vec3,
     .unit = "-",
     .rule = "non-zero",
     .only_for = "cylinder",
     .description = "Direction of the cylinder's axis."},
    {.path = "length",
     .unit = "m",
     .min = above(0),
     .only_for = "cylinder",
     .description = "Length of the cylinder along its axis."},
};

const KeySpec probe_keys[] = {
    {.path = "name",
     .kind = ValueKind::string,
     .rule = "unique; letters, digits, `_`",
     .description = "Names the probe's columns (`<name>_uz`, ...) and its summary entry."},
    {.path = "at",
     .kind = ValueKind::point,
     .unit = "m",
     .rule = "[x, y] on flat shells only (rectangle, annulus, disc; then on the plate)",
     .description = "Reference point `[x, y]` (z = 0) or `[x, y, z]`; the probe follows the "
                    "master nearest to it."},
};

const KeyTable scene_table{
    "", "Scene tables (`[scene]`, `[shell]` or `[solid]`, ...): keys as `table.key`.", scene_keys};
const KeyTable constraint_table{
    "constraint",
    "Each `[[constraint]]` entry. Entries apply in order; a later `clamp`, `pin` or `free` entry "
    "overrides earlier ones on the masters it selects, and an entry that selects no master is an "
    "error.",
    constraint_keys};
const KeyTable load_table{"load",
                          "Each `[[load]]` entry; loads add up. A selection that selects no master "
                          "is an error.",
                          load_keys};
const KeyTable obstacle_table{"obstacle", "Each `[[obstacle]]` entry.", obstacle_keys};
const KeyTable probe_table{"probe", "Each `[[probe]]` entry.", probe_keys};
const KeyTable* const entry_tables[] = {&constraint_table, &load_table, &obstacle_table,
                                        &probe_table};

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

// "With `type = "a"` or `"b"`", for a key that only some variants use.
std::string variants_text(const KeySpec& spec) {
    std::string text = "With `" + std::string(variant_key(spec)) + " = ";
    std::string_view rest = spec.only_for;
    for (bool first = true;; first = false) {
        const std::size_t comma = rest.find(',');
        text += (first ? "\"" : " or \"") + std::string(rest.substr(0, comma)) + "\"";
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
    }
    return text + "`";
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
    case ValueKind::point:
        return "[x, y] or [x, y, z]";
    case ValueKind::table:
        return "table";
    case ValueKind::range:
        return "\"auto\" or [min, max]";
    case ValueKind::automatic_boolean:
        return "\"auto\" or bool";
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
const KeyTable& load_key_table() {
    return load_table;
}
const KeyTable& obstacle_key_table() {
    return obstacle_table;
}
const KeyTable& probe_key_table() {
    return probe_table;
}
std::span<const KeyTable* const> entry_key_tables() {
    return entry_tables;
}
const KeyTable* entry_key_table(std::string_view array) {
    for (const KeyTable* table : entry_tables)
        if (table->array == array) return table;
    return nullptr;
}

bool used_by(const KeySpec& spec, std::string_view variant) {
    if (spec.only_for.empty()) return true;
    std::string_view rest = spec.only_for;
    while (true) {
        const std::size_t comma = rest.find(',');
        if (rest.substr(0, comma) == variant) return true;
        if (comma == std::string_view::npos) return false;
        rest.remove_prefix(comma + 1);
    }
}

std::string_view variant_key(const KeySpec& spec) {
    return spec.path.starts_with("shell.") ? "geometry" : "type";
}

const KeySpec* find_key(const KeyTable& table, std::string_view path, std::string_view only_for) {
    for (const KeySpec& spec : table.keys)
        if (spec.path == path && (only_for.empty() || used_by(spec, only_for))) return &spec;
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
    case ValueKind::point:
        append(interval_text(spec).empty() ? "" : "each " + interval_text(spec));
        break;
    case ValueKind::automatic_boolean:
        append("\"auto\", true or false");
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

std::string bound_value_text(const KeySpec& spec, const Scene& scene) {
    // The accessors take a Scene& so the reader can fill the field; here it is only read.
    Scene& fields = const_cast<Scene&>(scene);
    const Binding& bind = spec.bind;
    const auto number = [](double value) {
        std::string text = format_number(value, "%.17g");
        // A TOML float, so the value reads back as the same kind.
        if (text.find_first_of(".eni") == std::string::npos) text += ".0";
        return text;
    };
    if (bind.numbers) {
        const std::size_t count = spec.kind == ValueKind::vec2   ? 2
                                  : spec.kind == ValueKind::vec3 ? 3
                                                                 : 1;
        const double* values = bind.numbers(fields);
        if (count == 1) return number(values[0]);
        std::string text = "[";
        for (std::size_t i = 0; i < count; ++i)
            text += (i == 0 ? "" : ", ") + number(values[i]);
        return text + "]";
    }
    if (bind.int_value) return std::to_string(*bind.int_value(fields));
    if (bind.long_value) return std::to_string(*bind.long_value(fields));
    if (bind.flag) return *bind.flag(fields) ? "true" : "false";
    if (bind.automatic) {
        const std::optional<bool> value = *bind.automatic(fields);
        return !value ? "\"auto\"" : *value ? "true" : "false";
    }
    throw std::logic_error("scene key " + std::string(spec.path) + " is not bound");
}

std::string_view effect_name(Effect effect) {
    switch (effect) {
    case Effect::display:
        return "display";
    case Effect::live:
        return "live";
    case Effect::rebuild_keep_state:
        return "rebuild-keep-state";
    case Effect::restart:
        return "restart";
    }
    return "";
}

namespace {

// "load.acceleration" for an entry key, the path itself for a scene key.
std::string full_path(const KeyTable& table, const KeySpec& spec) {
    return table.array.empty() ? std::string(spec.path)
                               : std::string(table.array) + "." + std::string(spec.path);
}

bool matches(std::string_view pattern, const std::string& path) {
    if (pattern.empty()) return true;
    const std::string text(pattern);
    if (text.find_first_of("*?[") != std::string::npos)
        return fnmatch(text.c_str(), path.c_str(), 0) == 0;
    return path.find(text) != std::string::npos;
}

const KeyTable* const all_tables[] = {&scene_table, &constraint_table, &load_table, &obstacle_table,
                                      &probe_table};

} // namespace

bool any_key_matches(std::string_view pattern) {
    for (const KeyTable* table : all_tables)
        for (const KeySpec& spec : table->keys)
            if (matches(pattern, full_path(*table, spec))) return true;
    return false;
}

std::string keys_markdown(std::string_view pattern) {
    std::string text;
    for (const KeyTable* table : all_tables) {
        std::string rows;
        for (const KeySpec& spec : table->keys) {
            if (!matches(pattern, full_path(*table, spec))) continue;
            std::string description(spec.description);
            if (!spec.only_for.empty()) description = variants_text(spec) + ": " + description;
            rows += "| `" + std::string(spec.path) + "` | " + markdown_cell(kind_name(spec.kind)) +
                    " | " + markdown_cell(spec.unit) + " | " + markdown_cell(default_cell(spec)) +
                    " | " + markdown_cell(allowed_values(spec)) + " | " +
                    std::string(effect_name(spec.effect)) + " | " + markdown_cell(description) +
                    " |\n";
        }
        if (rows.empty()) continue;
        if (!text.empty()) text += "\n";
        text += std::string(table->heading) + "\n\n";
        text += "| Key | Type | Unit | Default | Allowed | Takes effect | Description |\n";
        text += "|---|---|---|---|---|---|---|\n";
        text += rows;
    }
    return text;
}

std::string keys_by_effect_markdown() {
    constexpr struct {
        Effect effect;
        std::string_view meaning;
    } effects[] = {
        {Effect::display, "the next frame; nothing is simulated again"},
        {Effect::live, "the next step, without a restart: time and step go on, the energy "
                       "balance stays meaningful (a change that moves the energy at once, "
                       "such as a contact stiffness, is booked as external work), a changed "
                       "stable step retimes the run from here"},
        {Effect::rebuild_keep_state,
         "the model is rebuilt on the same lattice, positions, velocities, directors, their "
         "rates, time and step carried over, the stable step recomputed"},
        {Effect::restart, "the run is rebuilt and starts again at t = 0"},
    };
    std::string text;
    for (const auto& [effect, meaning] : effects) {
        std::string keys;
        for (const KeyTable* table : all_tables)
            for (const KeySpec& spec : table->keys) {
                if (spec.effect != effect) continue;
                // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "`" + std::string.
                std::string name(1, '`');
                name += full_path(*table, spec);
                name += '`';
                if (keys.find(name + ",") != std::string::npos || keys.ends_with(name)) continue;
                if (!keys.empty()) keys += ", ";
                keys += name;
            }
        text += "- **" + std::string(effect_name(effect)) + "** (" + std::string(meaning) +
                "): " + keys + ".\n";
    }
    return text + "\nIn a [solid] scene every key but the display keys restarts the run.\n";
}

} // namespace hmps
