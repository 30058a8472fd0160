#include "scene_setup.hpp"

#include "errors.hpp"
#include "keywords.hpp"
#include "number_format.hpp"
#include "obj_reader.hpp"

#include "engine/curved_geometry.hpp"
#include "engine/diagnostics.hpp"
#include "engine/initial.hpp"
#include "engine/integrator.hpp"
#include "engine/mesh_geometry.hpp"
#include "engine/polar_geometry.hpp"
#include "engine/solid_initial.hpp"
#include "engine/solid_stability.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <sys/resource.h>
#include <unistd.h>

namespace hmps {
namespace {

RectangleSpec rectangle_spec(const Scene& scene) {
    RectangleSpec rectangle;
    rectangle.size_x = scene.size[0];
    rectangle.size_y = scene.size[1];
    rectangle.spacing = scene.spacing;
    return rectangle;
}

PolarSpec polar_spec(const Scene& scene) {
    return {.inner_radius = scene.shell.inner_radius,
            .outer_radius = scene.shell.radius,
            .spacing = scene.spacing,
            .slit = scene.shell.slit};
}

ShellGeometry mesh_geometry(const Scene& scene) {
    const ShellSpec& shell = scene.shell;
    std::error_code error;
    if (!std::filesystem::is_regular_file(shell.mesh_file, error))
        throw InputError(shell.location + ": shell.file: cannot read mesh file " + shell.mesh_file +
                         ": " +
                         (std::filesystem::exists(shell.mesh_file, error) ? "not a regular file"
                                                                          : "no such file") +
                         "; allowed: an OBJ file, relative to the scene file's directory");
    ObjMesh mesh = read_obj(shell.mesh_file);
    for (double& x : mesh.vertices)
        x *= shell.mesh_scale;
    try {
        return make_mesh(mesh.vertices, mesh.triangles);
    } catch (const std::invalid_argument& reason) {
        throw InputError(shell.location + ": shell.file: " + shell.mesh_file + ": " +
                         reason.what() +
                         "; allowed: a manifold triangle mesh, every vertex in "
                         "a face, no degenerate triangles");
    }
}

// The shell before placement: a rectangle's own plate coordinates.
ShellGeometry unplaced_geometry(const Scene& scene) {
    const ShellSpec& shell = scene.shell;
    switch (shell.kind) {
    case GeometryKind::rectangle:
        return make_rectangle(rectangle_spec(scene));
    case GeometryKind::cylinder:
        return make_cylinder({.radius = shell.radius,
                              .length = shell.length,
                              .angle = shell.angle,
                              .spacing = scene.spacing});
    case GeometryKind::sphere_cap:
    case GeometryKind::hemisphere:
        return make_sphere_cap({.radius = shell.radius,
                                .hole = shell.hole,
                                .extent = shell.extent,
                                .azimuth = shell.azimuth,
                                .spacing = scene.spacing});
    case GeometryKind::annulus:
    case GeometryKind::disc:
        return make_polar(polar_spec(scene));
    case GeometryKind::mesh:
        return mesh_geometry(scene);
    }
    return {};
}

// A point given in a rectangle's plate coordinates, [x, y, 0], as a reference position.
std::array<double, 3> placed_point(const Scene& scene, const double* plate) {
    const double* r = scene.shell.rotation;
    std::array<double, 3> x{};
    for (int k = 0; k < 3; ++k)
        x[k] = r[3 * k] * plate[0] + r[3 * k + 1] * plate[1] + r[3 * k + 2] * plate[2] +
               scene.shell.translate[k];
    return x;
}

int nearest(const ShellGeometry& geometry, const std::array<double, 3>& point) {
    int best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < geometry.masters(); ++i) {
        const double* x = &geometry.position[3 * static_cast<std::size_t>(i)];
        const double d = std::hypot(x[0] - point[0], x[1] - point[1], x[2] - point[2]);
        if (d < best_distance) best = i, best_distance = d;
    }
    return best;
}

double bounding_diagonal(const ShellGeometry& geometry) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
        lo[k] = std::numeric_limits<double>::infinity();
        hi[k] = -lo[k];
    }
    for (std::size_t i = 0; i < geometry.position.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], geometry.position[i]);
        hi[i % 3] = std::max(hi[i % 3], geometry.position[i]);
    }
    return std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

// The selected masters; `plate` is the rectangle before placement (edges are its sides).
std::vector<int> selected_masters(const Scene& scene, const ShellGeometry& geometry,
                                  const ShellGeometry* plate, const Selection& selection) {
    if (selection.edge) return select_edge(*plate, *selection.edge);
    // Placement keeps the master order, and the lips coincide: a polar edge goes by index.
    if (selection.polar_edge) return select_polar_edge(polar_spec(scene), *selection.polar_edge);
    if (selection.box) {
        // Box corners are written in decimal, lattice coordinates are computed: widen by a
        // round-off margin so a box drawn exactly on a lattice line keeps that line.
        Box box = *selection.box;
        const double margin = 1e-9 * geometry.spacing;
        for (int i = 0; i < 3; ++i) {
            box.lo[i] -= margin;
            box.hi[i] += margin;
        }
        return select_box(geometry, box);
    }
    if (selection.plane) {
        const Plane& plane = *selection.plane;
        const double tolerance = 1e-6 * bounding_diagonal(geometry) + 1e-3 * geometry.spacing;
        std::vector<int> masters;
        for (int i = 0; i < geometry.masters(); ++i) {
            const double* x = &geometry.position[3 * static_cast<std::size_t>(i)];
            double distance = 0.0;
            for (int k = 0; k < 3; ++k)
                distance += (x[k] - plane.point[k]) * plane.normal[k];
            if (std::abs(distance) <= tolerance) masters.push_back(i);
        }
        return masters;
    }
    const std::array<double, 3> at =
        selection.at_on_plate ? placed_point(scene, selection.at->data()) : *selection.at;
    return {nearest(geometry, at)};
}

struct Selector {
    const Scene& scene;
    const ShellGeometry& geometry;
    const ShellGeometry* plate;

    std::vector<int> operator()(const Selection& selection, const std::string& location,
                                const std::string& label) const {
        std::vector<int> masters = selected_masters(scene, geometry, plate, selection);
        if (masters.empty())
            throw InputError(location + ": " + label +
                             ": selects no master; allowed: an edge, box or plane containing at "
                             "least one master (spacing " +
                             format_number(geometry.spacing) + " m)");
        return masters;
    }
};

std::vector<Support> supports(const Selector& select, const Scene& scene) {
    std::vector<Support> support(static_cast<std::size_t>(select.geometry.masters()),
                                 Support::free);
    for (const ConstraintSpec& constraint : scene.constraints) {
        Support kind;
        switch (constraint.kind) {
        case ConstraintKind::clamp:
            kind = Support::clamp;
            break;
        case ConstraintKind::pin:
            kind = Support::pin;
            break;
        case ConstraintKind::free:
            kind = Support::free;
            break;
        default:
            continue;
        }
        for (int master : select(constraint.selection, constraint.location, constraint.label))
            support[static_cast<std::size_t>(master)] = kind;
    }
    return support;
}

std::vector<LoadSpec> loads(const Selector& select, const Scene& scene) {
    std::vector<LoadSpec> specs;
    for (const LoadEntry& entry : scene.loads) {
        std::vector<int> masters;
        if (keyword_of(load_keywords, entry.type).selects_masters)
            masters = select(entry.selection, entry.location, entry.label);
        if (entry.type == LoadKind::line && masters.size() < 2)
            throw InputError(entry.location + ": " + entry.label +
                             ": a line load selects only 1 master; allowed: a selection of at "
                             "least 2 masters along a line (edge, box or plane)");
        LoadSpec spec;
        spec.kind = entry.type;
        std::copy_n(entry.vector, 3, spec.vector);
        spec.pressure = entry.pressure;
        spec.masters = std::move(masters);
        spec.ramp = entry.ramp;
        specs.push_back(std::move(spec));
    }
    return specs;
}

void apply_partial_and_prescribed(const Selector& select, const Scene& scene,
                                  ModelSettings& settings) {
    for (const ConstraintSpec& constraint : scene.constraints) {
        if (constraint.kind == ConstraintKind::symmetry ||
            constraint.kind == ConstraintKind::diaphragm) {
            PartialSupportSpec spec;
            spec.kind = constraint.kind == ConstraintKind::symmetry ? PartialKind::symmetry
                                                                    : PartialKind::diaphragm;
            std::copy_n(constraint.normal, 3, spec.normal);
            spec.masters = select(constraint.selection, constraint.location, constraint.label);
            settings.partial_supports.push_back(std::move(spec));
        } else if (constraint.kind == ConstraintKind::prescribed) {
            PrescribedMotionSpec spec;
            spec.masters = select(constraint.selection, constraint.location, constraint.label);
            std::copy_n(constraint.velocity, 3, spec.velocity);
            spec.ramp = constraint.ramp;
            spec.stop = constraint.stop;
            spec.hold_director = constraint.hold_director;
            settings.prescribed.push_back(std::move(spec));
        }
    }
}

void apply_initial_condition(const Scene& scene, const ShellGeometry& geometry, const Model& model,
                             State& state) {
    std::visit(
        [&](const auto& start) {
            using Start = std::decay_t<decltype(start)>;
            if constexpr (std::is_same_v<Start, CantileverModeStart>) {
                // The mode runs along x from the x- edge (x = 0) over the plate length.
                set_cantilever_mode(model, state, 0.0, scene.size[0], start.tip_velocity);
            } else if constexpr (std::is_same_v<Start, UniformStart>) {
                set_uniform_velocity(model, state, start.velocity);
            } else if constexpr (std::is_same_v<Start, SpinStart>) {
                const double omega[3] = {start.rate * start.axis[0], start.rate * start.axis[1],
                                         start.rate * start.axis[2]};
                double center[3] = {0, 0, 0};
                if (start.center) {
                    std::copy_n(start.center->data(), 3, center);
                } else { // the centre of the reference bounding box
                    for (int k = 0; k < 3; ++k) {
                        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
                        for (int i = 0; i < model.masters; ++i) {
                            lo = std::min(lo, model.reference_position[3 * i + k]);
                            hi = std::max(hi, model.reference_position[3 * i + k]);
                        }
                        center[k] = 0.5 * (lo + hi);
                    }
                }
                set_rigid_spin(model, state, omega, center);
            } else if constexpr (std::is_same_v<Start, RandomPerturbation>) {
                add_random_perturbation(model, state, start);
            } else if constexpr (std::is_same_v<Start, CheckerboardStart>) {
                std::vector<int> signs;
                try {
                    signs = checkerboard_signs(geometry);
                } catch (const std::invalid_argument& error) {
                    throw InputError(scene.file +
                                     ": initial.type = \"checkerboard\": " + error.what());
                }
                set_checkerboard_velocity(model, state, signs, start.velocity);
            }
        },
        scene.initial);
}

// Bytes a run needs per master, measured (peak resident size over masters, bench machine):
// 3.2 kB for a small-rotation shell, 5.0 kB for a finite-rotation cloth with self-contact,
// damping and hourglass control, 2.3 kB for a solid; a Newton or linear static solve keeps a
// sparse LU factor, 100 kB per master at 1 800 and 7 200 masters (scordelis_lo). Rounded up.
constexpr double bytes_per_master_dynamic = 8e3;
constexpr double bytes_per_master_factorised = 160e3;

// The memory a scene may use: the machine's physical memory, or the process's address-space
// limit (setrlimit RLIMIT_AS) when that is lower.
double usable_memory_bytes() {
    double bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                   static_cast<double>(::sysconf(_SC_PAGE_SIZE));
    rlimit limit{};
    if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
        bytes = std::min(bytes, static_cast<double>(limit.rlim_cur));
    return bytes;
}

// Refuses, before anything is allocated, a lattice with more masters than the engine indexes
// (max_masters) or than fit in memory. keys names what sets the count.
void refuse_oversized(const Scene& scene, const std::string& keys, double masters,
                      bool factorised) {
    const double per_master = factorised ? bytes_per_master_factorised : bytes_per_master_dynamic;
    const double memory = usable_memory_bytes();
    const double allowed =
        std::min(static_cast<double>(max_masters), std::floor(memory / per_master));
    if (std::isnan(masters) || masters <= allowed) return; // a NaN count: the builder says why
    throw InputError(
        scene.file + ": " + keys + ": a lattice of " + format_number(masters, "%.3g") +
        " masters, which would need about " + format_number(masters * per_master / 1e9, "%.3g") +
        " GB at " + format_number(per_master / 1e3, "%.3g") + " kB per master" +
        (factorised ? " (a static solve's sparse factor)" : "") + "; allowed: at most " +
        format_number(allowed, "%.0f") + " masters (" + format_number(memory / 1e9, "%.3g") +
        " GB of memory here; never more than " + std::to_string(max_masters) + ")");
}

// The master count of a shell scene's lattice, counted before it is built; meshes are
// counted by make_mesh() once read.
void refuse_oversized_shell(const Scene& scene) {
    const bool factorised =
        scene.static_solve && (scene.static_linear || scene.static_method == StaticMethod::newton);
    try {
        switch (scene.shell.kind) {
        case GeometryKind::rectangle:
            refuse_oversized(scene, "shell.size and shell.spacing",
                             rectangle_master_count(rectangle_spec(scene)), factorised);
            return;
        case GeometryKind::cylinder:
            refuse_oversized(scene, "shell.radius, shell.length, shell.angle and shell.spacing",
                             cylinder_master_count({.radius = scene.shell.radius,
                                                    .length = scene.shell.length,
                                                    .angle = scene.shell.angle,
                                                    .spacing = scene.spacing}),
                             factorised);
            return;
        case GeometryKind::sphere_cap:
        case GeometryKind::hemisphere:
            refuse_oversized(scene, "shell.radius and shell.spacing",
                             sphere_cap_master_count({.radius = scene.shell.radius,
                                                      .hole = scene.shell.hole,
                                                      .extent = scene.shell.extent,
                                                      .azimuth = scene.shell.azimuth,
                                                      .spacing = scene.spacing}),
                             factorised);
            return;
        case GeometryKind::annulus:
        case GeometryKind::disc:
            refuse_oversized(scene,
                             scene.shell.kind == GeometryKind::annulus
                                 ? "shell.inner_radius, shell.outer_radius and shell.spacing"
                                 : "shell.radius and shell.spacing",
                             polar_master_count(polar_spec(scene)), factorised);
            return;
        case GeometryKind::mesh:
            return;
        }
    } catch (const std::invalid_argument& error) {
        throw InputError(scene.file + ": shell: " + error.what());
    }
}

// A shell started deeper inside an obstacle than its contact skin would get a stable step
// cut by the penalty's stiffness (deepest_penetration()): a run that never ends.
void refuse_start_inside_obstacle(const Scene& scene, const Model& model, const State& state) {
    const Penetration deepest = deepest_penetration(model, state);
    if (deepest.master < 0 || !(deepest.distance < -model.contact.skin)) return;
    const double* x = &state.position[3 * static_cast<std::size_t>(deepest.master)];
    throw InputError(scene.file + ": obstacle[" + std::to_string(deepest.obstacle) +
                     "]: the shell starts inside it (master " + std::to_string(deepest.master) +
                     " at " + format_number(x[0]) + ", " + format_number(x[1]) + ", " +
                     format_number(x[2]) + " m, " + format_number(-deepest.distance) +
                     " m deep, beyond the contact skin of " + format_number(model.contact.skin) +
                     " m); allowed: obstacles the shell starts outside of");
}

// Every master clamped leaves a static solve no unknown: a selection drawn too wide.
void refuse_static_without_freedom(const Scene& scene, const std::vector<Support>& support) {
    if (std::any_of(support.begin(), support.end(), [](Support s) { return s != Support::clamp; }))
        return;
    const auto clamp = std::find_if(
        scene.constraints.rbegin(), scene.constraints.rend(),
        [](const ConstraintSpec& constraint) { return constraint.kind == ConstraintKind::clamp; });
    if (clamp == scene.constraints.rend()) return;
    throw InputError(clamp->location + ": " + clamp->label +
                     ": the clamps hold every master, so the static solve has nothing to solve "
                     "for; allowed: clamps that leave some master free");
}

// A run in time needing more steps than any machine finishes (a material stiffer, or a density
// smaller, by many orders of magnitude than the scene was written for) is refused before it
// starts instead of running for ever: 1e12 steps is years of CPU for any shell.
constexpr double max_time_steps = 1e12;

void refuse_endless_run(const Scene& scene, double dt) {
    const double steps = scene.duration / dt;
    if (scene.static_solve || !(steps > max_time_steps)) return;
    throw InputError(scene.file + ": scene.duration: " + format_number(scene.duration) +
                     " s in time steps of " + format_number(dt, "%.3g") + " s is " +
                     format_number(steps, "%.3g") +
                     " steps; allowed: at most 1e12 steps (a shorter duration, or a longer "
                     "stable step: a softer material.young, a larger material.density, a "
                     "coarser shell.spacing)");
}

} // namespace

std::string rotary_inertia_reason(const Scene& scene, const Model& model) {
    if (scene.rotary_inertia_scaling) return "set in the scene";
    return model.thickness < model.spacing ? "auto: h < spacing" : "auto: h >= spacing";
}

ShellGeometry build_geometry(const Scene& scene) {
    ShellGeometry geometry;
    try {
        geometry = unplaced_geometry(scene);
    } catch (const std::invalid_argument& error) {
        throw InputError(scene.file + ": shell: " + error.what());
    }
    place(geometry, scene.shell.rotation, scene.shell.translate);
    return geometry;
}

Setup build_setup(const Scene& scene) {
    if (scene.solid)
        throw InputError(scene.file + ": solid: a [solid] scene has no shell to set up; "
                                      "allowed: build_solid_setup() for it");
    ModelSettings settings;
    settings.thickness = scene.thickness;
    settings.material = scene.material;
    settings.rotations = scene.rotations;
    settings.transverse_shear = scene.transverse_shear;
    settings.across_bond = scene.across_bond;
    settings.small_rotation_bound = scene.theta_max;
    settings.shear_stabilization = scene.shear_stabilization;
    settings.damping = scene.damping;
    settings.obstacles = scene.obstacles;
    settings.contact = scene.contact;
    settings.self_contact = scene.self_contact;

    refuse_oversized_shell(scene);
    Setup setup;
    const bool rectangle = scene.shell.kind == GeometryKind::rectangle;
    if (rectangle) setup.lattice = rectangle_lattice(rectangle_spec(scene));
    const ShellGeometry geometry = build_geometry(scene);
    std::optional<ShellGeometry> plate;
    if (rectangle) plate = make_rectangle(rectangle_spec(scene));
    const Selector select{scene, geometry, plate ? &*plate : nullptr};

    // "auto": scaled exactly when rotation would otherwise limit the step (h < dx).
    settings.rotary_inertia_scaling =
        scene.rotary_inertia_scaling.value_or(scene.thickness < geometry.spacing);
    // "auto": on exactly when bending, ~h^3, is too weak to hold the director checkerboard.
    settings.director_hourglass =
        scene.director_hourglass.value_or(scene.thickness < geometry.spacing);
    settings.support = supports(select, scene);
    if (scene.static_solve) refuse_static_without_freedom(scene, settings.support);
    settings.loads = loads(select, scene);
    apply_partial_and_prescribed(select, scene, settings);
    try {
        setup.model = build_model(geometry, settings);
    } catch (const std::invalid_argument& error) {
        // The reader's checks should leave nothing for the engine to reject; if they do not,
        // the engine's reason is still an input error.
        throw InputError(scene.file + ": " + error.what());
    }
    setup.state = make_rest_state(setup.model);
    apply_initial_condition(scene, geometry, setup.model, setup.state);
    refuse_start_inside_obstacle(scene, setup.model, setup.state);

    for (const ProbeSpec& spec : scene.probes) {
        const std::array<double, 3> point =
            spec.on_plate ? placed_point(scene, spec.at)
                          : std::array<double, 3>{spec.at[0], spec.at[1], spec.at[2]};
        Probe probe;
        probe.name = spec.name;
        probe.master = nearest_master(setup.model, point.data());
        if (probe.master < 0)
            throw InputError(scene.file + ": probe \"" + spec.name + "\": at " +
                             format_number(point[0]) + ", " + format_number(point[1]) + ", " +
                             format_number(point[2]) +
                             " m is so far from the shell that no distance to it is finite; "
                             "allowed: a point near the shell (|coordinates| below 1e150 m)");
        for (int i = 0; i < 3; ++i)
            probe.reference[i] =
                setup.model.reference_position[3 * static_cast<std::size_t>(probe.master) + i];
        setup.probes.push_back(probe);
    }
    setup.dt_elastic = elastic_time_step(setup.model, setup.state);
    setup.dt_stable = stable_time_step_from_elastic(setup.model, setup.dt_elastic);
    setup.dt = scene.safety * setup.dt_stable;
    refuse_endless_run(scene, setup.dt);
    return setup;
}

SolidSetup build_solid_setup(const Scene& scene) {
    if (!scene.solid)
        throw InputError(scene.file + ": solid: missing; allowed: a scene with [solid]");
    SolidSpec spec;
    std::copy_n(scene.solid->size, 3, spec.size);
    spec.spacing = scene.solid->spacing;
    spec.material = scene.material;
    for (const ConstraintSpec& constraint : scene.constraints)
        spec.clamped.push_back(*constraint.selection.face);
    SolidSetup setup;
    try {
        refuse_oversized(scene, "solid.size and solid.spacing", solid_master_count(spec), false);
        setup.model = build_solid_model(spec);
    } catch (const std::invalid_argument& error) {
        throw InputError(scene.file + ": " + error.what());
    }
    setup.state = make_solid_rest_state(setup.model);
    std::visit(
        [&](const auto& start) {
            using Start = std::decay_t<decltype(start)>;
            if constexpr (std::is_same_v<Start, CantileverModeStart>) {
                // As for a rectangle: along x from the x- face over the block's length.
                set_solid_cantilever_mode(setup.model, setup.state, 0.0, scene.solid->size[0],
                                          start.tip_velocity);
            } else if constexpr (std::is_same_v<Start, UniformStart>) {
                set_solid_uniform_velocity(setup.model, setup.state, start.velocity);
            } else if constexpr (!std::is_same_v<Start, RestStart>) {
                // The reader accepts only rest, uniform and cantilever_mode with [solid].
                throw std::logic_error("a [solid] scene with a shell's initial type");
            }
        },
        scene.initial);

    const SolidModel& model = setup.model;
    for (const ProbeSpec& spec : scene.probes) {
        Probe probe;
        probe.name = spec.name;
        double best = std::numeric_limits<double>::infinity();
        for (int i = 0; i < model.masters; ++i) {
            const double* x = &model.reference_position[3 * static_cast<std::size_t>(i)];
            const double d = std::hypot(x[0] - spec.at[0], x[1] - spec.at[1], x[2] - spec.at[2]);
            if (d < best) best = d, probe.master = i;
        }
        std::copy_n(&model.reference_position[3 * static_cast<std::size_t>(probe.master)], 3,
                    probe.reference);
        setup.probes.push_back(probe);
    }
    try {
        setup.dt_stable = solid_stable_time_step(model);
    } catch (const std::invalid_argument& error) {
        throw InputError(scene.file + ": [[constraint]]: " + error.what() +
                         "; allowed: clamps that leave some master free");
    }
    setup.dt = scene.safety * setup.dt_stable;
    return setup;
}

} // namespace hmps
