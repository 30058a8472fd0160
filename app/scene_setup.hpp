// Scene -> engine: the reference geometry, supports, loads, model, initial state, probes and
// step.
#pragma once

#include "scene.hpp"

#include "engine/solid_step.hpp"
#include "engine/state.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hmps {

// A probe follows the master nearest to its requested reference point.
struct Probe {
    std::string name;
    int master = -1;
    double reference[3] = {0, 0, 0}; // the master's reference position (m)
};

struct Setup {
    Model model;
    State state; // the initial condition applied, forces computed
    std::vector<Probe> probes;
    // Rectangles: cells and actual steps, after rounding the requested spacing; all zero for
    // other geometries.
    RectangleLattice lattice;
    double dt_elastic = 0.0; // s: the elastic part of dt_stable (elastic_time_step)
    double dt_stable = 0.0;  // s
    double dt = 0.0;         // scene.safety * dt_stable
};

// The reference surface of the scene's shell, placed (translate, rotate). Throws InputError for
// a mesh file that cannot be read or is malformed.
ShellGeometry build_geometry(const Scene& scene);

// Throws InputError for inconsistencies only the built geometry reveals (a selection that
// selects no master, settings build_model() rejects), and for a [solid] scene.
Setup build_setup(const Scene& scene);

// A [solid] scene's block, its initial state and probes, and its step.
struct SolidSetup {
    SolidModel model;
    SolidState state; // the initial condition applied, forces computed
    std::vector<Probe> probes;
    double dt_stable = 0.0; // s
    double dt = 0.0;        // scene.safety * dt_stable
};

// Throws InputError for a scene without [solid], or settings build_solid_model() rejects.
SolidSetup build_solid_setup(const Scene& scene);

// Why rotary inertia scaling is on or off: "auto: h < spacing" or "set in the scene".
std::string rotary_inertia_reason(const Scene& scene, const Model& model);

} // namespace hmps
