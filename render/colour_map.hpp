// The colour map for scalar fields: matplotlib's viridis (perceptually uniform, readable in
// greyscale and by colour-blind viewers), as its 256-entry table in sRGB.
#pragma once

#include "renderer.hpp"

#include <array>

namespace hmps::render {

inline constexpr int colour_map_entries = 256;
const std::array<Color, colour_map_entries>& colour_map_table();

// Linear interpolation in the table; t is clamped to [0, 1].
Color colour_map(double t);

} // namespace hmps::render
