// What a drawn frame showed, kept so that input on that frame (picking, camera gestures, the
// owner of a press) uses exactly the view the user saw. Renderer::last_view() fills it.
#pragma once

#include "view_transform.hpp"

#include <vector>

namespace hmps::render {

// A rectangle in frame pixels: x right from the left edge, y down from the top row.
struct WindowRect {
    float x0, y0, x1, y1;
};

struct DrawnView {
    ViewTransform transform;
    FrameBand band;
    double displacement_scale = 1;
    int width = 0, height = 0;
    std::vector<WindowRect> input_windows; // ImGui windows that take input (not NoInputs)
};

} // namespace hmps::render
