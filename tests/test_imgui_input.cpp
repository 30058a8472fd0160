// render::ImguiInput feeding a real headless Dear ImGui 1.86 context (SERVE.md §4.5 rule 2):
// ImGui's state API compares one frame's input with the last, so a press and its release in one
// frame are never seen; the adapter feeds one transition per button or key per frame, moves
// always, and keeps the rest for the next frame.
#include "imgui_test_support.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <string>

using namespace hmps;
using hmps::render::InputEvent;
using hmps::render::Key;
using hmps::test::HeadlessImgui;

namespace {

// A window with one button at a known place; counts its clicks.
struct ButtonWindow {
    int clicks = 0;
    ImVec2 centre{0, 0};
    void operator()() {
        ImGui::SetNextWindowPos(ImVec2(20, 20));
        ImGui::SetNextWindowSize(ImVec2(200, 120));
        ImGui::Begin("buttons", nullptr, ImGuiWindowFlags_NoSavedSettings);
        if (ImGui::Button("Press me", ImVec2(120, 40))) ++clicks;
        const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
        centre = ImVec2(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
        ImGui::End();
    }
};

int key_index(Key key) {
    return static_cast<int>(key);
}

} // namespace

TEST_CASE("a press and release in one batch click an ImGui button once, over two frames",
          "[imgui_input]") {
    HeadlessImgui imgui;
    ButtonWindow window;
    imgui.frame(std::ref(window)); // lays the button out
    imgui.frame(std::ref(window));
    REQUIRE(window.centre.x > 20);

    imgui.click(window.centre.x, window.centre.y);
    imgui.frame(std::ref(window)); // the move and the press
    CHECK(ImGui::GetIO().MouseDown[0]);
    CHECK(window.clicks == 0);
    CHECK(imgui.input.pending());  // the release waits
    imgui.frame(std::ref(window)); // the release
    CHECK_FALSE(ImGui::GetIO().MouseDown[0]);
    CHECK(window.clicks == 1);
    CHECK_FALSE(imgui.input.pending());
    imgui.frame(std::ref(window));
    CHECK(window.clicks == 1);
}

TEST_CASE("without the trickle a quick click set within one frame is lost (the reference)",
          "[imgui_input]") {
    // What the adapter prevents: the state API sees the button up at both frame starts.
    HeadlessImgui imgui;
    ButtonWindow window;
    imgui.frame(std::ref(window));
    imgui.frame(std::ref(window));
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = window.centre;
    io.MouseDown[0] = true;
    io.MouseDown[0] = false;
    imgui.frame(std::ref(window));
    imgui.frame(std::ref(window));
    CHECK(window.clicks == 0);
}

TEST_CASE("several quick clicks in one batch are all seen", "[imgui_input]") {
    HeadlessImgui imgui;
    ButtonWindow window;
    imgui.frame(std::ref(window));
    imgui.frame(std::ref(window));
    for (int i = 0; i < 3; ++i)
        imgui.click(window.centre.x, window.centre.y);
    const int frames = imgui.frames_until_idle(std::ref(window));
    CHECK(window.clicks == 3);
    CHECK(frames == 6 + 1); // a press and a release per frame, then the idle frame
}

TEST_CASE("moves are coalesced into one frame and reach io.MousePos", "[imgui_input]") {
    HeadlessImgui imgui;
    const auto nothing = [] {};
    imgui.input.push(HeadlessImgui::move(10, 20));
    imgui.input.push(HeadlessImgui::move(30, 40));
    imgui.input.push(HeadlessImgui::move(50, 60));
    imgui.frame(nothing);
    CHECK_FALSE(imgui.input.pending());
    CHECK(ImGui::GetIO().MousePos.x == 50.0f); // ImGui floors the position to whole pixels
    CHECK(ImGui::GetIO().MousePos.y == 60.0f);
}

TEST_CASE("a move after a press waits a frame, so the press is seen where it happened",
          "[imgui_input]") {
    HeadlessImgui imgui;
    const auto nothing = [] {};
    imgui.input.push(HeadlessImgui::button(true, 100, 100));
    imgui.input.push(HeadlessImgui::move(150, 120));
    imgui.input.push(HeadlessImgui::move(200, 140));
    imgui.frame(nothing);
    CHECK(ImGui::GetIO().MouseDown[0]);
    CHECK(ImGui::GetIO().MouseClickedPos[0].x == 100.0f);
    CHECK(ImGui::GetIO().MousePos.x == 100.0f);
    CHECK(imgui.input.pending());
    imgui.frame(nothing); // both moves, coalesced
    CHECK(ImGui::GetIO().MousePos.x == 200.0f);
    CHECK(ImGui::GetIO().MousePos.y == 140.0f);
    CHECK_FALSE(imgui.input.pending());
    CHECK(ImGui::GetIO().MouseDown[0]); // still held
}

TEST_CASE("a key press and release reach io.KeysDown in two frames", "[imgui_input]") {
    HeadlessImgui imgui;
    bool pressed = false, released = false;
    const auto watch = [&] {
        pressed = pressed || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false);
        released = released || ImGui::IsKeyReleased(ImGui::GetKeyIndex(ImGuiKey_Enter));
    };
    imgui.input.push(HeadlessImgui::key(Key::enter, true));
    imgui.input.push(HeadlessImgui::key(Key::enter, false));
    imgui.frame(watch);
    CHECK(ImGui::GetIO().KeysDown[key_index(Key::enter)]);
    CHECK(ImGui::GetIO().KeyMap[ImGuiKey_Enter] == key_index(Key::enter));
    CHECK(pressed);
    CHECK_FALSE(released);
    imgui.frame(watch);
    CHECK_FALSE(ImGui::GetIO().KeysDown[key_index(Key::enter)]);
    CHECK(released);
}

TEST_CASE("every key of the table maps to its ImGui key", "[imgui_input]") {
    HeadlessImgui imgui;
    imgui.frame([] {});
    const ImGuiIO& io = ImGui::GetIO();
    CHECK(io.KeyMap[ImGuiKey_Tab] == key_index(Key::tab));
    CHECK(io.KeyMap[ImGuiKey_LeftArrow] == key_index(Key::left));
    CHECK(io.KeyMap[ImGuiKey_Backspace] == key_index(Key::backspace));
    CHECK(io.KeyMap[ImGuiKey_KeyPadEnter] == key_index(Key::keypad_enter));
    CHECK(io.KeyMap[ImGuiKey_A] == key_index(Key::a));
    CHECK(io.KeyMap[ImGuiKey_Z] == key_index(Key::z));
}

TEST_CASE("modifiers and the wheel reach ImGui", "[imgui_input]") {
    HeadlessImgui imgui;
    float wheel = 0;
    const auto watch = [&] { wheel = ImGui::GetIO().MouseWheel; };
    InputEvent scroll = HeadlessImgui::move(10, 10, render::shift | render::ctrl);
    scroll.kind = InputEvent::Kind::wheel;
    scroll.wheel = 3; // three lines down, as a browser's notch
    imgui.input.push(scroll);
    imgui.frame(watch);
    CHECK(ImGui::GetIO().KeyShift);
    CHECK(ImGui::GetIO().KeyCtrl);
    CHECK_FALSE(ImGui::GetIO().KeyAlt);
    CHECK(wheel == Approx(-1.0f)); // ImGui's positive wheel scrolls up
    imgui.input.push(HeadlessImgui::move(11, 10));
    imgui.frame(watch);
    CHECK_FALSE(ImGui::GetIO().KeyShift);
    CHECK(wheel == 0.0f);
}

TEST_CASE("a Shift+click keeps Shift for its frame", "[imgui_input]") {
    HeadlessImgui imgui;
    const auto nothing = [] {};
    imgui.input.push(HeadlessImgui::button(true, 5, 5, 0, render::shift));
    imgui.input.push(HeadlessImgui::button(false, 5, 5, 1, 0)); // another button, Shift let go
    imgui.frame(nothing);
    CHECK(ImGui::GetIO().KeyShift);
    CHECK(ImGui::GetIO().MouseDown[0]);
    CHECK(imgui.input.pending());
    imgui.frame(nothing);
    CHECK_FALSE(ImGui::GetIO().KeyShift);
}

TEST_CASE("characters reach a focused text field, in order with the keys", "[imgui_input]") {
    HeadlessImgui imgui;
    char text[32] = "";
    bool focus = true;
    const auto field = [&] {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::Begin("text", nullptr, ImGuiWindowFlags_NoSavedSettings);
        if (focus) ImGui::SetKeyboardFocusHere();
        focus = false;
        ImGui::InputText("##field", text, sizeof text);
        ImGui::End();
    };
    imgui.frame(field);
    imgui.frame(field);
    imgui.type("ab");
    imgui.input.push(HeadlessImgui::key(Key::backspace, true));
    imgui.input.push(HeadlessImgui::key(Key::backspace, false));
    imgui.type("c");
    imgui.frames_until_idle(field);
    CHECK(std::string(text) == "ac");
    CHECK(ImGui::GetIO().WantCaptureKeyboard);
}

TEST_CASE("buttons and keys outside the tables are ignored", "[imgui_input]") {
    HeadlessImgui imgui;
    InputEvent odd_button = HeadlessImgui::button(true, 1, 1, 7);
    InputEvent odd_key = HeadlessImgui::key(Key::count, true);
    imgui.input.push(odd_button);
    imgui.input.push(odd_key);
    imgui.frame([] {});
    CHECK_FALSE(imgui.input.pending());
    for (const bool down : ImGui::GetIO().MouseDown)
        CHECK_FALSE(down);
}
