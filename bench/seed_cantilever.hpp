// The seed's cantilever plate (docs/formulation.md §8) as the benchmark programs build it: 10 m x
// 10 m, h = 2 m, E = 1e6 Pa, nu = 0.4, rho = 1000 kg/m^3, the small-rotation model, clamped
// along x = 0. Only engine API that every engine version has, so bench/feature_cost can build
// bench/engine_step.cpp against an old engine too.
#pragma once

#include "engine/geometry.hpp"
#include "engine/model.hpp"

namespace hmps::bench {

constexpr double seed_length = 10.0, seed_width = 10.0, seed_thickness = 2.0; // m
constexpr double seed_tip_velocity = 0.01;                                    // m/s, V0

inline Model seed_cantilever(double spacing) {
    const ShellGeometry geometry = make_rectangle({seed_length, seed_width, spacing});
    ModelSettings settings;
    settings.thickness = seed_thickness;
    settings.material = {1.0e6, 0.4, 1000.0};
    settings.rotations = Rotations::small;
    settings.support.assign(geometry.masters(), Support::free);
    for (int i : select_edge(geometry, Edge::x_min))
        settings.support[i] = Support::clamp;
    return build_model(geometry, settings);
}

} // namespace hmps::bench
