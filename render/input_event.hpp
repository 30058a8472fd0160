// One pointer, wheel or keyboard event as the web page forwards it, in frame pixels. Shared by
// the protocol parser (app/serve_protocol), the input router (app/input_router) and the ImGui
// adapter (render/imgui_input).
#pragma once

namespace hmps::render {

enum Modifier : int { shift = 1, ctrl = 2, alt = 4, meta = 8 };

// Keys the page forwards by KeyboardEvent.code, index = position in this list (the page's
// table has the same order): Tab ArrowLeft ArrowRight ArrowUp ArrowDown PageUp PageDown Home
// End Insert Delete Backspace Space Enter Escape NumpadEnter KeyA KeyC KeyV KeyX KeyY KeyZ
enum class Key : int {
    tab,
    left,
    right,
    up,
    down,
    page_up,
    page_down,
    home,
    end,
    insert,
    del,
    backspace,
    space,
    enter,
    escape,
    keypad_enter,
    a,
    c,
    v,
    x,
    y,
    z,
    count
};

struct InputEvent {
    enum class Kind { move, down, up, wheel, key, character } kind = Kind::move;
    double x = 0, y = 0; // frame pixels, x right from the left edge, y down from the top
    int button = 0;      // 0 left, 1 right, 2 middle
    int modifiers = 0;   // Modifier bits
    double wheel = 0;    // dy in lines (+ = towards the user / scroll down as in DOM)
    Key key = Key::tab;
    bool key_down = false;
    unsigned codepoint = 0; // character
};

} // namespace hmps::render
