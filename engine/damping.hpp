// Deterministic, physically parameterised damping; both terms off by default, and a model
// without them never calls into this file.
#pragma once

namespace hmps {

struct Model;
struct State;

struct DampingSettings {
    // 1/s: mass-proportional (air-drag-like) damping, dv/dt = -mass v and likewise for the
    // director rates.
    double mass = 0.0;
    // s: Kelvin-Voigt retardation time; viscous resultants strain_rate * C * d(strain)/dt are
    // added to the elastic ones (membrane, shear and bending), so rigid motion is undamped.
    double strain_rate = 0.0;
};

} // namespace hmps
