#include "imgui_input.hpp"

#include <imgui.h>

#include <array>

namespace hmps::render {

namespace {

// ImGui's key for each Key, in the Key enum's order.
#if IMGUI_VERSION_NUM >= 18700
constexpr ImGuiKey keypad_enter = ImGuiKey_KeypadEnter;
#else
constexpr ImGuiKey keypad_enter = ImGuiKey_KeyPadEnter;
#endif
constexpr std::array<ImGuiKey, static_cast<int>(Key::count)> imgui_keys{
    ImGuiKey_Tab,    ImGuiKey_LeftArrow, ImGuiKey_RightArrow, ImGuiKey_UpArrow, ImGuiKey_DownArrow,
    ImGuiKey_PageUp, ImGuiKey_PageDown,  ImGuiKey_Home,       ImGuiKey_End,     ImGuiKey_Insert,
    ImGuiKey_Delete, ImGuiKey_Backspace, ImGuiKey_Space,      ImGuiKey_Enter,   ImGuiKey_Escape,
    keypad_enter,    ImGuiKey_A,         ImGuiKey_C,          ImGuiKey_V,       ImGuiKey_X,
    ImGuiKey_Y,      ImGuiKey_Z};

// A browser's mouse wheel notch is 3 lines (DOM deltaY); ImGui's is 1 unit.
constexpr double lines_per_notch = 3.0;

bool valid_button(int button) {
    return button >= 0 && button < ImGuiMouseButton_COUNT;
}

bool valid_key(Key key) {
    return static_cast<int>(key) >= 0 && key < Key::count;
}

} // namespace

void ImguiInput::push(const InputEvent& event) {
    queue_.push_back(event);
}

#if IMGUI_VERSION_NUM >= 18700

// ImGui queues the events and trickles them itself (io.ConfigInputTrickleEventQueue).
void ImguiInput::feed(ImGuiIO& io) {
    for (const InputEvent& e : queue_) {
        if (e.kind != InputEvent::Kind::character) {
#if IMGUI_VERSION_NUM >= 18900
            constexpr ImGuiKey mod_shift = ImGuiMod_Shift, mod_ctrl = ImGuiMod_Ctrl,
                               mod_alt = ImGuiMod_Alt, mod_super = ImGuiMod_Super;
#else
            constexpr ImGuiKey mod_shift = ImGuiKey_ModShift, mod_ctrl = ImGuiKey_ModCtrl,
                               mod_alt = ImGuiKey_ModAlt, mod_super = ImGuiKey_ModSuper;
#endif
            io.AddKeyEvent(mod_shift, (e.modifiers & shift) != 0);
            io.AddKeyEvent(mod_ctrl, (e.modifiers & ctrl) != 0);
            io.AddKeyEvent(mod_alt, (e.modifiers & alt) != 0);
            io.AddKeyEvent(mod_super, (e.modifiers & meta) != 0);
        }
        switch (e.kind) {
        case InputEvent::Kind::move:
            io.AddMousePosEvent(static_cast<float>(e.x), static_cast<float>(e.y));
            break;
        case InputEvent::Kind::down:
        case InputEvent::Kind::up:
            if (!valid_button(e.button)) break;
            io.AddMousePosEvent(static_cast<float>(e.x), static_cast<float>(e.y));
            io.AddMouseButtonEvent(e.button, e.kind == InputEvent::Kind::down);
            break;
        case InputEvent::Kind::wheel:
            io.AddMousePosEvent(static_cast<float>(e.x), static_cast<float>(e.y));
            io.AddMouseWheelEvent(0.0f, static_cast<float>(-e.wheel / lines_per_notch));
            break;
        case InputEvent::Kind::key:
            if (valid_key(e.key)) io.AddKeyEvent(imgui_keys[static_cast<int>(e.key)], e.key_down);
            break;
        case InputEvent::Kind::character:
            io.AddInputCharacter(e.codepoint);
            break;
        }
    }
    queue_.clear();
}

#else

// io.KeysDown is indexed by our Key; io.KeyMap tells ImGui which index is which of its keys.
void ImguiInput::feed(ImGuiIO& io) {
    for (int k = 0; k < static_cast<int>(Key::count); ++k)
        io.KeyMap[imgui_keys[k]] = k;

    std::array<bool, ImGuiMouseButton_COUNT> button_changed{};
    std::array<bool, static_cast<int>(Key::count)> key_changed{};
    bool any_button = false, any_key = false, modifiers_set = false;
    int modifiers = 0;
    const auto moves_pointer = [&](const InputEvent& e) {
        return static_cast<float>(e.x) != io.MousePos.x || static_cast<float>(e.y) != io.MousePos.y;
    };
    while (!queue_.empty()) {
        const InputEvent& e = queue_.front();
        const bool pointer = e.kind == InputEvent::Kind::move || e.kind == InputEvent::Kind::down ||
                             e.kind == InputEvent::Kind::up || e.kind == InputEvent::Kind::wheel;
        // After a button's transition the pointer stays where it happened for this frame: ImGui
        // takes the press position from io.MousePos at NewFrame.
        if (pointer && any_button && moves_pointer(e)) break;
        if (e.kind != InputEvent::Kind::character) {
            // Shift+click: the modifiers a transition was made with hold for its frame.
            if (modifiers_set && e.modifiers != modifiers && (any_button || any_key)) break;
            modifiers = e.modifiers, modifiers_set = true;
            io.KeyShift = (modifiers & shift) != 0;
            io.KeyCtrl = (modifiers & ctrl) != 0;
            io.KeyAlt = (modifiers & alt) != 0;
            io.KeySuper = (modifiers & meta) != 0;
        }
        switch (e.kind) {
        case InputEvent::Kind::move:
            io.MousePos = ImVec2(static_cast<float>(e.x), static_cast<float>(e.y));
            break;
        case InputEvent::Kind::down:
        case InputEvent::Kind::up:
            if (!valid_button(e.button)) break;
            if (button_changed[e.button]) return; // its second transition: the next frame
            io.MousePos = ImVec2(static_cast<float>(e.x), static_cast<float>(e.y));
            io.MouseDown[e.button] = e.kind == InputEvent::Kind::down;
            button_changed[e.button] = true, any_button = true;
            break;
        case InputEvent::Kind::wheel:
            io.MousePos = ImVec2(static_cast<float>(e.x), static_cast<float>(e.y));
            io.MouseWheel += static_cast<float>(-e.wheel / lines_per_notch);
            break;
        case InputEvent::Kind::key: {
            if (!valid_key(e.key)) break;
            const int k = static_cast<int>(e.key);
            if (key_changed[k]) return;
            io.KeysDown[k] = e.key_down;
            key_changed[k] = true, any_key = true;
            break;
        }
        case InputEvent::Kind::character:
            // A text field reads the frame's characters before its keys: a character typed after
            // a key (Backspace, then "x") waits for the next frame to keep the order.
            if (any_key) return;
            io.AddInputCharacter(e.codepoint);
            break;
        }
        queue_.pop_front();
    }
}

#endif

} // namespace hmps::render
