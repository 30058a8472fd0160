#include "run.hpp"

#include "errors.hpp"
#include "interrupt.hpp"
#include "number_format.hpp"

#include "engine/diagnostics.hpp"
#include "engine/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace hmps {

namespace {

// Most steps per engine call: enough that its one fork is spread thin, few enough that the
// probe positions it returns stay small for any checks.interval.
constexpr int max_chunk = 64;

} // namespace

Run::Run(Model model, State state, std::vector<Probe> probes, const RunSettings& settings)
    : model_(std::move(model)), state_(std::move(state)), probes_(std::move(probes)),
      settings_(settings), histories_(probes_.size()),
      schedule_(settings.output_interval, settings.dt) {
    for (const Probe& probe : probes_)
        probe_masters_.push_back(probe.master);
    probe_positions_.resize(3 * probes_.size() *
                            static_cast<std::size_t>(std::min(settings.check_interval, max_chunk)));
    timeseries_.columns = {"time",
                           "kinetic_translational",
                           "kinetic_rotational",
                           "membrane",
                           "shear",
                           "bending",
                           "total",
                           "energy_rel_error",
                           "linear_x",
                           "linear_y",
                           "linear_z",
                           "angular_x",
                           "angular_y",
                           "angular_z",
                           "max_rotation",
                           "contact",
                           "external_work",
                           "dissipated"};
    for (const Probe& probe : probes_)
        for (const char* axis : {"_ux", "_uy", "_uz"})
            timeseries_.columns.push_back(probe.name + axis);
    const Energies e = energies(model_, state_);
    initial_energy_ = e.total();
    initial_balance_ = e.balance();
    update_energy_scale(e);
    record_step();
    record_sample();
}

long long Run::steps_to_reach(double end_time) const {
    return hmps::steps_to_reach(end_time, settings_.dt);
}

void Run::advance_to(double end_time) {
    advance_to_step(steps_to_reach(end_time));
}

void Run::advance_steps(long long count) {
    advance_to_step(state_.step + count);
}

void Run::advance_to_step(long long end_step) {
    if (!initial_state_checked_) {
        initial_state_checked_ = true;
        check();
    }
    while (state_.step < end_step) {
        throw_if_interrupted(); // between chunks, with every step so far recorded
        // The steps up to the next check or sample in one engine call, which runs them in
        // one parallel region; the per-step records are filled in from its probe positions.
        const long long count = steps_to_next_event(end_step);
        double time = state_.time;
        advance(model_, state_, settings_.dt, count, probe_masters_, probe_positions_);
        for (long long k = 0; k < count; ++k) {
            time += settings_.dt; // as the engine sums it: the same times to the bit
            step_times_.push_back(time);
            const std::size_t first = 3 * probes_.size() * static_cast<std::size_t>(k);
            record_probe_displacements(
                probes_, model_.reference_position,
                [&](std::size_t p) { return probe_positions_[first + 3 * p + 2]; }, histories_);
        }
        const bool sample_due = schedule_.take(state_.time);
        if (sample_due) record_sample();
        if (sample_due || state_.step % settings_.check_interval == 0) check();
    }
}

long long Run::steps_to_next_event(long long end_step) const {
    const long long to_check = settings_.check_interval - state_.step % settings_.check_interval;
    const long long limit = std::min({end_step - state_.step, to_check, 1LL * max_chunk});
    double time = state_.time;
    for (long long k = 1; k < limit; ++k) {
        time += settings_.dt;
        if (schedule_.due(time)) return k;
    }
    return limit;
}

void Run::record_step() {
    step_times_.push_back(state_.time);
    record_probe_displacements(probes_, model_.reference_position, state_.position, histories_);
}

void Run::update_energy_scale(const Energies& e) {
    energy_scale_ = std::max({energy_scale_, std::abs(initial_energy_), std::abs(e.external_work),
                              std::abs(e.dissipated)});
}

double Run::energy_error(const Energies& e) const {
    const double scale =
        std::max({energy_scale_, std::abs(e.external_work), std::abs(e.dissipated)});
    return scale == 0.0 ? 0.0 : std::abs(e.balance() - initial_balance_) / scale;
}

StaticResult Run::solve_static(const StaticSettings& settings, StaticMethod method, bool linear) {
    if (!initial_state_checked_) {
        initial_state_checked_ = true;
        check();
    }
    const StaticResult result = linear ? linear_static_response(model_, state_, settings)
                                : method == StaticMethod::newton
                                    ? newton_to_static(model_, state_, settings)
                                    : relax_to_static(model_, state_, settings);
    record_step();
    record_sample();
    const Health health = check_health(model_, state_);
    if (health.trouble == Trouble::not_finite)
        fail("non-finite state at " + master_text(health.master) + " in the static solve: " +
             (method == StaticMethod::relaxation && !linear
                  ? settings_.lower_safety_remedy()
                  : std::string("raise static.load_steps (now ") +
                        std::to_string(settings.load_steps) + ")"));
    return result;
}

void Run::record_sample() {
    const Energies e = energies(model_, state_);
    const Momenta p = momenta(model_, state_);
    update_energy_scale(e);
    const double error = energy_error(e);
    max_energy_error_ = std::max(max_energy_error_, error);
    std::vector<double>& row = timeseries_.values;
    for (double value :
         {state_.time, e.kinetic_translational, e.kinetic_rotational, e.membrane, e.shear,
          e.bending, e.total(), error, p.linear[0], p.linear[1], p.linear[2], p.angular[0],
          p.angular[1], p.angular[2], max_rotation(model_, state_).value, e.contact,
          e.external_work, e.dissipated})
        row.push_back(value);
    for (const Probe& probe : probes_) {
        double u[3];
        displacement(model_, state_, probe.master, u);
        row.insert(row.end(), u, u + 3);
    }
    last_sample_step_ = state_.step;
}

std::string RunSettings::lower_safety_remedy() const {
    std::string text = "lower time.safety (now " + format_number(safety);
    if (safety > 0.5 * std::sqrt(3.0) && safety <= 1.0)
        text += "; with the highest modes excited, at most 0.86, below the leapfrog's "
                "nonlinear resonance at omega dt = sqrt 3";
    return text + ")";
}

void Run::check() {
    const Health health = check_health(model_, state_);
    if (health.trouble == Trouble::not_finite)
        fail("non-finite state at " + master_text(health.master) + ": the step is unstable; " +
             settings_.lower_safety_remedy() + thin_sheet_remedy());
    const Energies e = energies(model_, state_);
    update_energy_scale(e);
    const double error = energy_error(e);
    max_energy_error_ = std::max(max_energy_error_, error);
    if (error > settings_.energy_growth) {
        // The fastest master is where a growing instability shows first.
        int fastest = 0;
        double fastest_speed = -1.0;
        for (int i = 0; i < model_.masters; ++i) {
            const double* v = &state_.velocity[3 * static_cast<std::size_t>(i)];
            const double speed = std::hypot(v[0], v[1], v[2]);
            if (speed > fastest_speed) fastest = i, fastest_speed = speed;
        }
        fail("energy balance drifted by " + format_number(100.0 * error) + " % of " +
             format_number(energy_scale_) +
             " J (the largest of the initial energy and the external and dissipated work; "
             "limit checks.energy_growth = " +
             format_number(settings_.energy_growth) + "), fastest at " + master_text(fastest) +
             "; " + settings_.lower_safety_remedy() + thin_sheet_remedy());
    }
    // After the energy check: an unstable step also throws directors past the bound, and
    // then the step, not the load, is what to change.
    if (health.trouble == Trouble::rotation_bound)
        fail("|theta| = " + format_number(health.value) + " rad at " + master_text(health.master) +
             " passed the small-rotation model's bound model.theta_max = " +
             format_number(model_.small_rotation_bound) +
             " rad; use model.rotations = \"finite\" or a smaller load");
}

std::string Run::thin_sheet_remedy() const {
    if (model_.director_hourglass || !(model_.thickness < model_.spacing)) return {};
    return ", or, for a sheet thinner than its spacing held at points, set "
           "model.director_hourglass = true (a director checkerboard that only bending resists)";
}

std::string Run::master_text(int master) const {
    const double* x = &model_.reference_position[3 * static_cast<std::size_t>(master)];
    return "master " + std::to_string(master) + " (reference " + format_number(x[0]) + ", " +
           format_number(x[1]) + ", " + format_number(x[2]) + " m)";
}

void Run::fail(const std::string& what) {
    // The failing state goes into the timeseries, so the output shows what went wrong.
    if (last_sample_step_ != state_.step) record_sample();
    throw NumericalFailure("step " + std::to_string(state_.step) +
                           ", t = " + format_number(state_.time) + " s: " + what);
}

} // namespace hmps
