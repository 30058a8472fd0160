#include "solid_run.hpp"

#include "archive.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
#include "number_format.hpp"

#include <algorithm>
#include <cmath>

namespace hmps {

namespace {

// Steps between two looks at the schedule; solid_step() is called once per step anyway.
constexpr int max_chunk = 64;

struct SolidSample {
    double time;
    SolidEnergies e;
    Momenta p;
    double energy_error;
};

// The solid's timeseries columns, in file order; the probes' _ux, _uy, _uz follow.
constexpr Column<SolidSample> solid_columns[] = {
    {"time", "s", [](const SolidSample& s) { return s.time; }},
    {"kinetic", "J", [](const SolidSample& s) { return s.e.kinetic; }},
    {"strain", "J", [](const SolidSample& s) { return s.e.strain; }},
    {"total", "J", [](const SolidSample& s) { return s.e.total(); }},
    {"energy_rel_error", "1", [](const SolidSample& s) { return s.energy_error; }},
    {"linear_x", "kg m/s", [](const SolidSample& s) { return s.p.linear[0]; }},
    {"linear_y", "kg m/s", [](const SolidSample& s) { return s.p.linear[1]; }},
    {"linear_z", "kg m/s", [](const SolidSample& s) { return s.p.linear[2]; }},
    {"angular_x", "kg m^2/s", [](const SolidSample& s) { return s.p.angular[0]; }},
    {"angular_y", "kg m^2/s", [](const SolidSample& s) { return s.p.angular[1]; }},
    {"angular_z", "kg m^2/s", [](const SolidSample& s) { return s.p.angular[2]; }},
};

} // namespace

SolidRun::SolidRun(SolidModel model, SolidState state, std::vector<Probe> probes,
                   const RunSettings& settings)
    : model_(std::move(model)), state_(std::move(state)),
      record_(std::move(probes), settings, column_names(solid_columns), column_units(solid_columns),
              terms(solid_energies(model_, state_))) {
    record_.record_step(state_.time, model_.reference_position, state_.position);
    record_sample();
}

void SolidRun::advance_to_step(long long end_step) {
    advance_run_to_step(*this, record_, end_step, max_chunk);
}

void SolidRun::step_engine(long long count) {
    for (long long k = 0; k < count; ++k) {
        solid_step(model_, state_, record_.settings().dt);
        record_.record_step(state_.time, model_.reference_position, state_.position);
    }
}

void SolidRun::record_sample() {
    const SolidEnergies e = solid_energies(model_, state_);
    const double error = record_.track_energy(terms(e));
    const SolidSample sample{state_.time, e, solid_momenta(model_, state_), error};
    std::vector<double>& row = record_.begin_sample(state_.step);
    append_columns(solid_columns, sample, row);
    for (const Probe& probe : record_.probes())
        for (int a = 0; a < 3; ++a) {
            const std::size_t k = 3 * static_cast<std::size_t>(probe.master) + a;
            row.push_back(state_.position[k] - model_.reference_position[k]);
        }
}

void SolidRun::check() {
    const RunSettings& settings = record_.settings();
    for (int i = 0; i < model_.masters; ++i)
        for (int a = 0; a < 3; ++a) {
            const std::size_t k = 3 * static_cast<std::size_t>(i) + a;
            if (!std::isfinite(state_.position[k]) || !std::isfinite(state_.velocity[k]))
                fail("non-finite state at " + master_text(model_.reference_position, i) +
                     ": the step is unstable; " + settings.lower_safety_remedy());
        }
    const double error = record_.track_energy(terms(solid_energies(model_, state_)));
    if (error > settings.energy_growth) {
        // The fastest master is where a growing instability shows first.
        int fastest = 0;
        double fastest_speed = -1.0;
        for (int i = 0; i < model_.masters; ++i) {
            const double* v = &state_.velocity[3 * static_cast<std::size_t>(i)];
            const double speed = std::hypot(v[0], v[1], v[2]);
            if (speed > fastest_speed) fastest = i, fastest_speed = speed;
        }
        fail("energy drifted by " + format_number(100.0 * error) + " % of the initial " +
             format_number(record_.initial_energy()) +
             " J (limit checks.energy_growth = " + format_number(settings.energy_growth) +
             "), fastest at " + master_text(model_.reference_position, fastest) + "; " +
             settings.lower_safety_remedy());
    }
}

void SolidRun::fail(const std::string& what) {
    // The failing state goes into the timeseries, so the output shows what went wrong.
    if (!record_.sampled_at(state_.step)) record_sample();
    throw NumericalFailure(record_.failure_text(state_.step, state_.time, what));
}

void SolidRun::save(ArchiveWriter& archive) const {
    archive.add("state.time", state_.time);
    archive.add("state.step", state_.step);
    archive.add("solid.position", state_.position);
    archive.add("solid.velocity", state_.velocity);
    archive.add("solid.force", state_.force);
    archive.add("solid.slave_energy", state_.slave_energy);
    archive.add("solid.slave_stress", state_.slave_stress);
    record_.save(archive);
}

void SolidRun::restore(const ArchiveReader& archive) {
    SolidState state = state_;
    state.time = archive.scalar("state.time");
    state.step = archive.integer("state.step");
    for (auto [name, values] :
         {std::pair{"solid.position", &state.position},
          std::pair{"solid.velocity", &state.velocity}, std::pair{"solid.force", &state.force},
          std::pair{"solid.slave_energy", &state.slave_energy},
          std::pair{"solid.slave_stress", &state.slave_stress}}) {
        std::vector<double> saved = archive.f64(name);
        if (saved.size() != values->size())
            throw InputError(archive.origin() + ": " + name + " has " +
                             std::to_string(saved.size()) + " values, this scene's model " +
                             std::to_string(values->size()) +
                             "; allowed: a checkpoint of this scene with these overrides");
        *values = std::move(saved);
    }
    record_.restore(archive);
    state_ = std::move(state);
}

} // namespace hmps
