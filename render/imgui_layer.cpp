#include "imgui_layer.hpp"

#include "offscreen_context.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace hmps::render {

namespace {

// Debian's fonts-dejavu-core; ImGui's built-in bitmap font is the fallback.
constexpr const char* text_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// About 40 lines of text per frame height: readable in a video, small on a still; never below
// 10 pixels, where text stops being legible.
float font_pixels_for(int height) {
    return std::clamp(std::round(static_cast<float>(height) / 40.0f), 10.0f, 48.0f);
}

} // namespace

ImguiLayer::ImguiLayer() {
    IMGUI_CHECKVERSION();
    context_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(context_);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr; // no imgui.ini next to the caller's files
    io.LogFilename = nullptr;
    // The device objects now, so that they exist before build_fonts() replaces the font
    // texture (their lazy creation in the first NewFrame() would make a second one and leak it).
    if (!ImGui_ImplOpenGL3_Init("#version 330 core") || !ImGui_ImplOpenGL3_CreateDeviceObjects()) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui::DestroyContext(context_);
        throw RenderError("Dear ImGui's OpenGL 3 backend did not initialise");
    }
}

ImguiLayer::~ImguiLayer() {
    ImGui::SetCurrentContext(context_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(context_);
}

void ImguiLayer::build_fonts(float pixels) {
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    ImFontConfig config;
    config.SizePixels = pixels;
    std::error_code error;
    if (std::filesystem::exists(text_font, error))
        io.Fonts->AddFontFromFileTTF(text_font, pixels, &config);
    else
        io.Fonts->AddFontDefault(&config);
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    if (!ImGui_ImplOpenGL3_CreateFontsTexture())
        throw RenderError("Dear ImGui could not create its font texture");
    font_pixels_ = pixels;
}

void ImguiLayer::apply_style(bool light_background) {
    ImGuiStyle& style = ImGui::GetStyle();
    style = ImGuiStyle(); // ScaleAllSizes() compounds: start from the defaults
    if (light_background)
        ImGui::StyleColorsLight(&style);
    else
        ImGui::StyleColorsDark(&style);
    style.ScaleAllSizes(font_pixels_ / 13.0f); // the defaults suit ImGui's 13-pixel font
    style.WindowRounding = 0.35f * font_pixels_;
    style.WindowBorderSize = 0.0f;
    style.Colors[ImGuiCol_WindowBg].w = 0.85f;
    light_style_ = light_background ? 1 : 0;
}

void ImguiLayer::begin_frame(int width, int height, bool light_background) {
    ImGui::SetCurrentContext(context_);
    // A frame left open by an exception thrown while drawing the last one.
    if (frame_open_) ImGui::EndFrame();
    const float pixels = font_pixels_for(height);
    const bool resized = pixels != font_pixels_;
    if (resized) build_fonts(pixels);
    if (resized || light_style_ != (light_background ? 1 : 0)) apply_style(light_background);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DeltaTime = 1.0f / 30.0f; // ImGui only needs a positive step; nothing here animates
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    frame_open_ = true;
}

void ImguiLayer::discard_frame() {
    ImGui::EndFrame();
    frame_open_ = false;
}

void ImguiLayer::end_frame() {
    ImGui::Render();
    frame_open_ = false;
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

} // namespace hmps::render
