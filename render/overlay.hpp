// The information panel over a frame: scene, simulated time and step, the energy budget,
// steps per second, and live plots of the first probe's vertical displacement and of the
// relative energy error. Drawn through ImGui, inside a frame begun by ImguiLayer.
#pragma once

#include "renderer.hpp"

namespace hmps::render {

// Which panel a frame gets. The full one (the energy table and two plots) is about
// full_panel_lines text heights tall; it is drawn when that takes at most three quarters of
// the frame's height. A smaller frame (a 480x270 GIF, where the text cannot shrink below a
// legible size) gets the compact one: the scene, the time and step and the energy error in
// three short lines in the corner, so the shell beside it keeps most of the frame.
enum class OverlayLayout { full, compact };
constexpr float full_panel_lines = 26.0f;
OverlayLayout overlay_layout(int frame_height, float text_height);

// Returns the panel's right edge (pixels from the frame's left edge; as laid out in the
// previous frame, ImGui's panels size themselves a frame late).
float draw_overlay(const FrameInfo& info, OverlayLayout layout, float text_height,
                   double displacement_scale);

} // namespace hmps::render
