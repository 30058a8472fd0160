#include "validate.hpp"

#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace hmps {

namespace {

// Directors are renormalised every step; this bounds the round-off a long run may collect.
constexpr double unit_tolerance = 1e-9;

// Collects the first problem; later checks are skipped once one is found.
class Checker {
  public:
    bool ok() const { return problem_.empty(); }
    const std::string& problem() const { return problem_; }

    void fail(const std::string& what) {
        if (ok()) problem_ = what;
    }

    template <class T>
    void size(const std::vector<T>& values, const char* name, std::size_t per, long long count,
              const char* unit) {
        if (!ok()) return;
        const std::size_t expected = per * static_cast<std::size_t>(std::max(0LL, count));
        if (values.size() != expected)
            fail(std::string(name) + " has " + std::to_string(values.size()) +
                 " values; expected " + std::to_string(expected) + " (" + std::to_string(per) +
                 " per " + unit + ")");
    }

    void finite(const std::vector<double>& values, const char* name) {
        if (!ok()) return;
        for (std::size_t i = 0; i < values.size(); ++i)
            if (!std::isfinite(values[i])) {
                fail(std::string(name) + "[" + std::to_string(i) + "] is " +
                     std::to_string(values[i]) + "; expected a finite value");
                return;
            }
    }

    void finite(double value, const char* name) {
        if (ok() && !std::isfinite(value))
            fail(std::string(name) + " is " + std::to_string(value) + "; expected a finite value");
    }

    // Every index in [0, limit).
    void indices(const std::vector<int>& values, const char* name, long long limit,
                 const char* target) {
        if (!ok()) return;
        for (std::size_t i = 0; i < values.size(); ++i)
            if (values[i] < 0 || values[i] >= limit) {
                fail(std::string(name) + "[" + std::to_string(i) +
                     "] = " + std::to_string(values[i]) + " is out of range; expected a " + target +
                     " index in [0, " + std::to_string(limit) + ")");
                return;
            }
    }

    // CSR offsets: count + 1 of them, from 0, never falling, ending at the entries' count.
    void offsets(const std::vector<int>& values, const char* name, long long count,
                 const char* unit, std::size_t entries) {
        size(values, name, 1, count + 1, (std::string(unit) + " plus one").c_str());
        if (!ok()) return;
        if (values.front() != 0) fail(std::string(name) + "[0] is not 0");
        for (std::size_t i = 1; ok() && i < values.size(); ++i)
            if (values[i] < values[i - 1])
                fail(std::string(name) + " falls at " + std::to_string(i) + " (" +
                     std::to_string(values[i - 1]) + " then " + std::to_string(values[i]) + ")");
        if (ok() && static_cast<std::size_t>(values.back()) != entries)
            fail(std::string(name) + " ends at " + std::to_string(values.back()) +
                 "; expected the " + std::to_string(entries) + " entries it indexes");
    }

    // Unit 3-vectors, count of them.
    void unit_vectors(const std::vector<double>& values, const char* name) {
        if (!ok()) return;
        for (std::size_t i = 0; i + 2 < values.size(); i += 3) {
            const double length = std::hypot(values[i], values[i + 1], values[i + 2]);
            if (!(std::abs(length - 1.0) <= unit_tolerance)) {
                fail(std::string(name) + " of master " + std::to_string(i / 3) + " has length " +
                     std::to_string(length) + "; expected a unit vector");
                return;
            }
        }
    }

  private:
    std::string problem_;
};

void check_model(const Model& m, Checker& c) {
    if (m.masters < 0 || m.slaves < 0)
        c.fail("model counts are negative (" + std::to_string(m.masters) + " masters, " +
               std::to_string(m.slaves) + " slaves)");
    const long long masters = m.masters, slaves = m.slaves;
    for (const auto& [values, name] : {std::pair{&m.reference_position, "model.reference_position"},
                                       {&m.reference_director, "model.reference_director"},
                                       {&m.tangent1, "model.tangent1"},
                                       {&m.tangent2, "model.tangent2"}}) {
        c.size(*values, name, 3, masters, "master");
        c.finite(*values, name);
    }
    for (const auto& [values, name] :
         {std::pair{&m.mass, "model.mass"},
          {&m.rotary_inertia, "model.rotary_inertia"},
          {&m.inverse_mass, "model.inverse_mass"},
          {&m.inverse_rotary_inertia, "model.inverse_rotary_inertia"}}) {
        c.size(*values, name, 1, masters, "master");
        c.finite(*values, name);
    }
    c.size(m.support, "model.support", 1, masters, "master");
    c.unit_vectors(m.reference_director, "model.reference_director");

    const std::size_t entries = m.stencil_master.size();
    c.offsets(m.stencil_offset, "model.stencil_offset", slaves, "slave", entries);
    c.indices(m.stencil_master, "model.stencil_master", masters, "master");
    c.size(m.stencil_weight, "model.stencil_weight", 2, static_cast<long long>(entries),
           "stencil entry");
    c.finite(m.stencil_weight, "model.stencil_weight");
    for (const auto& [values, name, per] :
         {std::tuple{&m.slave_area, "model.slave_area", 1},
          {&m.gradient_shift, "model.gradient_shift", 6},
          {&m.metric0, "model.metric0", 3},
          {&m.shear0, "model.shear0", 2},
          {&m.shear_weight, "model.shear_weight", 1},
          {&m.bond_inverse_length, "model.bond_inverse_length", 1},
          {&m.bond_shift, "model.bond_shift", 3},
          {&m.curvature0, "model.curvature0", 3},
          {&m.slave_tangent, "model.slave_tangent", 6}}) {
        c.size(*values, name, static_cast<std::size_t>(per), slaves, "slave");
        c.finite(*values, name);
    }
    const long long chords = static_cast<long long>(m.chord_coefficient.size());
    c.offsets(m.chord_offset, "model.chord_offset", slaves, "slave", m.chord_coefficient.size());
    c.size(m.chord_entry, "model.chord_entry", 2, chords, "chord");
    c.indices(m.chord_entry, "model.chord_entry", static_cast<long long>(entries), "stencil entry");
    for (const auto& [values, name, per] :
         {std::tuple{&m.chord_coefficient, "model.chord_coefficient", 1},
          {&m.chord_reference, "model.chord_reference", 1},
          {&m.chord_curvature_reference, "model.chord_curvature_reference", 1},
          {&m.chord_shift, "model.chord_shift", 3}}) {
        c.size(*values, name, static_cast<std::size_t>(per), chords, "chord");
        c.finite(*values, name);
    }
    c.size(m.chord_tie, "model.chord_tie", 2, slaves, "slave");
    c.finite(m.chord_tie, "model.chord_tie");
    const long long pairs = static_cast<long long>(m.chord_pair_master.size());
    c.offsets(m.chord_pair_offset, "model.chord_pair_offset", masters, "master",
              m.chord_pair_master.size());
    c.indices(m.chord_pair_master, "model.chord_pair_master", masters, "master");
    c.size(m.chord_pair_shift, "model.chord_pair_shift", 3, pairs, "chord pair");
    c.finite(m.chord_pair_shift, "model.chord_pair_shift");
    c.offsets(m.chord_term_offset, "model.chord_term_offset", pairs, "chord pair",
              2 * m.chord_coefficient.size());
    c.indices(m.chord_term_slave, "model.chord_term_slave", slaves, "slave");
    c.size(m.chord_term_coefficient, "model.chord_term_coefficient", 1, 2 * chords, "chord side");
    c.finite(m.chord_term_coefficient, "model.chord_term_coefficient");
    if (m.director_hourglass) {
        c.size(m.stencil_position, "model.stencil_position", 2, static_cast<long long>(entries),
               "stencil entry");
        c.size(m.hourglass_shear0, "model.hourglass_shear0", 2, static_cast<long long>(entries),
               "stencil entry");
        c.size(m.hourglass_weight, "model.hourglass_weight", 2, static_cast<long long>(entries),
               "stencil entry");
        c.finite(m.stencil_position, "model.stencil_position");
        c.finite(m.hourglass_weight, "model.hourglass_weight");
        c.finite(m.hourglass_shear0, "model.hourglass_shear0");
    }

    const std::size_t gathered = m.gather_entry.size();
    c.offsets(m.gather_offset, "model.gather_offset", masters, "master", gathered);
    c.indices(m.gather_entry, "model.gather_entry", static_cast<long long>(entries),
              "stencil entry");
    c.size(m.entry_slave, "model.entry_slave", 1, static_cast<long long>(entries), "stencil entry");
    c.indices(m.entry_slave, "model.entry_slave", slaves, "slave");
    c.size(m.gather_slave, "model.gather_slave", 1, static_cast<long long>(gathered),
           "gather entry");
    c.indices(m.gather_slave, "model.gather_slave", slaves, "slave");
    c.size(m.gather_weight, "model.gather_weight", 2, static_cast<long long>(gathered),
           "gather entry");
    c.finite(m.gather_weight, "model.gather_weight");
    c.size(m.entry_shear, "model.entry_shear", 2, static_cast<long long>(entries), "stencil entry");
    c.finite(m.entry_shear, "model.entry_shear");
    c.size(m.gather_shear, "model.gather_shear", 2, static_cast<long long>(gathered),
           "gather entry");
    c.finite(m.gather_shear, "model.gather_shear");
    c.indices(m.interior_slaves, "model.interior_slaves", slaves, "slave");
    c.indices(m.other_slaves, "model.other_slaves", slaves, "slave");
    if (c.ok() && m.interior_slaves.size() + m.other_slaves.size() != m.stencil_offset.size() - 1)
        c.fail("model.interior_slaves and model.other_slaves list " +
               std::to_string(m.interior_slaves.size() + m.other_slaves.size()) +
               " slaves; expected all " + std::to_string(slaves));
    if (c.ok() && m.surface_triangles.size() % 3 != 0)
        c.fail("model.surface_triangles has " + std::to_string(m.surface_triangles.size()) +
               " values; expected 3 per triangle");
    c.indices(m.surface_triangles, "model.surface_triangles", masters, "master");

    for (const Load& load : m.loads) {
        c.indices(load.masters, "a load's masters", masters, "master");
        if (c.ok() && !load.masters.empty() && load.weights.size() != load.masters.size())
            c.fail("a load lists " + std::to_string(load.masters.size()) + " masters and " +
                   std::to_string(load.weights.size()) + " weights; expected one weight each");
        c.finite(load.weights, "a load's weights");
    }
    for (const Projection& projection : m.projections)
        if (c.ok() && (projection.master < 0 || projection.master >= masters))
            c.fail("a partial support's master " + std::to_string(projection.master) +
                   " is out of range; expected a master index in [0, " + std::to_string(masters) +
                   ")");
    for (const PrescribedMotionSpec& motion : m.prescribed)
        c.indices(motion.masters, "a prescribed motion's masters", masters, "master");
    if (!m.contact.obstacles.empty()) {
        c.size(m.contact.master_stiffness, "model.contact.master_stiffness", 1, masters, "master");
        c.finite(m.contact.master_stiffness, "model.contact.master_stiffness");
    }
    if (m.contact.self.enabled) {
        c.size(m.contact.self.area, "model.contact.self.area", 1, masters, "master");
        c.offsets(m.contact.self.exclusion_offset, "model.contact.self.exclusion_offset", masters,
                  "master", m.contact.self.exclusion_master.size());
        c.indices(m.contact.self.exclusion_master, "model.contact.self.exclusion_master", masters,
                  "master");
    }
}

void check_state(const Model& m, const State& s, Checker& c) {
    const long long masters = m.masters, slaves = m.slaves;
    c.finite(s.time, "state.time");
    for (const auto& [values, name] : {std::pair{&s.position, "state.position"},
                                       {&s.velocity, "state.velocity"},
                                       {&s.director, "state.director"},
                                       {&s.force, "state.force"},
                                       {&s.director_force, "state.director_force"}}) {
        c.size(*values, name, 3, masters, "master");
        c.finite(*values, name);
    }
    if (m.rotations == Rotations::finite) {
        c.size(s.angular_velocity, "state.angular_velocity", 3, masters, "master");
        c.finite(s.angular_velocity, "state.angular_velocity");
        c.unit_vectors(s.director, "state.director");
    } else {
        c.size(s.theta, "state.theta", 2, masters, "master");
        c.size(s.theta_rate, "state.theta_rate", 2, masters, "master");
        c.finite(s.theta, "state.theta");
        c.finite(s.theta_rate, "state.theta_rate");
    }
    c.size(s.slave_energy, "state.slave_energy", 3, slaves, "slave");
    c.size(s.slave_work, "state.slave_work", kernel::slave_work_size, slaves, "slave");
    c.finite(s.slave_energy, "state.slave_energy");
    c.finite(s.slave_work, "state.slave_work");
    c.finite(s.external_work, "state.external_work");
    c.finite(s.dissipated, "state.dissipated");
    if (m.contact.active()) {
        c.size(s.contact_energy, "state.contact_energy", 1, masters, "master");
        c.finite(s.contact_energy, "state.contact_energy");
    }
}

} // namespace

std::string validate_model(const Model& model) {
    Checker checker;
    check_model(model, checker);
    return checker.problem();
}

std::string validate(const Model& model, const State& state) {
    Checker checker;
    check_model(model, checker);
    check_state(model, state, checker);
    return checker.problem();
}

} // namespace hmps
