// The input router (SERVE.md §4.5): the owner of a gesture is chosen at the press — an ImGui
// window of the frame the user saw, a Shift grab, else the camera — and kept to that button's
// release; hover moves always reach ImGui, presses of the camera or a grab never do; double
// clicks centre; keys go to ImGui when it wants them, else they are shortcuts.
#include "app/input_router.hpp"
#include "input_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace hmps;
using namespace hmps::render;
using hmps::serve::InputRouter;
using hmps::serve::Owner;
using hmps::serve::RouterOutput;

namespace {

constexpr int width = 640, height = 360;
using Kind = InputEvent::Kind;

// The plate's view with a controls window on the right, as the frame the user saw.
struct Fixture {
    Model model = test::render_cantilever_model();
    State state = make_rest_state(model);
    Camera camera;
    DrawnView view;
    InputRouter router;
    Fixture() {
        view = test::known_view(model, state, camera, width, height, {0.0, 0.75});
        view.input_windows = {{480, 0, 640, 200}};
    }
    RouterOutput route(const std::vector<InputEvent>& events, bool wants_keyboard = false,
                       double now = 0) {
        return router.route(events, view, camera, wants_keyboard, now);
    }
};

InputEvent pointer(Kind kind, double x, double y, int button = 0, int modifiers = 0) {
    InputEvent event;
    event.kind = kind;
    event.x = x;
    event.y = y;
    event.button = button;
    event.modifiers = modifiers;
    return event;
}

InputEvent move(double x, double y) {
    return pointer(Kind::move, x, y);
}
InputEvent down(double x, double y, int button = 0, int modifiers = 0) {
    return pointer(Kind::down, x, y, button, modifiers);
}
InputEvent up(double x, double y, int button = 0, int modifiers = 0) {
    return pointer(Kind::up, x, y, button, modifiers);
}
InputEvent wheel(double x, double y, double lines) {
    InputEvent event = pointer(Kind::wheel, x, y);
    event.wheel = lines;
    return event;
}
InputEvent key(Key k, bool pressed) {
    InputEvent event;
    event.kind = Kind::key;
    event.key = k;
    event.key_down = pressed;
    return event;
}
InputEvent character(unsigned codepoint) {
    InputEvent event;
    event.kind = Kind::character;
    event.codepoint = codepoint;
    return event;
}

int count(const RouterOutput& out, Kind kind) {
    return static_cast<int>(std::count_if(out.to_imgui.begin(), out.to_imgui.end(),
                                          [&](const InputEvent& e) { return e.kind == kind; }));
}

bool same_ray(const Ray& a, const Ray& b) {
    return glm::length(a.origin - b.origin) < 1e-12 &&
           glm::length(a.direction - b.direction) < 1e-12;
}

glm::dvec3 target_of(const Camera& camera) {
    return {camera.target[0], camera.target[1], camera.target[2]};
}

} // namespace

TEST_CASE("a press on an ImGui window belongs to ImGui until its release, even outside",
          "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({move(500, 50), down(500, 50)});
    CHECK(f.router.owner(0) == Owner::imgui);
    CHECK(count(out, Kind::move) == 1);
    REQUIRE(count(out, Kind::down) == 1);
    // Dragging a slider out of the window: ImGui keeps it, the camera does not move.
    out = f.route({move(300, 250), move(100, 300)});
    CHECK(count(out, Kind::move) == 2);
    CHECK_FALSE(out.camera_changed);
    CHECK(f.camera.azimuth == -60.0);
    CHECK(f.router.owner(0) == Owner::imgui);
    out = f.route({up(100, 300)});
    CHECK(count(out, Kind::up) == 1);
    CHECK(f.router.owner(0) == Owner::none);
}

TEST_CASE("a left drag elsewhere orbits the camera by 0.4 degrees per pixel", "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({down(200, 150)});
    CHECK(f.router.owner(0) == Owner::camera);
    CHECK(out.to_imgui.empty()); // ImGui never sees the camera's press
    out = f.route({move(210, 145), move(225, 140)});
    CHECK(out.camera_changed);
    CHECK(count(out, Kind::move) == 2); // hover still reaches ImGui
    CHECK(f.camera.azimuth == Approx(-60.0 - 0.4 * 25).margin(1e-12));
    CHECK(f.camera.elevation == Approx(30.0 - 0.4 * 10).margin(1e-12));
    // Across the window edge the drag stays the camera's, and so does its release.
    out = f.route({move(485, 140), up(485, 140)});
    CHECK(f.camera.azimuth == Approx(-60.0 - 0.4 * 285).margin(1e-12));
    CHECK(count(out, Kind::up) == 0);
    CHECK(f.router.owner(0) == Owner::none);
    // A release's own motion counts too.
    f.route({down(100, 100)});
    f.route({up(110, 100)});
    CHECK(f.camera.azimuth == Approx(-60.0 - 0.4 * 295).margin(1e-12));
}

TEST_CASE("Shift and a left press grab; the grab follows the pointer to its release",
          "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({down(200, 150, 0, Modifier::shift)});
    CHECK(f.router.owner(0) == Owner::grab);
    REQUIRE(out.grab_press);
    CHECK(same_ray(*out.grab_press, pixel_ray(f.view, 200, 150)));
    CHECK(out.to_imgui.empty());
    out = f.route({move(205, 150), move(230, 160)});
    REQUIRE(out.grab_move);
    CHECK(same_ray(*out.grab_move, pixel_ray(f.view, 230, 160)));
    CHECK_FALSE(out.camera_changed);
    CHECK(f.camera.azimuth == -60.0);
    // Releasing Shift mid-drag does not change the owner.
    out = f.route({pointer(Kind::move, 240, 160), up(240, 160)});
    CHECK(out.grab_release);
    REQUIRE(out.grab_move);
    CHECK(same_ray(*out.grab_move, pixel_ray(f.view, 240, 160)));
    CHECK(count(out, Kind::up) == 0);
    CHECK(f.router.owner(0) == Owner::none);
}

TEST_CASE("a grab that missed the shell owns nothing until its release", "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({down(20, 20, 0, Modifier::shift)});
    REQUIRE(out.grab_press);
    f.router.grab_failed();
    CHECK(f.router.owner(0) == Owner::none);
    out = f.route({move(60, 40), up(60, 40)});
    CHECK_FALSE(out.grab_move);
    CHECK_FALSE(out.grab_release);
    CHECK_FALSE(out.camera_changed);
    CHECK(f.camera.azimuth == -60.0);
    CHECK(count(out, Kind::up) == 0);
    // The next press is an ordinary one.
    f.route({down(60, 40)});
    CHECK(f.router.owner(0) == Owner::camera);
}

TEST_CASE("Shift over a window is ImGui's, and Ctrl, right or middle drags pan", "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({down(600, 100, 0, Modifier::shift), up(600, 100)});
    CHECK_FALSE(out.grab_press);
    CHECK(count(out, Kind::down) == 1);
    CHECK(count(out, Kind::up) == 1);
    struct Case {
        int button, modifiers;
    };
    for (const Case c : {Case{1, 0}, Case{2, 0}, Case{0, Modifier::ctrl}}) {
        Fixture g;
        g.route({down(200, 150, c.button, c.modifiers)});
        CHECK(g.router.owner(c.button) == Owner::camera);
        out = g.route({move(220, 150), up(220, 150, c.button, c.modifiers)});
        CHECK(out.camera_changed);
        CHECK(g.camera.azimuth == -60.0); // no orbit
        const double moved = glm::length(target_of(g.camera) - g.view.transform.target);
        const double pixel =
            2 * g.camera.distance * std::tan(glm::radians(g.camera.field_of_view) / 2) / height;
        CHECK(moved == Approx(20 * pixel).epsilon(1e-9));
    }
}

TEST_CASE("the wheel dollies the camera, or scrolls the window it is over", "[input-router]") {
    Fixture f;
    const double fitted = glm::length(f.view.transform.eye - f.view.transform.target);
    RouterOutput out = f.route({wheel(200, 150, -1)});
    CHECK(out.camera_changed);
    CHECK(f.camera.distance == Approx(0.9 * fitted).epsilon(1e-12));
    CHECK(out.to_imgui.empty());
    out = f.route({wheel(600, 50, -1)});
    CHECK_FALSE(out.camera_changed);
    CHECK(f.camera.distance == Approx(0.9 * fitted).epsilon(1e-12));
    CHECK(count(out, Kind::wheel) == 1);
}

TEST_CASE("a double click within 0.3 s and 4 px centres on the shell", "[input-router]") {
    {
        Fixture f;
        RouterOutput out = f.route({down(200, 150), up(200, 150)}, false, 10.0);
        CHECK_FALSE(out.centre_on);
        out = f.route({down(202, 152), up(202, 152)}, false, 10.25);
        REQUIRE(out.centre_on);
        CHECK(same_ray(*out.centre_on, pixel_ray(f.view, 202, 152)));
        // A third click starts a new pair.
        out = f.route({down(202, 152), up(202, 152)}, false, 10.4);
        CHECK_FALSE(out.centre_on);
    }
    {
        Fixture f; // both clicks in one batch
        const RouterOutput out =
            f.route({down(200, 150), up(200, 150), down(200, 150), up(200, 150)});
        CHECK(out.centre_on);
    }
    {
        Fixture f; // too slow
        f.route({down(200, 150), up(200, 150)}, false, 10.0);
        CHECK_FALSE(f.route({down(200, 150), up(200, 150)}, false, 10.35).centre_on);
    }
    {
        Fixture f; // too far
        f.route({down(200, 150), up(200, 150)}, false, 10.0);
        CHECK_FALSE(f.route({down(204, 153), up(204, 153)}, false, 10.1).centre_on);
    }
    {
        Fixture f; // on a window
        f.route({down(500, 50), up(500, 50)}, false, 10.0);
        const RouterOutput out = f.route({down(500, 50), up(500, 50)}, false, 10.1);
        CHECK_FALSE(out.centre_on);
        CHECK(count(out, Kind::down) == 1);
    }
}

TEST_CASE("a press and its release in one batch both reach their owner", "[input-router]") {
    Fixture f;
    RouterOutput out = f.route({move(500, 60), down(500, 60), up(500, 60)});
    REQUIRE(out.to_imgui.size() == 3);
    CHECK(out.to_imgui[1].kind == Kind::down);
    CHECK(out.to_imgui[2].kind == Kind::up);
    CHECK(f.router.owner(0) == Owner::none);
    out = f.route({down(100, 60, 0, Modifier::shift), move(120, 60), up(120, 60)});
    CHECK(out.grab_press);
    CHECK(out.grab_move);
    CHECK(out.grab_release);
    CHECK(count(out, Kind::down) == 0);
}

TEST_CASE("a release goes to the owner of its own button", "[input-router]") {
    Fixture f;
    f.route({down(200, 150)});                      // left: camera
    RouterOutput out = f.route({down(500, 50, 1)}); // right on the window: ImGui
    CHECK(f.router.owner(0) == Owner::camera);
    CHECK(f.router.owner(1) == Owner::imgui);
    CHECK(count(out, Kind::down) == 1);
    out = f.route({up(500, 50, 0)}); // the camera's, over the window
    CHECK(count(out, Kind::up) == 0);
    out = f.route({up(300, 300, 1)}); // ImGui's, outside the window
    REQUIRE(count(out, Kind::up) == 1);
    CHECK(out.to_imgui.back().button == 1);
    // A release nobody pressed reaches nobody.
    out = f.route({up(500, 50, 2)});
    CHECK(out.to_imgui.empty());
}

TEST_CASE("keys go to ImGui when it wants them, else they are shortcuts", "[input-router]") {
    Fixture f;
    RouterOutput out =
        f.route({key(Key::space, true), key(Key::space, true), key(Key::space, false),
                 character(' '), character('.'), character('r'), character('F'), character('x')});
    CHECK(out.to_imgui.empty());
    CHECK(out.keyboard_shortcuts == std::vector<int>{' ', '.', 'r', 'f'}); // repeat fires once
    CHECK(out.keyboard_shortcut == 'f');
    out = f.route({key(Key::backspace, true), character('5')}, true);
    CHECK(count(out, Kind::key) == 1);
    CHECK(count(out, Kind::character) == 1);
    CHECK(out.keyboard_shortcuts.empty());
    // ImGui let go of the keyboard (Enter ended the edit): the key it saw go down comes up there.
    out = f.route({key(Key::backspace, false), key(Key::space, true)}, false);
    CHECK(count(out, Kind::key) == 1);
    CHECK(out.keyboard_shortcuts == std::vector<int>{' '});
}

TEST_CASE("release_all lets go of what a departed client held", "[input-router]") {
    Fixture f;
    f.route({down(500, 50, 0), key(Key::c, true)}, true);
    f.route({down(200, 150, 1)});
    RouterOutput out = f.router.release_all();
    REQUIRE(count(out, Kind::up) == 1);
    CHECK(out.to_imgui[0].button == 0);
    REQUIRE(count(out, Kind::key) == 1);
    CHECK_FALSE(out.to_imgui[1].key_down);
    CHECK(out.to_imgui[1].key == Key::c);
    CHECK_FALSE(out.grab_release);
    for (int button = 0; button < 3; ++button)
        CHECK(f.router.owner(button) == Owner::none);
    f.route({down(200, 150, 0, Modifier::shift)});
    out = f.router.release_all();
    CHECK(out.grab_release);
    CHECK(out.to_imgui.empty());
    // Ups after the client is gone reach nobody.
    CHECK(f.route({up(200, 150, 0)}).to_imgui.empty());
}
