// A real Dear ImGui context without a platform or renderer backend: the font atlas is built
// in memory, frames are begun and rendered into draw lists nobody draws. Input reaches it
// through render::ImguiInput, as in `hmps serve`.
#pragma once

#include "render/imgui_input.hpp"
#include "render/input_event.hpp"

#include <imgui.h>

#include <functional>

namespace hmps::test {

class HeadlessImgui {
  public:
    explicit HeadlessImgui(int width = 640, int height = 360) {
        context_ = ImGui::CreateContext();
        ImGui::SetCurrentContext(context_);
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.LogFilename = nullptr;
        io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
        unsigned char* pixels = nullptr;
        int atlas_width = 0, atlas_height = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &atlas_width, &atlas_height);
    }
    ~HeadlessImgui() { ImGui::DestroyContext(context_); }
    HeadlessImgui(const HeadlessImgui&) = delete;
    HeadlessImgui& operator=(const HeadlessImgui&) = delete;

    // One frame: the queued input fed (at most one transition per button or key), then the
    // widgets, then Render.
    void frame(const std::function<void()>& widgets, float delta_time = 1.0f / 60.0f) {
        ImGui::SetCurrentContext(context_);
        ImGuiIO& io = ImGui::GetIO();
        io.DeltaTime = delta_time;
        input.feed(io);
        ImGui::NewFrame();
        widgets();
        ImGui::Render();
        ++frames;
    }
    // Frames until the input queue is empty, then one more; returns how many were drawn.
    int frames_until_idle(const std::function<void()>& widgets) {
        int drawn = 0;
        do {
            frame(widgets);
            ++drawn;
        } while (input.pending() && drawn < 1000);
        frame(widgets);
        return drawn + 1;
    }

    static render::InputEvent move(double x, double y, int modifiers = 0) {
        render::InputEvent e;
        e.kind = render::InputEvent::Kind::move;
        e.x = x, e.y = y, e.modifiers = modifiers;
        return e;
    }
    static render::InputEvent button(bool down, double x, double y, int button = 0,
                                     int modifiers = 0) {
        render::InputEvent e = move(x, y, modifiers);
        e.kind = down ? render::InputEvent::Kind::down : render::InputEvent::Kind::up;
        e.button = button;
        return e;
    }
    static render::InputEvent key(render::Key key, bool down, int modifiers = 0) {
        render::InputEvent e;
        e.kind = render::InputEvent::Kind::key;
        e.key = key, e.key_down = down, e.modifiers = modifiers;
        return e;
    }
    static render::InputEvent character(unsigned codepoint) {
        render::InputEvent e;
        e.kind = render::InputEvent::Kind::character;
        e.codepoint = codepoint;
        return e;
    }
    // A click: move there, press, release.
    void click(double x, double y, int modifiers = 0) {
        input.push(move(x, y, modifiers));
        input.push(button(true, x, y, 0, modifiers));
        input.push(button(false, x, y, 0, modifiers));
    }
    void type(const char* text) {
        for (const char* c = text; *c; ++c)
            input.push(character(static_cast<unsigned char>(*c)));
    }

    render::ImguiInput input;
    int frames = 0;

  private:
    ImGuiContext* context_ = nullptr;
};

} // namespace hmps::test
