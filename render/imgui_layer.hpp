// Dear ImGui for the text and panels drawn over a frame: one ImGui context per renderer, text
// sized to the frame height, and no platform backend (the display size and time step are set
// by hand each frame). The OpenGL 3 backend is compiled against OSMesa's GL (see CMakeLists).
#pragma once

#include "renderer.hpp"

#include <functional>
#include <vector>

struct ImGuiContext;
struct ImGuiWindow;
struct ImDrawList;

namespace hmps::render {

class ImguiLayer {
  public:
    ImguiLayer(); // needs the renderer's context to be current
    ~ImguiLayer();
    ImguiLayer(const ImguiLayer&) = delete;
    ImguiLayer& operator=(const ImguiLayer&) = delete;

    // Starts a frame; light_background picks dark text on light panels or the reverse.
    void begin_frame(int width, int height, bool light_background);
    // An interactive frame: ImGui's clock advances by delta_time (s), and feed_input (when set)
    // fills ImGui's input with the context current, before NewFrame.
    void begin_frame(int width, int height, bool light_background, float delta_time,
                     const std::function<void()>& feed_input);
    // Draws the frame's widgets into the bound framebuffer.
    void end_frame();
    // Ends the frame without drawing it (a layout pass).
    void discard_frame();

    // Brackets the windows of the controls: those begun in between (with their child windows,
    // popups and tooltips) are drawn by end_frame_in_two_passes' second pass.
    void begin_controls();
    void end_controls();
    // Draws every window but the controls, calls between(), then draws the controls on top.
    void end_frame_in_two_passes(const std::function<void()>& between);
    // The rectangles of this frame's windows that take input (active, shown, not NoInputs).
    void input_windows(std::vector<WindowRect>& rectangles) const;

    float text_height() const { return font_pixels_; }

  private:
    void build_fonts(float pixels);
    void apply_style(bool light_background);

    ImGuiContext* context_ = nullptr;
    float font_pixels_ = 0.0f;
    int light_style_ = -1; // 1 light, 0 dark, -1 not set yet
    bool frame_open_ = false;
    // Reused from frame to frame.
    std::vector<ImGuiWindow*> windows_before_controls_, controls_windows_;
    std::vector<ImDrawList*> draw_lists_;
};

} // namespace hmps::render
