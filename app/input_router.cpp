#include "input_router.hpp"

#include <cmath>

namespace hmps::serve {

namespace {

using render::InputEvent;

bool over_window(const render::DrawnView& view, double x, double y) {
    for (const render::WindowRect& window : view.input_windows)
        if (x >= window.x0 && x < window.x1 && y >= window.y0 && y < window.y1) return true;
    return false;
}

void add_shortcut(int shortcut, RouterOutput& out) {
    out.keyboard_shortcut = shortcut;
    out.keyboard_shortcuts.push_back(shortcut);
}

} // namespace

RouterOutput InputRouter::route(const std::vector<InputEvent>& events,
                                const render::DrawnView& view, render::Camera& camera,
                                bool imgui_wants_keyboard, double now_seconds) {
    RouterOutput out;
    for (const InputEvent& event : events) {
        switch (event.kind) {
        case InputEvent::Kind::move:
            move_to(event.x, event.y, view, camera, out);
            out.to_imgui.push_back(event); // hover: widgets highlight whoever owns the drag
            break;
        case InputEvent::Kind::down:
            if (event.button < 0 || event.button >= buttons) break;
            move_to(event.x, event.y, view, camera, out);
            press(event, view, now_seconds, out);
            break;
        case InputEvent::Kind::up:
            if (event.button < 0 || event.button >= buttons) break;
            move_to(event.x, event.y, view, camera, out);
            release(event, out);
            break;
        case InputEvent::Kind::wheel:
            move_to(event.x, event.y, view, camera, out);
            if (over_window(view, event.x, event.y)) {
                out.to_imgui.push_back(event); // ImGui scrolls the window
            } else {
                render::dolly(camera, view, event.wheel);
                out.camera_changed = true;
            }
            break;
        case InputEvent::Kind::key:
            key(event, imgui_wants_keyboard, out);
            break;
        case InputEvent::Kind::character:
            character(event, imgui_wants_keyboard, out);
            break;
        }
    }
    return out;
}

void InputRouter::move_to(double x, double y, const render::DrawnView& view, render::Camera& camera,
                          RouterOutput& out) {
    const double dx = x - pointer_x_, dy = y - pointer_y_;
    pointer_x_ = x;
    pointer_y_ = y;
    if (dx == 0 && dy == 0) return;
    for (int button = 0; button < buttons; ++button) {
        if (!held_[button]) continue;
        if (owner_[button] == Owner::grab) {
            out.grab_move = render::pixel_ray(view, x, y);
        } else if (owner_[button] == Owner::camera) {
            if (drag_[button] == Drag::orbit)
                render::orbit(camera, dx, dy);
            else
                render::pan(camera, view, dx, dy);
            out.camera_changed = true;
        }
    }
}

void InputRouter::press(const InputEvent& event, const render::DrawnView& view, double now_seconds,
                        RouterOutput& out) {
    const int button = event.button;
    if (held_[button]) end_gesture(button, out); // its release was lost: start afresh
    held_[button] = true;
    drag_[button] = Drag::none;
    const bool left = button == 0;
    if (over_window(view, event.x, event.y)) {
        owner_[button] = Owner::imgui;
        out.to_imgui.push_back(event);
        if (left) last_click_valid_ = false;
        return;
    }
    if (left && (event.modifiers & render::Modifier::shift)) {
        last_click_valid_ = false;
        // One grab per batch: the glue applies press, move and release in that order, so a
        // second grab after a release in the same batch would be released at once; it owns
        // nothing instead (two Shift-clicks within one batch, ~33 ms).
        if (out.grab_release) {
            owner_[button] = Owner::none;
            return;
        }
        owner_[button] = Owner::grab;
        out.grab_press = render::pixel_ray(view, event.x, event.y);
        out.grab_move.reset();
        return;
    }
    owner_[button] = Owner::camera;
    const bool orbit = left && !(event.modifiers & render::Modifier::ctrl);
    drag_[button] = orbit ? Drag::orbit : Drag::pan;
    if (!left) return;
    if (!orbit) {
        last_click_valid_ = false;
        return;
    }
    const bool double_click =
        last_click_valid_ && now_seconds - last_click_time_ <= double_click_seconds &&
        std::hypot(event.x - last_click_x_, event.y - last_click_y_) <= double_click_pixels;
    if (double_click) {
        out.centre_on = render::pixel_ray(view, event.x, event.y);
        last_click_valid_ = false; // a third click starts a new pair
    } else {
        last_click_valid_ = true;
        last_click_time_ = now_seconds;
        last_click_x_ = event.x;
        last_click_y_ = event.y;
    }
}

void InputRouter::release(const InputEvent& event, RouterOutput& out) {
    const int button = event.button;
    if (!held_[button]) return; // no press of ours: nobody owns it
    if (owner_[button] == Owner::imgui) out.to_imgui.push_back(event); // even outside the window
    if (owner_[button] == Owner::grab) out.grab_release = true;
    held_[button] = false;
    owner_[button] = Owner::none;
    drag_[button] = Drag::none;
}

void InputRouter::end_gesture(int button, RouterOutput& out) {
    if (owner_[button] == Owner::imgui) {
        InputEvent up;
        up.kind = InputEvent::Kind::up;
        up.x = pointer_x_;
        up.y = pointer_y_;
        up.button = button;
        out.to_imgui.push_back(up);
    }
    if (owner_[button] == Owner::grab) {
        out.grab_release = true;
        out.grab_move.reset();
    }
    held_[button] = false;
    owner_[button] = Owner::none;
    drag_[button] = Drag::none;
}

void InputRouter::key(const InputEvent& event, bool imgui_wants_keyboard, RouterOutput& out) {
    const int k = static_cast<int>(event.key);
    if (k < 0 || k >= keys) return;
    if (event.key_down) {
        if (key_held_[k]) { // auto-repeat: ImGui repeats by itself, shortcuts fire once
            if (key_to_imgui_[k]) out.to_imgui.push_back(event);
            return;
        }
        key_held_[k] = true;
        key_to_imgui_[k] = imgui_wants_keyboard;
        if (imgui_wants_keyboard)
            out.to_imgui.push_back(event);
        else if (event.key == render::Key::space)
            add_shortcut(shortcut_pause_resume, out);
        return;
    }
    // A key ImGui saw go down must come up there, even if it let go of the keyboard since.
    if (key_to_imgui_[k] || imgui_wants_keyboard) out.to_imgui.push_back(event);
    key_held_[k] = false;
    key_to_imgui_[k] = false;
}

void InputRouter::character(const InputEvent& event, bool imgui_wants_keyboard, RouterOutput& out) {
    if (imgui_wants_keyboard) {
        out.to_imgui.push_back(event);
        return;
    }
    // Space comes as Key::space; the letters in either case (Shift held or Caps Lock).
    switch (event.codepoint) {
    case '.':
        add_shortcut(shortcut_step, out);
        break;
    case 'r':
    case 'R':
        add_shortcut(shortcut_reset, out);
        break;
    case 'f':
    case 'F':
        add_shortcut(shortcut_frame_all, out);
        break;
    default:
        break;
    }
}

void InputRouter::grab_failed() {
    if (held_[0] && owner_[0] == Owner::grab) owner_[0] = Owner::none;
}

RouterOutput InputRouter::release_all() {
    RouterOutput out;
    for (int button = 0; button < buttons; ++button)
        if (held_[button]) end_gesture(button, out);
    for (int k = 0; k < keys; ++k) {
        if (key_to_imgui_[k]) {
            InputEvent up;
            up.kind = InputEvent::Kind::key;
            up.key = static_cast<render::Key>(k);
            up.key_down = false;
            out.to_imgui.push_back(up);
        }
        key_held_[k] = false;
        key_to_imgui_[k] = false;
    }
    last_click_valid_ = false;
    return out;
}

Owner InputRouter::owner(int button) const {
    if (button < 0 || button >= buttons || !held_[button]) return Owner::none;
    return owner_[button];
}

} // namespace hmps::serve
