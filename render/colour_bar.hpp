// The colour bar: the colour map as a vertical gradient at the right edge of the frame, the
// field's name and unit above it and its values at the top, middle and bottom, on a panel that
// keeps the text readable over the shell or the ground. Drawn through ImGui, inside a frame
// begun by ImguiLayer.
#pragma once

#include "engine/fields.hpp"

namespace hmps::render {

struct ColourBar {
    Field field;
    double lo = 0.0, hi = 1.0; // the values at the bottom and the top (equal: a constant field)
};

// Returns the left edge of the bar's panel (pixels from the frame's left edge), so that the
// camera can frame the shell in the part of the frame left of it.
float draw_colour_bar(const ColourBar& bar, int width, int height, float text_height,
                      bool light_background);

} // namespace hmps::render
