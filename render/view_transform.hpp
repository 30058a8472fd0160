// The view a frame was drawn with: camera_math.hpp computes it, renderer.hpp reports it
// (DrawnView), so it lives apart from both.
#pragma once

#include <glm/glm.hpp>

namespace hmps::render {

struct ViewTransform {
    glm::dmat4 view{1.0}, projection{1.0};
    glm::dvec3 eye{0.0}, target{0.0};
    bool orthographic = false;
};

// The horizontal band of the frame the view is framed in, as fractions of the frame's width
// from its left edge; the overlay panel and the colour bar cover the rest.
struct FrameBand {
    double left = 0.0, right = 1.0;
};

} // namespace hmps::render
