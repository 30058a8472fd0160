#include "live_parameters.hpp"

#include "errors.hpp"
#include "scene_setup.hpp"

#include "engine/contact.hpp"
#include "engine/diagnostics.hpp"
#include "engine/forces.hpp"
#include "engine/stability.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace hmps {
namespace {

void apply_settings(const Scene& next, double end_time, RunSettings& settings) {
    settings.energy_growth = next.energy_growth;
    settings.check_interval = next.check_interval;
    settings.safety = next.safety;
    settings.output_interval = next.output_interval > 0.0 ? next.output_interval : end_time / 500.0;
}

// The contact energy per master at the current positions with the model's contact, without
// touching the forces of the state (they stay those the last step ended with).
void refresh_contact_energy(const Model& model, State& state) {
    State scratch = state;
    std::fill(scratch.force.begin(), scratch.force.end(), 0.0);
    add_contact_forces(model, scratch);
    state.contact_energy = std::move(scratch.contact_energy);
}

} // namespace

StepLimits apply_live_keys(const Scene& next, double end_time, double dt_elastic, Run& run) {
    const Model& current = run.model();
    if (next.loads.size() != current.loads.size())
        throw std::logic_error("apply_live_keys: the loads of the model and the scene differ");
    // The contact's resolved form (stiffness per master, skin, self-contact) from the scene's
    // values, made before anything changes: it is the one part that can still be refused.
    std::optional<ContactModel> contact;
    if (current.contact.active()) {
        ModelSettings contact_settings;
        contact_settings.obstacles = next.obstacles;
        contact_settings.contact = next.contact;
        contact_settings.self_contact = next.self_contact;
        try {
            contact = make_contact_model(current, contact_settings);
        } catch (const std::invalid_argument& error) {
            throw InputError(next.file + ": " + error.what());
        }
        const ContactModel& c = *contact;
        const bool changed = c.skin != current.contact.skin ||
                             c.stiffness != current.contact.stiffness ||
                             c.self.distance != current.contact.self.distance ||
                             c.self.stiffness != current.contact.self.stiffness;
        if (!changed) contact.reset();
    }
    StepLimits limits{dt_elastic, 0.0};
    run.change([&](Model& model, State& state, RunSettings& settings) {
        const Energies before = energies(model, state);
        apply_settings(next, end_time, settings);
        model.options.small_rotation_bound = next.theta_max;
        model.options.damping = next.damping;
        model.options.friction = next.contact.friction;
        // Strain-rate damping switched on mid-run needs the start-of-step configuration.
        if (model.options.damping.strain_rate > 0.0 && state.previous_position.empty()) {
            state.previous_position = state.position;
            state.previous_director = state.director;
            state.slave_dissipation.assign(model.slaves, 0.0);
            state.previous_strain.assign(strain_measures * model.slaves, 0.0);
            state.previous_strain_valid = false;
        }
        for (std::size_t k = 0; k < next.loads.size(); ++k) {
            Load& load = model.loads[k];
            std::copy_n(next.loads[k].vector, 3, load.vector);
            load.pressure = next.loads[k].pressure;
            load.ramp = next.loads[k].ramp;
        }
        if (contact) {
            model.contact = std::move(*contact);
            refresh_contact_energy(model, state);
        }
        limits.dt_stable = stable_time_step_from_elastic(model, dt_elastic);
        settings.dt = next.safety * limits.dt_stable;
        const Energies after = energies(model, state);
        state.external_work += after.balance() - before.balance();
    });
    return limits;
}

StepLimits rebuild_keep_state(const Scene& next, double end_time, Run& run) {
    Setup setup = build_setup(next);
    const Model& old_model = run.model();
    const State& old = run.state();
    if (setup.model.masters != old_model.masters || setup.model.rotations != old_model.rotations)
        throw std::logic_error("rebuild_keep_state: the rebuilt model has another lattice");
    State state = std::move(setup.state);
    state.time = old.time;
    state.step = old.step;
    state.position = old.position;
    state.velocity = old.velocity;
    state.director = old.director;
    state.angular_velocity = old.angular_velocity;
    state.theta = old.theta;
    state.theta_rate = old.theta_rate;
    state.external_work = old.external_work;
    state.dissipated = old.dissipated;
    state.viscous_work = old.viscous_work;
    if (!state.previous_position.empty()) {
        state.previous_position = state.position;
        state.previous_director = state.director;
        state.previous_strain_valid = false;
    }
    compute_forces(setup.model, state);
    const Energies before = energies(old_model, old);
    const Energies after = energies(setup.model, state);
    state.external_work += after.balance() - before.balance();
    StepLimits limits;
    limits.dt_elastic = elastic_time_step(setup.model, state);
    limits.dt_stable = stable_time_step_from_elastic(setup.model, limits.dt_elastic);
    run.change([&](Model& model, State& run_state, RunSettings& settings) {
        model = std::move(setup.model);
        run_state = std::move(state);
        apply_settings(next, end_time, settings);
        settings.dt = next.safety * limits.dt_stable;
    });
    return limits;
}

} // namespace hmps
