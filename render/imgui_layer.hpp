// Dear ImGui for the text and panels drawn over a frame: one ImGui context per renderer, text
// sized to the frame height, and no platform backend (the display size and time step are set
// by hand each frame). The OpenGL 3 backend is compiled against OSMesa's GL (see CMakeLists).
#pragma once

struct ImGuiContext;

namespace hmps::render {

class ImguiLayer {
  public:
    ImguiLayer(); // needs the renderer's context to be current
    ~ImguiLayer();
    ImguiLayer(const ImguiLayer&) = delete;
    ImguiLayer& operator=(const ImguiLayer&) = delete;

    // Starts a frame; light_background picks dark text on light panels or the reverse.
    void begin_frame(int width, int height, bool light_background);
    // Draws the frame's widgets into the bound framebuffer.
    void end_frame();
    // Ends the frame without drawing it (a layout pass).
    void discard_frame();

    float text_height() const { return font_pixels_; }

  private:
    void build_fonts(float pixels);
    void apply_style(bool light_background);

    ImGuiContext* context_ = nullptr;
    float font_pixels_ = 0.0f;
    int light_style_ = -1; // 1 light, 0 dark, -1 not set yet
    bool frame_open_ = false;
};

} // namespace hmps::render
