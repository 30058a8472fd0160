// The "Controls" window of `hmps serve`: an ImGui window on the right of the frame with the
// run's commands, the live parameters, the display settings, recording and outputs
// (SERVE.md §4.6). Pure ImGui inside a frame the caller began (no GL), so it is tested with a
// headless ImGui context. It never changes anything itself: it appends what the user did.
#pragma once

#include "render/renderer.hpp"

#include <map>
#include <string>
#include <vector>

namespace hmps::serve {

// One scene key the panel edits with a slider; value in the key's unit.
struct PanelParameter {
    std::string key;   // "damping.mass", "material.young", "load[0].acceleration", ...
    std::string label; // shown beside the slider
    std::string unit;  // shown in the label ("1/s", "Pa"), "" or "-" for none
    double min = 0, max = 1, value = 0;
    bool logarithmic = false; // a slider over decades (min > 0)
    bool restart = false;     // changing it restarts the run: asks "Apply and reset" first
    // printf format of the value as the set action's text, with one double conversion: "%.6g",
    // or "[0, 0, -%.6g]" for a gravity magnitude along -z.
    std::string value_format = "%.6g";
};

struct PanelState {
    bool running = false, recording = false, failure = false, static_scene = false;
    double time = 0, end_time = 0;
    double time_scale = 1, achieved_speed = 0; // simulated s per wall s
    double grab_stiffness = 1;                 // factor on the default spring
    long long recorded_frames = 0;
    double recorded_seconds = 0;            // of movie time
    std::vector<PanelParameter> parameters; // material, thickness, damping, gravity
    std::string field;                      // "none" or a field's keyword
    std::vector<std::string> fields;        // the combo's choices
    bool automatic_range = true;
    double range_min = 0, range_max = 1;
    double displacement_scale = 1;
    bool directors = true;
    // Set for one frame (the router's 'R' shortcut): the panel asks to confirm a reset.
    bool ask_reset = false;
};

struct PanelAction {
    enum class Kind {
        pause,
        resume,
        step,
        reset,
        set,
        record_start,
        record_stop,
        save_outputs,
        save_vtk,
        reset_view,
        grab_stiffness,
    } kind = Kind::pause;
    std::string key, value; // set: the scene key and its value as text; grab_stiffness: value
    long long count = 1;    // step
};

// Draws the window inside the current ImGui frame and appends what the user did this frame.
// widgets (optional): the rectangles of the named widgets that are visible this frame, for
// --test-hooks; a slider's is its frame, not its label. Names: the scene key where there is one
// ("damping.mass", "material.young", "render.time_scale", "render.field", ...), else "pause",
// "resume", "step1", "step10", "step100", "reset", "reset_confirm", "reset_cancel", "apply_reset",
// "record", "stop", "save_outputs", "save_vtk", "reset_view", "grab_stiffness"; the section
// headers "section_parameters", "section_display", "section_view"; the open field combo's
// entries "render.field:<field>".
// Returns the window's left edge in pixels.
float draw_controls(const PanelState& state, std::vector<PanelAction>& actions,
                    std::map<std::string, render::WindowRect>* widgets);

} // namespace hmps::serve
