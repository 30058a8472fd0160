// The known view the input tests pick and steer in: the render tests' flat 10 m plate at 1 m
// spacing (11 x 11 masters, 200 triangles) seen by a camera through render/camera_math.hpp.
#pragma once

#include "render/camera_math.hpp"
#include "render/drawn_view.hpp"
#include "test_render_support.hpp"

namespace hmps::test {

// The DrawnView a renderer would record for this camera on this frame.
inline render::DrawnView known_view(const Model& model, const State& state,
                                    const render::Camera& camera, int width, int height,
                                    render::FrameBand band = {}, double displacement_scale = 1) {
    render::DrawnView view;
    view.transform = render::view_transform(camera, render::framing_bounds(model, state),
                                            static_cast<double>(width) / height, band);
    view.band = band;
    view.displacement_scale = displacement_scale;
    view.width = width;
    view.height = height;
    return view;
}

inline glm::dvec3 master_position(const std::vector<double>& xyz, int master) {
    return {xyz[3 * master], xyz[3 * master + 1], xyz[3 * master + 2]};
}

} // namespace hmps::test
