#include "run.hpp"

#include "archive.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
#include "number_format.hpp"

#include "engine/diagnostics.hpp"
#include "engine/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace hmps {

namespace {

// Most steps per engine call: enough that its one fork is spread thin, few enough that the
// probe positions it returns stay small for any checks.interval.
constexpr int max_chunk = 64;

// What one timeseries row of a shell run is computed from.
struct ShellSample {
    double time;
    Energies e;
    Momenta p;
    double max_rotation;
    double energy_error;
};

// The shell's timeseries columns, in file order; the probes' _ux, _uy, _uz follow.
constexpr Column<ShellSample> shell_columns[] = {
    {"time", "s", [](const ShellSample& s) { return s.time; }},
    {"kinetic_translational", "J", [](const ShellSample& s) { return s.e.kinetic_translational; }},
    {"kinetic_rotational", "J", [](const ShellSample& s) { return s.e.kinetic_rotational; }},
    {"membrane", "J", [](const ShellSample& s) { return s.e.membrane; }},
    {"shear", "J", [](const ShellSample& s) { return s.e.shear; }},
    {"bending", "J", [](const ShellSample& s) { return s.e.bending; }},
    {"total", "J", [](const ShellSample& s) { return s.e.total(); }},
    {"energy_rel_error", "1", [](const ShellSample& s) { return s.energy_error; }},
    {"linear_x", "kg m/s", [](const ShellSample& s) { return s.p.linear[0]; }},
    {"linear_y", "kg m/s", [](const ShellSample& s) { return s.p.linear[1]; }},
    {"linear_z", "kg m/s", [](const ShellSample& s) { return s.p.linear[2]; }},
    {"angular_x", "kg m^2/s", [](const ShellSample& s) { return s.p.angular[0]; }},
    {"angular_y", "kg m^2/s", [](const ShellSample& s) { return s.p.angular[1]; }},
    {"angular_z", "kg m^2/s", [](const ShellSample& s) { return s.p.angular[2]; }},
    {"max_rotation", "rad", [](const ShellSample& s) { return s.max_rotation; }},
    {"contact", "J", [](const ShellSample& s) { return s.e.contact; }},
    {"external_work", "J", [](const ShellSample& s) { return s.e.external_work; }},
    {"dissipated", "J", [](const ShellSample& s) { return s.e.dissipated; }},
};

EnergyTerms initial_terms(const Model& model, const State& state) {
    const Energies e = energies(model, state);
    return {e.total(), e.balance(), e.external_work, e.dissipated};
}

// A static solve's load factor column follows `time`.
constexpr std::size_t load_factor_column = 1;

std::vector<std::string> with_load_factor(std::vector<std::string> columns, bool load_path,
                                          const char* text) {
    if (load_path) columns.insert(columns.begin() + load_factor_column, text);
    return columns;
}

} // namespace

Run::Run(Model model, State state, std::vector<Probe> probes, const RunSettings& settings,
         bool load_path)
    : model_(std::move(model)), state_(std::move(state)),
      record_(std::move(probes), settings,
              with_load_factor(column_names(shell_columns), load_path, "load_factor"),
              with_load_factor(column_units(shell_columns), load_path, "-"),
              initial_terms(model_, state_)),
      load_path_(load_path) {
    for (const Probe& probe : record_.probes())
        probe_masters_.push_back(probe.master);
    probe_positions_.resize(3 * probe_masters_.size() * static_cast<std::size_t>(max_chunk));
    record_.record_step(state_.time, model_.reference_position, state_.position);
    record_sample();
}

void Run::advance_to_step(long long end_step) {
    advance_run_to_step(*this, record_, end_step, max_chunk);
}

void Run::step_engine(long long count) {
    double time = state_.time;
    advance(model_, state_, record_.settings().dt, count, probe_masters_, probe_positions_,
            spring_ ? &*spring_ : nullptr);
    const std::size_t probes = probe_masters_.size();
    for (long long k = 0; k < count; ++k) {
        time += record_.settings().dt; // as the engine sums it: the same times to the bit
        const std::size_t first = 3 * probes * static_cast<std::size_t>(k);
        record_.record_step(time, model_.reference_position,
                            [&](std::size_t p) { return probe_positions_[first + 3 * p + 2]; });
    }
}

StaticResult Run::solve_static(const StaticSettings& settings, StaticMethod method, bool linear,
                               const ArcLengthSettings& arc) {
    if (record_.take_initial_check()) check();
    StaticSettings solve = settings;
    int increments = 0;
    if (load_path_)
        solve.on_increment = [&](const State& state, double load_factor) {
            record_sample(load_factor); // the solvers move state_ itself
            ++increments;
            if (settings.on_increment) settings.on_increment(state, load_factor);
        };
    const StaticResult result =
        linear                               ? linear_static_response(model_, state_, solve)
        : method == StaticMethod::newton     ? newton_to_static(model_, state_, solve)
        : method == StaticMethod::arc_length ? arc_length_to_static(model_, state_, solve, arc)
                                             : relax_to_static(model_, state_, solve);
    record_.record_step(state_.time, model_.reference_position, state_.position);
    if (!load_path_ || increments == 0 || !result.converged)
        record_sample(result.converged ? settings.load_scale
                                       : std::numeric_limits<double>::quiet_NaN());
    const Health health = check_health(model_, state_);
    if (health.trouble == Trouble::not_finite)
        fail("non-finite state at " + master_text(model_.reference_position, health.master) +
             " in the static solve: " +
             (method == StaticMethod::relaxation && !linear
                  ? record_.settings().lower_safety_remedy()
                  : std::string("raise static.load_steps (now ") +
                        std::to_string(settings.load_steps) + ")"));
    return result;
}

void Run::record_sample(double load_factor) {
    const Energies e = energies(model_, state_);
    const double error = record_.track_energy(terms(e));
    const ShellSample sample{state_.time, e, momenta(model_, state_),
                             max_rotation(model_, state_).value, error};
    std::vector<double>& row = record_.begin_sample(state_.step);
    const std::size_t start = row.size();
    append_columns(shell_columns, sample, row);
    if (load_path_)
        row.insert(row.begin() + static_cast<std::ptrdiff_t>(start + load_factor_column),
                   load_factor);
    for (const Probe& probe : record_.probes()) {
        double u[3];
        displacement(model_, state_, probe.master, u);
        row.insert(row.end(), u, u + 3);
    }
}

void Run::check() {
    const RunSettings& settings = record_.settings();
    const Health health = check_health(model_, state_);
    if (health.trouble == Trouble::not_finite)
        fail("non-finite state at " + master_text(model_.reference_position, health.master) +
             ": the step is unstable; " + settings.lower_safety_remedy() + thin_sheet_remedy());
    const double error = record_.track_energy(terms(energies(model_, state_)));
    if (error > settings.energy_growth) {
        // The fastest master is where a growing instability shows first.
        int fastest = 0;
        double fastest_speed = -1.0;
        for (int i = 0; i < model_.masters; ++i) {
            const double* v = &state_.velocity[3 * static_cast<std::size_t>(i)];
            const double speed = std::hypot(v[0], v[1], v[2]);
            if (speed > fastest_speed) fastest = i, fastest_speed = speed;
        }
        fail("energy balance drifted by " + format_number(100.0 * error) + " % of " +
             format_number(record_.energy_scale()) +
             " J (the largest of the initial energy and the external and dissipated work; "
             "limit checks.energy_growth = " +
             format_number(settings.energy_growth) + "), fastest at " +
             master_text(model_.reference_position, fastest) + "; " +
             settings.lower_safety_remedy() + thin_sheet_remedy());
    }
    // After the energy check: an unstable step also throws directors past the bound, and
    // then the step, not the load, is what to change.
    if (health.trouble == Trouble::rotation_bound)
        fail("|theta| = " + format_number(health.value) + " rad at " +
             master_text(model_.reference_position, health.master) +
             " passed the small-rotation model's bound model.theta_max = " +
             format_number(model_.options.small_rotation_bound) +
             " rad; use model.rotations = \"finite\" or a smaller load");
}

std::string Run::thin_sheet_remedy() const {
    if (model_.director_hourglass || !(model_.thickness < model_.spacing)) return {};
    return ", or, for a sheet thinner than its spacing held at points, set "
           "model.director_hourglass = true (a director checkerboard that only bending resists)";
}

void Run::fail(const std::string& what) {
    // The failing state goes into the timeseries, so the output shows what went wrong.
    if (!record_.sampled_at(state_.step)) record_sample();
    throw NumericalFailure(record_.failure_text(state_.step, state_.time, what));
}

namespace {

// Every array of the State, derived ones (forces, slave energies and work) included: a
// restored state then steps on exactly as the saved one would have, whatever the engine reads
// from the previous step. The two memos named below are left out and rebuilt.
// StateRef is State or const State.
template <class StateRef, class Visit> void visit_state_arrays(StateRef& state, Visit visit) {
    visit("state.position", state.position);
    visit("state.velocity", state.velocity);
    visit("state.director", state.director);
    visit("state.angular_velocity", state.angular_velocity);
    visit("state.theta", state.theta);
    visit("state.theta_rate", state.theta_rate);
    visit("state.force", state.force);
    visit("state.external_force", state.external_force);
    visit("state.director_force", state.director_force);
    visit("state.external_director_force", state.external_director_force);
    visit("state.previous_position", state.previous_position);
    visit("state.previous_director", state.previous_director);
    visit("state.slave_dissipation", state.slave_dissipation);
    // Not state.previous_strain: a restored state has previous_strain_valid false, and the
    // first viscous pass takes the same bits from previous_position.
    visit("state.slave_energy", state.slave_energy);
    visit("state.slave_work", state.slave_work);
    visit("state.entry_director_work", state.entry_director_work);
    visit("state.contact_energy", state.contact_energy);
    visit("state.contact_normal_force", state.contact_normal_force);
    // Not the self-contact hash and candidate lists: a restored state rebuilds them, and the
    // forces do not depend on when they were built (self_contact.hpp).
}

} // namespace

void Run::save(ArchiveWriter& archive) const {
    archive.add("state.time", state_.time);
    archive.add("state.step", state_.step);
    archive.add("state.work", std::span<const double>(std::vector<double>{
                                  state_.external_work, state_.dissipated, state_.viscous_work}));
    visit_state_arrays(state_, [&](const char* name, const auto& values) {
        archive.add(name, std::span(values));
    });
    record_.save(archive);
}

void Run::restore(const ArchiveReader& archive) {
    State state = state_;
    state.time = archive.scalar("state.time");
    state.step = archive.integer("state.step");
    const std::vector<double> work = archive.f64("state.work");
    if (work.size() != 3) throw InputError(archive.origin() + ": damaged checkpoint (state.work)");
    state.external_work = work[0], state.dissipated = work[1], state.viscous_work = work[2];
    visit_state_arrays(state, [&](const char* name, auto& values) {
        using Value = typename std::decay_t<decltype(values)>::value_type;
        std::vector<Value> saved;
        if constexpr (std::is_same_v<Value, double>)
            saved = archive.f64(name);
        else
            saved = archive.i32(name);
        if (saved.size() != values.size())
            throw InputError(archive.origin() + ": " + name + " has " +
                             std::to_string(saved.size()) + " values, this scene's model " +
                             std::to_string(values.size()) +
                             "; allowed: a checkpoint of this scene with these overrides");
        values = std::move(saved);
    });
    // What the file leaves out is derived again from what it holds.
    state.previous_strain_valid = false;
    state.contact_list_reach = 0.0;
    record_.restore(archive);
    state_ = std::move(state);
    // The restored forces are the saved run's, without this spring's last pull.
    if (spring_) spring_->force = {};
}

void Run::change(const std::function<void(Model&, State&, RunSettings&)>& edit) {
    RunSettings settings = record_.settings();
    const int masters = model_.masters, slaves = model_.slaves;
    // The edit may recompute the forces without the spring: it lets go first, and pulls again
    // from the next step end on.
    if (spring_) withdraw_pointer_spring(model_, state_, *spring_);
    edit(model_, state_, settings);
    if (model_.masters != masters || model_.slaves != slaves)
        throw std::logic_error("Run::change: another lattice (" + std::to_string(model_.masters) +
                               " masters, was " + std::to_string(masters) + ")");
    record_.set_settings(settings, state_.step, state_.time);
}

EnergyTerms Run::terms(const Energies& e) const {
    EnergyTerms terms{e.total(), e.balance(), e.external_work, e.dissipated};
    if (spring_)
        terms.held = pointer_spring_energy(model_, state_, *spring_, record_.settings().dt);
    return terms;
}

void Run::set_pointer_spring(std::optional<PointerSpring> spring) {
    if (!spring) {
        if (spring_) withdraw_pointer_spring(model_, state_, *spring_);
        spring_.reset();
        return;
    }
    check_pointer_spring(model_, *spring);
    // The same attachment keeps the force it applied (it is in state.force); another one
    // starts without.
    if (spring_ && spring_->spring.masters == spring->masters &&
        spring_->spring.weights == spring->weights) {
        spring_->spring = *spring;
        return;
    }
    if (spring_) withdraw_pointer_spring(model_, state_, *spring_);
    spring_ = hold_pointer_spring(state_, *spring);
}

} // namespace hmps
