// Camera gestures (SERVE.md §4.7) against the camera math that draws the frame: orbit at
// 0.4°/px with the elevation clamped, pan by the pixel motion at the target's depth, dolly
// towards the target, centring on a point; an automatic or look-at camera takes the drawn
// view's eye and target first, so the picture does not jump.
#include "input_test_support.hpp"
#include "render/camera_control.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace hmps;
using namespace hmps::render;
using hmps::test::known_view;
using hmps::test::master_position;

namespace {

constexpr int width = 640, height = 360;

Camera with_projection(render::Projection projection) {
    Camera camera; // azimuth -60, elevation 30, automatic distance and target
    camera.projection = projection;
    return camera;
}

// Where the masters of the plate land in the frame: the picture.
std::vector<glm::dvec2> picture(const Model& model, const ViewTransform& transform) {
    std::vector<glm::dvec2> pixels;
    for (const int master : {0, 10, 60, 110, 120})
        pixels.push_back(
            to_pixel(transform, master_position(model.reference_position, master), width, height));
    return pixels;
}

void check_same_picture(const std::vector<glm::dvec2>& a, const std::vector<glm::dvec2>& b) {
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(a[k].x == Approx(b[k].x).margin(1e-6));
        CHECK(a[k].y == Approx(b[k].y).margin(1e-6));
    }
}

glm::dvec3 target_of(const Camera& camera) {
    return {camera.target[0], camera.target[1], camera.target[2]};
}

} // namespace

TEST_CASE("orbit turns the camera by 0.4 degrees per pixel", "[camera-control]") {
    Camera camera;
    orbit(camera, 10, -5);
    CHECK(camera.azimuth == Approx(-60.0 - 4.0).margin(1e-12));
    CHECK(camera.elevation == Approx(30.0 - 2.0).margin(1e-12));
    orbit(camera, -2.5, 7.5);
    CHECK(camera.azimuth == Approx(-64.0 + 1.0).margin(1e-12));
    CHECK(camera.elevation == Approx(28.0 + 3.0).margin(1e-12));
    CHECK(camera.distance == 0.0); // still the automatic fit
    CHECK(camera.auto_target);
    // Round the circle: the azimuth stays within (-180, 180].
    camera.azimuth = -170;
    orbit(camera, 50, 0);
    CHECK(camera.azimuth == Approx(170.0).margin(1e-9));
}

TEST_CASE("orbit clamps the elevation short of the poles", "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    Camera camera;
    orbit(camera, 0, 1000); // 400 degrees up
    CHECK(camera.elevation == elevation_limit_degrees);
    CHECK_NOTHROW(known_view(model, state, camera, width, height));
    orbit(camera, 0, -3000);
    CHECK(camera.elevation == -elevation_limit_degrees);
    CHECK_NOTHROW(known_view(model, state, camera, width, height));
    orbit(camera, 0, 10);
    CHECK(camera.elevation == Approx(-elevation_limit_degrees + 4.0).margin(1e-12));
}

TEST_CASE("a look-at camera orbits from the eye it had", "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    Camera camera;
    camera.look_at = true;
    const double eye[3] = {5.0 + 12.0, 5.0 - 9.0, 8.0}, target[3] = {5.0, 5.0, 0.0};
    std::copy(eye, eye + 3, camera.position);
    std::copy(target, target + 3, camera.target);
    const Camera before_camera = camera;
    const DrawnView before = known_view(model, state, camera, width, height);
    orbit(camera, 0, 0);
    CHECK_FALSE(camera.look_at);
    CHECK(camera.distance == Approx(std::sqrt(144.0 + 81.0 + 64.0)).epsilon(1e-12));
    const DrawnView after = known_view(model, state, camera, width, height);
    CHECK(glm::length(after.transform.eye - before.transform.eye) < 1e-9);
    CHECK(glm::length(after.transform.target - before.transform.target) < 1e-12);
    check_same_picture(picture(model, before.transform), picture(model, after.transform));
    const double azimuth = camera.azimuth;
    orbit(camera, 10, 0);
    CHECK(camera.azimuth == Approx(azimuth - 4.0).margin(1e-12));
    // The other gestures convert it too: a dolly from the look-at distance.
    Camera looking = before_camera;
    dolly(looking, before, -1);
    CHECK_FALSE(looking.look_at);
    CHECK(looking.distance == Approx(0.9 * std::sqrt(144.0 + 81.0 + 64.0)).epsilon(1e-12));
    CHECK(glm::length(target_of(looking) - glm::dvec3(5.0, 5.0, 0.0)) < 1e-12);
}

TEST_CASE("the first gesture on an automatic camera keeps the picture", "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    for (const render::Projection projection :
         {render::Projection::perspective, render::Projection::orthographic}) {
        Camera camera = with_projection(projection);
        const DrawnView view = known_view(model, state, camera, width, height, {0.1, 0.75});
        pan(camera, view, 0, 0);
        CHECK(camera.distance > 0);
        CHECK_FALSE(camera.auto_target);
        const DrawnView after = known_view(model, state, camera, width, height, {0.1, 0.75});
        check_same_picture(picture(model, view.transform), picture(model, after.transform));
    }
}

TEST_CASE("pan moves the target by the pixel motion at the target's depth", "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    for (const render::Projection projection :
         {render::Projection::perspective, render::Projection::orthographic}) {
        Camera camera = with_projection(projection);
        const DrawnView view = known_view(model, state, camera, width, height);
        const glm::dvec3 old_target = view.transform.target;
        const glm::dvec2 old_pixel = to_pixel(view.transform, old_target, width, height);
        const double dx = 30, dy = -12;
        pan(camera, view, dx, dy);
        const DrawnView after = known_view(model, state, camera, width, height);
        // The point that was at the target followed the pointer.
        const glm::dvec2 moved = to_pixel(after.transform, old_target, width, height);
        const double motion = std::hypot(dx, dy);
        CHECK(std::hypot(moved.x - (old_pixel.x + dx), moved.y - (old_pixel.y + dy)) <
              0.01 * motion);
        // By the size of a pixel there: the view is 2 d tan(fov / 2) high at distance d.
        const double pixel_size =
            2 * camera.distance * std::tan(glm::radians(camera.field_of_view) / 2) / height;
        const double shift = glm::length(target_of(camera) - old_target);
        CHECK(shift == Approx(motion * pixel_size).epsilon(0.01));
        // The direction of view is kept.
        CHECK(glm::length(glm::normalize(after.transform.target - after.transform.eye) -
                          glm::normalize(view.transform.target - view.transform.eye)) < 1e-12);
    }
}

TEST_CASE("dolly moves towards the target by 0.9 per wheel line", "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    Camera camera;
    const DrawnView view = known_view(model, state, camera, width, height);
    const double fitted = glm::length(view.transform.eye - view.transform.target);
    dolly(camera, view, -1); // scroll up: closer
    CHECK(camera.distance == Approx(0.9 * fitted).epsilon(1e-12));
    CHECK_FALSE(camera.auto_target);
    dolly(camera, view, -2);
    CHECK(camera.distance == Approx(0.9 * 0.9 * 0.9 * fitted).epsilon(1e-12));
    dolly(camera, view, 3); // scroll down: back out
    CHECK(camera.distance == Approx(fitted).epsilon(1e-12));
    // The plate looks bigger from closer: its corners spread apart in the frame.
    const DrawnView far_view = known_view(model, state, camera, width, height);
    dolly(camera, view, -4);
    const DrawnView near_view = known_view(model, state, camera, width, height);
    const auto spread = [&](const DrawnView& v) {
        const std::vector<glm::dvec2> p = picture(model, v.transform);
        return glm::length(p.front() - p.back());
    };
    CHECK(spread(near_view) > 1.3 * spread(far_view));
    // However far the wheel turns, the distance stays positive and finite and the view valid.
    dolly(camera, view, -1e6);
    CHECK(camera.distance > 0);
    CHECK_NOTHROW(known_view(model, state, camera, width, height));
    dolly(camera, view, 1e6);
    CHECK(std::isfinite(camera.distance));
    CHECK_NOTHROW(known_view(model, state, camera, width, height));
}

TEST_CASE("centre_on moves the target to the point and keeps distance and direction",
          "[camera-control]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    Camera camera;
    const DrawnView view = known_view(model, state, camera, width, height);
    const glm::dvec3 point(8.0, 2.0, 0.0);
    centre_on(camera, view, point);
    const DrawnView after = known_view(model, state, camera, width, height);
    CHECK(glm::length(after.transform.target - point) < 1e-12);
    CHECK(glm::length(after.transform.eye - after.transform.target) ==
          Approx(glm::length(view.transform.eye - view.transform.target)).epsilon(1e-12));
    const glm::dvec2 centre = to_pixel(after.transform, point, width, height);
    CHECK(centre.x == Approx(width / 2.0).margin(1e-6));
    CHECK(centre.y == Approx(height / 2.0).margin(1e-6));
}

TEST_CASE("gestures before any frame was drawn leave an automatic camera automatic",
          "[camera-control]") {
    Camera camera;
    const DrawnView nothing_drawn;
    pan(camera, nothing_drawn, 10, 10);
    dolly(camera, nothing_drawn, -1);
    CHECK(camera.distance == 0.0);
    CHECK(camera.auto_target);
}
