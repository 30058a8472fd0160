// The pointer spring of an interactive grab (design/SERVE.md §4.8): a critically damped
// spring that pulls a point of the surface, held by three masters with barycentric weights,
// toward a target the pointer moves. It is an input of a run, like a load that changes between
// steps, not part of the immutable Model: a run without one never calls into this file and
// keeps its bare step.
#pragma once

#include <array>

namespace hmps {

struct Model;
struct State;

struct PointerSpring {
    std::array<int, 3> masters{};    // the picked triangle's corners
    std::array<double, 3> weights{}; // barycentric weights of the attachment point (sum 1)
    std::array<double, 3> target{};  // m, true (not drawn) coordinates
    double stiffness = 1.0;          // factor on the spring constant k (> 0)
};

// A spring while it is held, with the force it applied at the end of the last step: that
// force is in state.force, so the next step's first half kick uses it and its work is the
// trapezoid's first half.
// The spring pulls toward `pulled_to`, which follows spring.target with the spring's own time
// constant (a step moves it 0.05 of the way): a yank of the pointer, a jump of the target
// between two frames, then loads the sheet over ~20 steps as a hand would, instead of in one
// step. A sudden force would put its leapfrog shadow energy, dt^2 |F|^2 / 8m, into the energy
// balance before the work it does builds up, and set off the energy check of a sheet at rest.
struct HeldPointerSpring {
    PointerSpring spring;
    std::array<double, 3> force{};     // N, on the attachment point
    std::array<double, 3> pulled_to{}; // m, where the spring pulls now
};

// A spring taking hold of the state: it pulls toward the attachment point itself, so no
// force acts until the target moves away from it.
HeldPointerSpring hold_pointer_spring(const State& state, const PointerSpring& spring);

// The spring's constants for a step of length dt: the attached mass m_a = sum w m, k = factor
// m_a (0.05 / dt)^2 (omega dt = 0.05, far inside the leapfrog's stability limit of 2, so the
// stable step does not change), c = 2 sqrt(k m_a) (critically damped: c dt / m_a = 0.1), and
// the largest force: what stretches the membrane around the attachment by about 10 %,
// 0.1 E h / (1 - nu^2) dx, or 20 m_a g when that is more. A yank of the pointer then pulls
// steadily instead of tearing the sheet in one step, and a cloth can still be lifted (20 m_a g
// alone holds under 1 % of the cloth_drape sheet's weight).
struct PointerSpringConstants {
    double mass = 0.0;      // kg, m_a
    double stiffness = 0.0; // N/m, k
    double damping = 0.0;   // N s/m, c
    double max_force = 0.0; // N, the cap on |F|
};
PointerSpringConstants pointer_spring_constants(const Model& model, const PointerSpring& spring,
                                                double dt);

// Throws std::invalid_argument naming what is wrong: masters out of range or repeated,
// weights negative, not finite or not summing to 1 (within 1e-6), a target not finite, a
// stiffness factor not > 0, or every master fixed.
void check_pointer_spring(const Model& model, const PointerSpring& spring);

// The attachment point x_a = sum w x and its velocity v_a = sum w v in the state.
std::array<double, 3> attachment_point(const State& state, const PointerSpring& spring);
std::array<double, 3> attachment_velocity(const State& state, const PointerSpring& spring);

// J: the energy the stretched spring holds, 1/2 min(k |d|, max_force) |d| for the stretch
// d = pulled_to - x_a.
double pointer_spring_energy(const Model& model, const State& state, const HeldPointerSpring& held,
                             double dt);

// Inside a step, at t + dt after the other forces (positions at t + dt, velocities at the half
// step): pulled_to moves 0.05 of the way to the target, then F = k (pulled_to - x_a) - c v_a,
// |F| capped, w F added to the force of each master that
// is not fixed; first adds dt/2 (P_old + P_new) to state.external_work, with P the power
// sum w F . v of the last and the new force on those masters at the half-step velocities (as
// apply_loads does), so the energy balance counts it as the work of an external agent.
void apply_pointer_spring(const Model& model, State& state, HeldPointerSpring& held, double dt);

// Between steps: takes the force the spring applied at the last step end out of state.force
// (a release, or a model change before which the spring lets go), so the next step starts
// without it; held.force is then zero.
void withdraw_pointer_spring(const Model& model, State& state, HeldPointerSpring& held);

} // namespace hmps
