#include "imgui_layer.hpp"

#include "offscreen_context.hpp"

#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>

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
    // ImGui only needs a positive step; nothing in a non-interactive frame animates.
    begin_frame(width, height, light_background, 1.0f / 30.0f, {});
}

void ImguiLayer::begin_frame(int width, int height, bool light_background, float delta_time,
                             const std::function<void()>& feed_input) {
    ImGui::SetCurrentContext(context_);
    // A frame left open by an exception thrown while drawing the last one.
    if (frame_open_) ImGui::EndFrame();
    const float pixels = font_pixels_for(height);
    const bool resized = pixels != font_pixels_;
    if (resized) build_fonts(pixels);
    if (resized || light_style_ != (light_background ? 1 : 0)) apply_style(light_background);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DeltaTime = delta_time;
    if (feed_input) feed_input();
    controls_windows_.clear();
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

namespace {

bool begun_this_frame(const ImGuiWindow* window) {
    return window->LastFrameActive == ImGui::GetFrameCount();
}

template <class Keep>
ImDrawData part_of(const ImDrawData& all, std::vector<ImDrawList*>& lists, Keep keep) {
    lists.clear();
    ImDrawData part = all;
    part.TotalVtxCount = part.TotalIdxCount = 0;
    for (int i = 0; i < all.CmdListsCount; ++i)
        if (keep(all.CmdLists[i])) {
            lists.push_back(all.CmdLists[i]);
            part.TotalVtxCount += all.CmdLists[i]->VtxBuffer.Size;
            part.TotalIdxCount += all.CmdLists[i]->IdxBuffer.Size;
        }
    part.CmdLists = lists.data();
    part.CmdListsCount = static_cast<int>(lists.size());
    return part;
}

} // namespace

void ImguiLayer::begin_controls() {
    windows_before_controls_.clear();
    for (ImGuiWindow* window : context_->Windows)
        if (begun_this_frame(window)) windows_before_controls_.push_back(window);
}

void ImguiLayer::end_controls() {
    const auto& before = windows_before_controls_;
    for (ImGuiWindow* window : context_->Windows)
        if (begun_this_frame(window) &&
            std::find(before.begin(), before.end(), window) == before.end())
            controls_windows_.push_back(window);
}

void ImguiLayer::end_frame_in_two_passes(const std::function<void()>& between) {
    ImGui::Render();
    frame_open_ = false;
    const ImDrawData& all = *ImGui::GetDrawData();
    const auto of_controls = [&](const ImDrawList* list) {
        return std::any_of(controls_windows_.begin(), controls_windows_.end(),
                           [&](const ImGuiWindow* window) { return window->DrawList == list; });
    };
    ImDrawData rest =
        part_of(all, draw_lists_, [&](const ImDrawList* list) { return !of_controls(list); });
    ImGui_ImplOpenGL3_RenderDrawData(&rest);
    if (between) between();
    ImDrawData controls = part_of(all, draw_lists_, of_controls);
    ImGui_ImplOpenGL3_RenderDrawData(&controls);
}

void ImguiLayer::input_windows(std::vector<WindowRect>& rectangles) const {
    rectangles.clear();
    for (const ImGuiWindow* window : context_->Windows) {
        // Active: ImGui's unused fallback "Debug" window is begun every frame, then deactivated.
        if (!window->Active || window->Hidden || (window->Flags & ImGuiWindowFlags_NoInputs) ||
            (window->Flags & ImGuiWindowFlags_ChildWindow))
            continue;
        rectangles.push_back({window->Pos.x, window->Pos.y, window->Pos.x + window->Size.x,
                              window->Pos.y + window->Size.y});
    }
}

} // namespace hmps::render
