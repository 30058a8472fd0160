// Scene -> engine: the reference geometry, supports, model, initial state, probes and step.
#pragma once

#include "scene.hpp"

#include "engine/state.hpp"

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
    RectangleLattice lattice; // cells and actual steps, after rounding the requested spacing
    double dt_stable = 0.0;   // s
    double dt = 0.0;          // scene.safety * dt_stable
};

// Throws InputError for inconsistencies only the built geometry reveals (a constraint that
// selects no master, settings build_model() rejects).
Setup build_setup(const Scene& scene);

} // namespace hmps
