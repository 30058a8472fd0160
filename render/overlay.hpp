// The information panel over a frame: scene, simulated time and step, the energy budget,
// steps per second, and live plots of the first probe's vertical displacement and of the
// relative energy error. Drawn through ImGui, inside a frame begun by ImguiLayer.
#pragma once

#include "renderer.hpp"

namespace hmps::render {

// Returns the panel's right edge (pixels from the frame's left edge; as laid out in the
// previous frame, ImGui's panels size themselves a frame late).
float draw_overlay(const FrameInfo& info, float text_height, double displacement_scale);

} // namespace hmps::render
