// Who gets each pointer, wheel and key event of the page (SERVE.md §4.5): the owner of a
// gesture is chosen at the press — an ImGui window of the frame the user saw, a grab (Shift +
// left) or the camera — and kept until that button's release. Pure logic: no ImGui, no GL.
#pragma once

#include "render/camera_control.hpp"
#include "render/drawn_view.hpp"
#include "render/input_event.hpp"
#include "render/picking.hpp"
#include "render/renderer.hpp"

#include <array>
#include <optional>
#include <vector>

namespace hmps::serve {

enum class Owner { none, imgui, grab, camera };

// Keyboard shortcuts, reported when ImGui does not want the keyboard.
enum Shortcut : int {
    shortcut_pause_resume = ' ',
    shortcut_step = '.',
    shortcut_reset = 'r',
    shortcut_frame_all = 'f'
};

// What one batch of events asks for. The camera gestures are already applied to the camera
// route() was given (camera_changed says so). The caller then, in this order: pushes to_imgui
// to the ImGui adapter; picks grab_press (a miss: grab_failed(), and this output's grab_move
// and grab_release are moot); aims the grab at grab_move through grab_target; ends it on
// grab_release; picks centre_on and centres the camera on a hit; acts on the shortcuts.
struct RouterOutput {
    // Hover moves always; presses/releases only of imgui-owned gestures; wheel over a window;
    // keys and characters while ImGui wants the keyboard.
    std::vector<render::InputEvent> to_imgui;
    bool camera_changed = false;
    std::optional<render::Ray> grab_press; // Shift+left press not over a window: pick this ray
    std::optional<render::Ray> grab_move;  // while grabbing: the newest target ray
    bool grab_release = false;
    std::optional<render::Ray> centre_on; // double click not over a window: pick, centre on it
    int keyboard_shortcut = 0;            // the last Shortcut of the batch, 0 none
    std::vector<int> keyboard_shortcuts;  // all of them, in order
};

class InputRouter {
  public:
    // view: the DrawnView of the frame the user SAW (the last one sent), with its input windows.
    RouterOutput route(const std::vector<render::InputEvent>& events, const render::DrawnView& view,
                       render::Camera& camera, bool imgui_wants_keyboard, double now_seconds);
    // The press ray of grab_press missed the shell: the gesture owns nothing until its release.
    void grab_failed();
    // The client is gone: ups for the buttons and keys ImGui holds, and the end of a grab.
    RouterOutput release_all();
    Owner owner(int button) const;

    static constexpr double double_click_seconds = 0.3;
    static constexpr double double_click_pixels = 4;

  private:
    enum class Drag { none, orbit, pan };
    static constexpr int buttons = 3;
    static constexpr int keys = static_cast<int>(render::Key::count);

    void press(const render::InputEvent& event, const render::DrawnView& view, double now_seconds,
               RouterOutput& out);
    void release(const render::InputEvent& event, RouterOutput& out);
    // The pointer moved to (x, y): the held camera drags and a grab follow it.
    void move_to(double x, double y, const render::DrawnView& view, render::Camera& camera,
                 RouterOutput& out);
    void key(const render::InputEvent& event, bool imgui_wants_keyboard, RouterOutput& out);
    void character(const render::InputEvent& event, bool imgui_wants_keyboard, RouterOutput& out);
    // Ends the gesture of a held button: ImGui gets its up, a grab ends.
    void end_gesture(int button, RouterOutput& out);

    // A button is held from its press to its release, owned by owner_ (none after grab_failed).
    std::array<bool, buttons> held_{};
    std::array<Owner, buttons> owner_{};
    std::array<Drag, buttons> drag_{};
    std::array<bool, keys> key_held_{};
    std::array<bool, keys> key_to_imgui_{}; // its press went to ImGui, so its release does too
    double pointer_x_ = 0, pointer_y_ = 0;
    // The last left press that orbits, for a double click.
    bool last_click_valid_ = false;
    double last_click_time_ = 0, last_click_x_ = 0, last_click_y_ = 0;
};

} // namespace hmps::serve
