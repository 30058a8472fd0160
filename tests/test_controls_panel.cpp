// The "Controls" window of hmps serve in a real headless ImGui context, driven through
// render::ImguiInput as the page's events are: clicks on the published widget rectangles give
// the expected actions, a slider's rectangle is its frame (SERVE.md §7), edits are sent once
// when done, restart keys and Reset ask first.
#include "app/controls_panel.hpp"

#include "imgui_test_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace hmps;
using hmps::serve::PanelAction;
using hmps::serve::PanelParameter;
using hmps::serve::PanelState;
using hmps::test::HeadlessImgui;

namespace {

PanelState example_state() {
    PanelState state;
    state.running = true;
    state.time = 0.25;
    state.end_time = 5;
    state.time_scale = 1;
    state.achieved_speed = 0.8;
    // Damping first: it must show in a 640x360 frame without scrolling.
    state.parameters = {
        {"damping.mass", "damping", "1/s", 0.0, 10.0, 2.0, false},
        {"damping.strain_rate", "strain damping", "s", 0.0, 0.01, 0.0, false},
        {"material.young", "E", "Pa", 1.0e5, 1.0e9, 1.0e6, true},
        {"material.poisson", "nu", "-", 0.0, 0.49, 0.3, false},
        {"shell.thickness", "thickness", "m", 0.01, 1.0, 0.1, true, true},
        {"load[0].acceleration", "gravity", "m/s^2", 0.0, 30.0, 9.81, false, false,
         "[0, 0, -%.6g]"},
    };
    state.field = "vertical_displacement";
    state.fields = {"none", "displacement", "vertical_displacement"};
    return state;
}

struct Panel {
    HeadlessImgui imgui{640, 360};
    PanelState state = example_state();
    std::vector<PanelAction> actions;
    std::map<std::string, render::WindowRect> widgets;
    float left = 0;

    void frame() {
        widgets.clear();
        imgui.frame([&] { left = serve::draw_controls(state, actions, &widgets); });
    }
    void settle() { // frames until the input is used up, then one more
        do
            frame();
        while (imgui.input.pending());
        frame();
    }
    Panel() {
        frame();
        frame();
    }
    const render::WindowRect& widget(const std::string& name) {
        INFO("widget " << name);
        const auto found = widgets.find(name);
        REQUIRE(found != widgets.end());
        return found->second;
    }
    void click(const std::string& name, double fraction = 0.5) {
        const render::WindowRect& r = widget(name);
        imgui.click(r.x0 + fraction * (r.x1 - r.x0), 0.5 * (r.y0 + r.y1));
        settle();
    }
};

double centre_y(const render::WindowRect& r) {
    return 0.5 * (r.y0 + r.y1);
}

} // namespace

TEST_CASE("the controls window sits on the right and returns its left edge", "[controls]") {
    Panel panel;
    CHECK(panel.left > 320.0f);
    CHECK(panel.left < 640.0f);
    for (const auto& [name, rect] : panel.widgets) {
        INFO(name);
        CHECK(rect.x0 >= panel.left);
        CHECK(rect.x1 <= 640.0f);
        CHECK(rect.y0 >= 0.0f);
        CHECK(rect.y1 <= 360.0f);
    }
    CHECK(panel.actions.empty());
}

TEST_CASE("the run buttons give their commands", "[controls]") {
    Panel panel;
    CHECK(panel.widgets.count("resume") == 0);
    panel.click("pause");
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].kind == PanelAction::Kind::pause);

    // Paused: Resume instead of Pause, and stepping allowed.
    panel.actions.clear();
    panel.state.running = false;
    panel.frame();
    CHECK(panel.widgets.count("pause") == 0);
    panel.click("resume");
    panel.click("step10");
    panel.click("step100");
    REQUIRE(panel.actions.size() == 3);
    CHECK(panel.actions[0].kind == PanelAction::Kind::resume);
    CHECK(panel.actions[1].kind == PanelAction::Kind::step);
    CHECK(panel.actions[1].count == 10);
    CHECK(panel.actions[2].count == 100);
}

TEST_CASE("stepping is disabled while running", "[controls]") {
    Panel panel;
    panel.click("step1");
    CHECK(panel.actions.empty());
}

TEST_CASE("record, stop and the saves", "[controls]") {
    Panel panel;
    CHECK(panel.widgets.count("stop") == 0);
    panel.click("record");
    panel.click("save_outputs");
    panel.click("save_vtk");
    panel.state.recording = true;
    panel.state.recorded_frames = 12;
    panel.frame();
    CHECK(panel.widgets.count("record") == 0);
    panel.click("stop");
    REQUIRE(panel.actions.size() == 4);
    CHECK(panel.actions[0].kind == PanelAction::Kind::record_start);
    CHECK(panel.actions[1].kind == PanelAction::Kind::save_outputs);
    CHECK(panel.actions[2].kind == PanelAction::Kind::save_vtk);
    CHECK(panel.actions[3].kind == PanelAction::Kind::record_stop);
}

TEST_CASE("reset asks for a confirmation", "[controls]") {
    Panel panel;
    panel.click("reset");
    CHECK(panel.actions.empty());
    CHECK(panel.widgets.count("reset") == 0);
    panel.click("reset_cancel");
    CHECK(panel.actions.empty());
    panel.click("reset");
    panel.click("reset_confirm");
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].kind == PanelAction::Kind::reset);
    CHECK(panel.widgets.count("reset") == 1);

    // The keyboard shortcut asks too.
    panel.state.ask_reset = true;
    panel.frame();
    panel.state.ask_reset = false;
    panel.frame();
    CHECK(panel.widgets.count("reset_confirm") == 1);
}

TEST_CASE("a drag on a slider sets the parameter once, on release, within its range",
          "[controls]") {
    Panel panel;
    const render::WindowRect r = panel.widget("damping.mass");
    const double y = centre_y(r);
    const auto drag_to = [&](double fraction) {
        panel.imgui.input.push(HeadlessImgui::move(r.x0 + 0.1 * (r.x1 - r.x0), y));
        panel.imgui.input.push(HeadlessImgui::button(true, r.x0 + 0.1 * (r.x1 - r.x0), y));
        for (int step = 1; step <= 4; ++step) {
            panel.imgui.input.push(HeadlessImgui::move(
                r.x0 + (0.1 + 0.25 * step * (fraction - 0.1)) * (r.x1 - r.x0), y));
            panel.frame(); // each move its own frame, as a page sends them
            CHECK(panel.actions.empty());
        }
        panel.imgui.input.push(HeadlessImgui::button(false, r.x0 + fraction * (r.x1 - r.x0), y));
        panel.settle();
    };
    drag_to(0.75);
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].kind == PanelAction::Kind::set);
    CHECK(panel.actions[0].key == "damping.mass");
    const double high = std::stod(panel.actions[0].value);
    // 0..10 across the frame less the grab's width: 75 % of the frame is about 7.5.
    CHECK(high >= 0.0);
    CHECK(high <= 10.0);
    CHECK(high == Approx(7.5).margin(1.0));

    panel.actions.clear();
    drag_to(0.25);
    REQUIRE(panel.actions.size() == 1);
    const double low = std::stod(panel.actions[0].value);
    CHECK(low == Approx(2.5).margin(1.0));
}

TEST_CASE("a slider's rectangle is its frame: a click on its label does nothing", "[controls]") {
    Panel panel;
    const render::WindowRect r = panel.widget("damping.mass");
    // The label "damping [1/s]" is to the right of the frame, inside the window.
    CHECK(r.x1 < 640.0f - 30.0f);
    panel.imgui.click(r.x1 + 20.0, centre_y(r));
    panel.settle();
    CHECK(panel.actions.empty());
    panel.click("damping.mass", 0.9);
    REQUIRE(panel.actions.size() == 1);
    CHECK(std::stod(panel.actions[0].value) > 8.0);
}

TEST_CASE("a logarithmic slider's middle is the geometric middle", "[controls]") {
    Panel panel;
    panel.click("material.young");
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].key == "material.young");
    const double young = std::stod(panel.actions[0].value);
    CHECK(young > 1.0e7 / 2);
    CHECK(young < 1.0e7 * 2);
}

TEST_CASE("Ctrl+click on a slider types a value", "[controls]") {
    Panel panel;
    const render::WindowRect r = panel.widget("damping.mass");
    panel.imgui.click(0.5 * (r.x0 + r.x1), centre_y(r), render::ctrl);
    panel.settle();
    // The text field selects all, so typing replaces the value.
    panel.imgui.type("3.25");
    panel.imgui.input.push(HeadlessImgui::key(render::Key::enter, true));
    panel.imgui.input.push(HeadlessImgui::key(render::Key::enter, false));
    panel.settle();
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].key == "damping.mass");
    CHECK(panel.actions[0].value == "3.25");
}

TEST_CASE("a restart key asks Apply and reset before it is set", "[controls]") {
    Panel panel;
    CHECK(panel.widgets.count("apply_reset") == 0);
    panel.click("shell.thickness", 0.75);
    CHECK(panel.actions.empty());
    panel.click("cancel_reset");
    CHECK(panel.actions.empty());
    CHECK(panel.widgets.count("apply_reset") == 0);

    panel.click("shell.thickness", 0.75);
    panel.click("apply_reset");
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].key == "shell.thickness");
    const double thickness = std::stod(panel.actions[0].value);
    // Logarithmic 0.01..1: three quarters of the way is 10^-0.5 = 0.32 (less the grab's width).
    CHECK(thickness > 0.2);
    CHECK(thickness < 0.5);
}

TEST_CASE("a parameter's value is written with its format", "[controls]") {
    Panel panel;
    panel.click("load[0].acceleration", 0.5);
    REQUIRE(panel.actions.size() == 1);
    const std::string& value = panel.actions[0].value;
    REQUIRE(value.rfind("[0, 0, -", 0) == 0);
    const double g = std::stod(value.substr(8));
    CHECK(g == Approx(15.0).margin(2.0));
}

TEST_CASE("the display section sets render keys", "[controls]") {
    Panel panel;
    CHECK(panel.widgets.count("render.field") == 0); // the section starts closed
    panel.click("section_parameters");               // closed, to make room
    panel.click("section_display");
    panel.click("render.field");
    panel.click("render.field:displacement");
    panel.click("render.directors");
    panel.click("render.range");
    REQUIRE(panel.actions.size() == 3);
    CHECK(panel.actions[0].key == "render.field");
    CHECK(panel.actions[0].value == "displacement");
    CHECK(panel.actions[1].key == "render.directors");
    CHECK(panel.actions[1].value == "false");
    CHECK(panel.actions[2].key == "render.range");
    CHECK(panel.actions[2].value == "[0, 1]");
}

TEST_CASE("view and grab: reset view and the grab stiffness", "[controls]") {
    Panel panel;
    panel.click("section_parameters");
    panel.click("section_view");
    panel.click("reset_view");
    panel.click("grab_stiffness", 0.75);
    REQUIRE(panel.actions.size() == 2);
    CHECK(panel.actions[0].kind == PanelAction::Kind::reset_view);
    CHECK(panel.actions[1].kind == PanelAction::Kind::grab_stiffness);
    // Logarithmic 0.01..100: three quarters of the way is 10 (less the grab's width).
    const double stiffness = std::stod(panel.actions[1].value);
    CHECK(stiffness > 5);
    CHECK(stiffness < 15);

    // Once applied, a click on the same spot changes nothing and sends nothing.
    panel.state.grab_stiffness = stiffness;
    panel.frame();
    panel.click("grab_stiffness", 0.75);
    CHECK(panel.actions.size() == 2);
}

TEST_CASE("a failed run disables resume and stepping", "[controls]") {
    Panel panel;
    panel.state.running = false;
    panel.state.failure = true;
    panel.frame();
    panel.click("resume");
    panel.click("step1");
    CHECK(panel.actions.empty());
    panel.click("reset");
    panel.click("reset_confirm");
    REQUIRE(panel.actions.size() == 1);
    CHECK(panel.actions[0].kind == PanelAction::Kind::reset);
}
