#include "pointer_spring.hpp"

#include "model.hpp"
#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hmps {

namespace {

constexpr double omega_dt = 0.05;       // the spring's omega dt (design/SERVE.md §4.8)
constexpr double gravity = 9.81;        // m/s^2, for the mass-based cap
constexpr double max_acceleration = 20; // in g: the cap's floor, 20 m_a g
constexpr double max_stretch = 0.1;     // membrane strain around the attachment at the cap

bool free_master(const Model& model, int i) {
    return model.inverse_mass[i] != 0.0;
}

// sum over the spring's free masters of (w F) . v, v the state's velocities.
double spring_power(const Model& model, const State& state, const PointerSpring& spring,
                    const std::array<double, 3>& force) {
    double power = 0.0;
    for (int m = 0; m < 3; ++m) {
        const int i = spring.masters[m];
        if (!free_master(model, i)) continue;
        const double* v = &state.velocity[3 * i];
        power += spring.weights[m] * (force[0] * v[0] + force[1] * v[1] + force[2] * v[2]);
    }
    return power;
}

// Adds sign w F to the force of the spring's free masters.
void add_spring_force(const Model& model, State& state, const PointerSpring& spring,
                      const std::array<double, 3>& force, double sign) {
    for (int m = 0; m < 3; ++m) {
        const int i = spring.masters[m];
        if (!free_master(model, i)) continue;
        for (int c = 0; c < 3; ++c)
            state.force[3 * i + c] += sign * spring.weights[m] * force[c];
    }
}

std::array<double, 3> weighted(const std::vector<double>& values, const PointerSpring& spring) {
    std::array<double, 3> sum{};
    for (int m = 0; m < 3; ++m)
        for (int c = 0; c < 3; ++c)
            sum[c] += spring.weights[m] * values[3 * spring.masters[m] + c];
    return sum;
}

} // namespace

PointerSpringConstants pointer_spring_constants(const Model& model, const PointerSpring& spring,
                                                double dt) {
    PointerSpringConstants constants;
    for (int m = 0; m < 3; ++m)
        constants.mass += spring.weights[m] * model.mass[spring.masters[m]];
    const double omega = omega_dt / dt;
    constants.stiffness = spring.stiffness * constants.mass * omega * omega;
    constants.damping = 2.0 * std::sqrt(constants.stiffness * constants.mass);
    constants.max_force = std::max(max_acceleration * gravity * constants.mass,
                                   max_stretch * model.membrane_stiffness * model.spacing);
    return constants;
}

void check_pointer_spring(const Model& model, const PointerSpring& spring) {
    double sum = 0.0;
    bool any_free = false;
    for (int m = 0; m < 3; ++m) {
        const int i = spring.masters[m];
        if (i < 0 || i >= model.masters)
            throw std::invalid_argument("pointer spring: master " + std::to_string(i) +
                                        " out of range 0.." + std::to_string(model.masters - 1));
        for (int other = 0; other < m; ++other)
            if (spring.masters[other] == i)
                throw std::invalid_argument("pointer spring: master " + std::to_string(i) +
                                            " given twice");
        const double w = spring.weights[m];
        if (!std::isfinite(w) || w < 0.0)
            throw std::invalid_argument("pointer spring: weights must be finite and >= 0");
        sum += w;
        any_free = any_free || free_master(model, i);
    }
    if (std::abs(sum - 1.0) > 1e-6)
        throw std::invalid_argument("pointer spring: weights sum to " + std::to_string(sum) +
                                    ", not 1");
    for (double x : spring.target)
        if (!std::isfinite(x)) throw std::invalid_argument("pointer spring: target not finite");
    if (!(spring.stiffness > 0.0) || !std::isfinite(spring.stiffness))
        throw std::invalid_argument("pointer spring: stiffness factor must be > 0");
    if (!any_free) throw std::invalid_argument("pointer spring: every master is fixed");
}

std::array<double, 3> attachment_point(const State& state, const PointerSpring& spring) {
    return weighted(state.position, spring);
}

std::array<double, 3> attachment_velocity(const State& state, const PointerSpring& spring) {
    return weighted(state.velocity, spring);
}

HeldPointerSpring hold_pointer_spring(const State& state, const PointerSpring& spring) {
    return {spring, {}, attachment_point(state, spring)};
}

double pointer_spring_energy(const Model& model, const State& state, const HeldPointerSpring& held,
                             double dt) {
    const PointerSpringConstants constants = pointer_spring_constants(model, held.spring, dt);
    const std::array<double, 3> x = attachment_point(state, held.spring);
    const double stretch =
        std::hypot(held.pulled_to[0] - x[0], held.pulled_to[1] - x[1], held.pulled_to[2] - x[2]);
    return 0.5 * std::min(constants.stiffness * stretch, constants.max_force) * stretch;
}

void apply_pointer_spring(const Model& model, State& state, HeldPointerSpring& held, double dt) {
    const PointerSpring& spring = held.spring;
    const PointerSpringConstants constants = pointer_spring_constants(model, spring, dt);
    const std::array<double, 3> x = attachment_point(state, spring);
    const std::array<double, 3> v = attachment_velocity(state, spring);
    std::array<double, 3> force;
    for (int c = 0; c < 3; ++c) {
        held.pulled_to[c] += omega_dt * (spring.target[c] - held.pulled_to[c]);
        force[c] = constants.stiffness * (held.pulled_to[c] - x[c]) - constants.damping * v[c];
    }
    const double magnitude = std::hypot(force[0], force[1], force[2]);
    if (magnitude > constants.max_force)
        for (double& f : force)
            f *= constants.max_force / magnitude;
    state.external_work += 0.5 * dt *
                           (spring_power(model, state, spring, held.force) +
                            spring_power(model, state, spring, force));
    add_spring_force(model, state, spring, force, 1.0);
    held.force = force;
}

void withdraw_pointer_spring(const Model& model, State& state, HeldPointerSpring& held) {
    add_spring_force(model, state, held.spring, held.force, -1.0);
    held.force = {};
}

} // namespace hmps
