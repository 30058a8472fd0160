#include "scene_setup.hpp"

#include "errors.hpp"
#include "number_format.hpp"

#include "engine/diagnostics.hpp"
#include "engine/initial.hpp"
#include "engine/integrator.hpp"

#include <stdexcept>
#include <type_traits>
#include <variant>

namespace hmps {
namespace {

std::vector<int> selected_masters(const ShellGeometry& geometry, const ConstraintSpec& constraint) {
    if (constraint.edge) return select_edge(geometry, *constraint.edge);
    // Box corners are written in decimal, lattice coordinates are computed: widen by a
    // round-off margin so a box drawn exactly on a lattice line keeps that line.
    Box box = *constraint.box;
    const double margin = 1e-9 * geometry.spacing;
    for (int i = 0; i < 2; ++i) {
        box.lo[i] -= margin;
        box.hi[i] += margin;
    }
    return select_box(geometry, box);
}

std::vector<Support> supports(const ShellGeometry& geometry, const Scene& scene) {
    std::vector<Support> support(static_cast<std::size_t>(geometry.masters()), Support::free);
    for (const ConstraintSpec& constraint : scene.constraints) {
        const std::vector<int> masters = selected_masters(geometry, constraint);
        if (masters.empty())
            throw InputError(constraint.location + ": " + constraint.label +
                             ": selects no master; allowed: an edge or a box containing at "
                             "least one master (spacing " +
                             format_number(geometry.spacing) + " m)");
        for (int master : masters)
            support[static_cast<std::size_t>(master)] = constraint.support;
    }
    return support;
}

void apply_initial_condition(const Scene& scene, const Model& model, State& state) {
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
                set_rigid_spin(model, state, omega, start.center);
            } else if constexpr (std::is_same_v<Start, RandomPerturbation>) {
                add_random_perturbation(model, state, start);
            }
        },
        scene.initial);
}

} // namespace

Setup build_setup(const Scene& scene) {
    RectangleSpec rectangle;
    rectangle.size_x = scene.size[0];
    rectangle.size_y = scene.size[1];
    rectangle.spacing = scene.spacing;

    ModelSettings settings;
    settings.thickness = scene.thickness;
    settings.material = scene.material;
    settings.rotations = scene.rotations;
    settings.rotary_inertia_scaling = scene.rotary_inertia_scaling;
    settings.small_rotation_bound = scene.theta_max;

    Setup setup;
    setup.lattice = rectangle_lattice(rectangle);
    try {
        const ShellGeometry geometry = make_rectangle(rectangle);
        settings.support = supports(geometry, scene);
        setup.model = build_model(geometry, settings);
    } catch (const std::invalid_argument& error) {
        // The reader's checks should leave nothing for the engine to reject; if they do not,
        // the engine's reason is still an input error.
        throw InputError(scene.file + ": " + error.what());
    }
    setup.state = make_rest_state(setup.model);
    apply_initial_condition(scene, setup.model, setup.state);

    for (const ProbeSpec& spec : scene.probes) {
        const double point[3] = {spec.at[0], spec.at[1], 0.0};
        Probe probe;
        probe.name = spec.name;
        probe.master = nearest_master(setup.model, point);
        for (int i = 0; i < 3; ++i)
            probe.reference[i] =
                setup.model.reference_position[3 * static_cast<std::size_t>(probe.master) + i];
        setup.probes.push_back(probe);
    }
    setup.dt_stable = stable_time_step(setup.model);
    setup.dt = scene.safety * setup.dt_stable;
    return setup;
}

} // namespace hmps
