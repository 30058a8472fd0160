// Picking on a flat plate seen by a known camera (SERVE.md §4.8): the ray through a pixel is
// the inverse of to_pixel through the pixel's centre, it meets the triangle under it at the
// drawn positions X + s (x - X), and the grab target lies on the plane through the grabbed
// point facing the viewer, mapped back to true coordinates.
#include "engine/solid_model.hpp"
#include "engine/solid_step.hpp"
#include "input_test_support.hpp"
#include "render/picking.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

using namespace hmps;
using namespace hmps::render;
using hmps::test::known_view;
using hmps::test::master_position;

namespace {

constexpr int width = 640, height = 360;

Camera perspective_camera() {
    Camera camera; // azimuth -60, elevation 30, automatic distance and target
    return camera;
}

Camera orthographic_camera() {
    Camera camera;
    camera.projection = render::Projection::orthographic;
    camera.azimuth = 20;
    camera.elevation = 55;
    return camera;
}

// Where the ray meets the plane z = height_z, from the ray alone.
glm::dvec3 on_plane(const Ray& ray, double height_z) {
    return ray.origin + ((height_z - ray.origin.z) / ray.direction.z) * ray.direction;
}

// The 1 m cell of the plate that holds a point (x, y) inside it, and whether a master is one of
// that cell's corners.
bool corner_of_cell(const Model& model, int master, const glm::dvec3& point) {
    const glm::dvec3 p = master_position(model.reference_position, master);
    const double cell_x = std::floor(point.x), cell_y = std::floor(point.y);
    return (p.x == cell_x || p.x == cell_x + 1) && (p.y == cell_y || p.y == cell_y + 1);
}

} // namespace

TEST_CASE("the ray through a pixel passes through that pixel's centre", "[picking]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    const FrameBand band{0.15, 0.8}; // a lens shift, as beside the overlay and colour bar
    for (const Camera& camera : {perspective_camera(), orthographic_camera()}) {
        const DrawnView view = known_view(model, state, camera, width, height, band);
        for (const glm::dvec2 pixel : {glm::dvec2(0, 0), glm::dvec2(320.25, 180.9),
                                       glm::dvec2(123.5, 301.0), glm::dvec2(639.99, 359.5)}) {
            const Ray ray = pixel_ray(view, pixel.x, pixel.y);
            CHECK(glm::length(ray.direction) == Approx(1.0).epsilon(1e-12));
            // Two points along the ray land on the centre of the pixel holding (x, y).
            for (const double along : {1.0, 25.0}) {
                const glm::dvec2 back =
                    to_pixel(view.transform, ray.origin + along * ray.direction, width, height);
                CHECK(back.x == Approx(std::floor(pixel.x) + 0.5).margin(1e-6));
                CHECK(back.y == Approx(std::floor(pixel.y) + 0.5).margin(1e-6));
            }
        }
        const Ray centre = pixel_ray(view, 0.5 * (band.left + band.right) * width, 0.5 * height);
        const glm::dvec3 forward = glm::normalize(view.transform.target - view.transform.eye);
        if (camera.projection == render::Projection::orthographic) {
            // Parallel rays along the view, starting on the eye's plane.
            CHECK(glm::dot(centre.direction, forward) == Approx(1.0).epsilon(1e-12));
            CHECK(glm::dot(centre.origin - view.transform.eye, forward) ==
                  Approx(0.0).margin(1e-9));
        } else {
            CHECK(glm::length(centre.origin - view.transform.eye) == Approx(0.0).margin(1e-12));
        }
    }
}

TEST_CASE("a pick on the flat plate hits the triangle under the pixel", "[picking]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    REQUIRE(model.surface_triangles.size() == 3 * 200);
    for (const Camera& camera : {perspective_camera(), orthographic_camera()}) {
        const DrawnView view = known_view(model, state, camera, width, height);
        // Masters well inside the plate and a point off any master.
        for (const glm::dvec3 aim :
             {master_position(model.reference_position, 60),
              master_position(model.reference_position, 34), glm::dvec3(7.3, 2.6, 0.0)}) {
            const glm::dvec2 pixel = to_pixel(view.transform, aim, width, height);
            const Ray ray = pixel_ray(view, pixel.x, pixel.y);
            const glm::dvec3 expected = on_plane(ray, 0.0);
            const std::optional<Pick> pick = pick_surface(model, state, 1.0, ray);
            REQUIRE(pick);
            // The hit triangle is half of the 1 m cell under the pixel.
            for (const int master : pick->masters)
                CHECK(corner_of_cell(model, master, expected));
            for (int c = 0; c < 3; ++c)
                CHECK(model.surface_triangles[3 * pick->triangle + c] == pick->masters[c]);
            CHECK(pick->weights[0] + pick->weights[1] + pick->weights[2] ==
                  Approx(1.0).epsilon(1e-12));
            for (const double w : pick->weights)
                CHECK(w >= -1e-12);
            glm::dvec3 weighted(0.0);
            for (int c = 0; c < 3; ++c)
                weighted += pick->weights[c] * master_position(state.position, pick->masters[c]);
            CHECK(glm::length(weighted - expected) < 1e-9);
            CHECK(glm::length(pick->drawn_point - expected) < 1e-9);
            CHECK(glm::length(ray.origin + pick->distance * ray.direction - expected) < 1e-9);
            // Within a pixel of what was aimed at (a pixel is ~4 cm at this distance).
            CHECK(glm::length(pick->drawn_point - aim) < 0.1);
        }
    }
}

TEST_CASE("a ray that meets no triangle in front of it picks nothing", "[picking]") {
    const Model model = test::render_cantilever_model();
    const State state = make_rest_state(model);
    const DrawnView view = known_view(model, state, perspective_camera(), width, height);
    // Beside the plate: the pixel of a point 3 m off its edge.
    const glm::dvec2 beside = to_pixel(view.transform, {13.0, 5.0, 0.0}, width, height);
    const Ray off_plate = pixel_ray(view, beside.x, beside.y);
    const glm::dvec3 meets = on_plane(off_plate, 0.0);
    REQUIRE((meets.x > 10.0 || meets.y > 10.0));
    CHECK_FALSE(pick_surface(model, state, 1.0, off_plate));
    // The plate behind the ray's origin: looking up from above it.
    CHECK_FALSE(pick_surface(model, state, 1.0, Ray{{5.0, 5.0, 1.0}, {0.0, 0.0, 1.0}}));
    // A ray in the plate's plane, parallel to every triangle.
    CHECK_FALSE(pick_surface(model, state, 1.0, Ray{{-1.0, 5.5, 0.0}, {1.0, 0.0, 0.0}}));
}

TEST_CASE("picking meets the drawn surface, displacements times the scale", "[picking]") {
    const Model model = test::render_cantilever_model();
    State state = make_rest_state(model);
    const double lift = 0.1; // m, every master
    for (int i = 0; i < model.masters; ++i)
        state.position[3 * i + 2] += lift;
    for (const double scale : {1.0, 5.0, 0.25}) {
        const DrawnView view =
            known_view(model, state, perspective_camera(), width, height, {}, scale);
        const glm::dvec2 pixel = to_pixel(view.transform, {4.4, 6.2, scale * lift}, width, height);
        const Ray ray = pixel_ray(view, pixel.x, pixel.y);
        const std::optional<Pick> pick = pick_surface(model, state, scale, ray);
        REQUIRE(pick);
        CHECK(pick->drawn_point.z == Approx(scale * lift).epsilon(1e-12));
        CHECK(glm::length(pick->drawn_point - on_plane(ray, scale * lift)) < 1e-9);
    }
}

TEST_CASE("the grab target lies on the plane facing the viewer, in true coordinates", "[picking]") {
    const Model model = test::render_cantilever_model();
    State state = make_rest_state(model);
    const double lift = 0.1;
    for (int i = 0; i < model.masters; ++i)
        state.position[3 * i + 2] += lift;
    const double scale = 5.0;
    for (const Camera& camera : {perspective_camera(), orthographic_camera()}) {
        const DrawnView view = known_view(model, state, camera, width, height, {}, scale);
        const glm::dvec2 pixel = to_pixel(view.transform, {5.5, 4.5, scale * lift}, width, height);
        const Ray press = pixel_ray(view, pixel.x, pixel.y);
        const std::optional<Pick> pick = pick_surface(model, state, scale, press);
        REQUIRE(pick);
        const glm::dvec3 reference = attachment_point(model.reference_position, *pick);
        const glm::dvec3 current = attachment_point(state.position, *pick);
        // Not moved yet: the target is the grabbed point itself, so the spring pulls nowhere.
        CHECK(glm::length(grab_target(view, press, pick->drawn_point, reference) - current) < 1e-9);
        // Dragged 40 px right and 25 px up.
        const Ray drag = pixel_ray(view, pixel.x + 40, pixel.y - 25);
        const glm::dvec3 target = grab_target(view, drag, pick->drawn_point, reference);
        const glm::dvec3 drawn_target = reference + scale * (target - reference);
        const glm::dvec3 forward = glm::normalize(view.transform.target - view.transform.eye);
        CHECK(glm::dot(drawn_target - pick->drawn_point, forward) == Approx(0.0).margin(1e-9));
        CHECK(glm::length(glm::cross(drawn_target - drag.origin, drag.direction)) < 1e-9);
        const glm::dvec2 seen = to_pixel(view.transform, drawn_target, width, height);
        CHECK(seen.x == Approx(std::floor(pixel.x + 40) + 0.5).margin(1e-6));
        CHECK(seen.y == Approx(std::floor(pixel.y - 25) + 0.5).margin(1e-6));
        // The true target is the drawn offset divided by the scale.
        CHECK(glm::length((target - current) - (drawn_target - pick->drawn_point) / scale) < 1e-9);
    }
}

TEST_CASE("picking a solid block meets the outer face facing the eye", "[picking]") {
    SolidSpec spec;
    spec.size[0] = 2.0;
    spec.size[1] = 1.0;
    spec.size[2] = 0.5;
    const SolidModel model = build_solid_model(spec);
    SolidState state = make_solid_rest_state(model);
    const double lift = 0.05, scale = 4.0;
    for (int i = 0; i < model.masters; ++i)
        state.position[3 * i + 2] += lift;
    for (const double elevation : {30.0, -30.0}) { // from above: the top; from below: the bottom
        Camera camera;
        camera.elevation = elevation;
        DrawnView view;
        view.transform = view_transform(camera, point_bounds(model.reference_position),
                                        static_cast<double>(width) / height);
        view.width = width;
        view.height = height;
        view.displacement_scale = scale;
        const double face_z = (elevation > 0 ? spec.size[2] : 0.0) + scale * lift;
        const glm::dvec2 pixel = to_pixel(view.transform, {1.2, 0.4, face_z}, width, height);
        const Ray ray = pixel_ray(view, pixel.x, pixel.y);
        const std::optional<Pick> pick = pick_surface(model, state, scale, ray);
        REQUIRE(pick);
        CHECK(glm::length(pick->drawn_point - on_plane(ray, face_z)) < 1e-9);
        for (const int master : pick->masters)
            CHECK(model.reference_position[3 * master + 2] == (elevation > 0 ? spec.size[2] : 0.0));
        CHECK(glm::length(attachment_point(state.position, *pick) -
                          attachment_point(model.reference_position, *pick) -
                          glm::dvec3(0, 0, lift)) < 1e-12);
    }
}

TEST_CASE("picking refuses a state or triangles that do not fit the model", "[picking]") {
    Model model = test::render_cantilever_model();
    State state = make_rest_state(model);
    const Ray down{{5.5, 5.5, 10.0}, {0.0, 0.0, -1.0}};
    REQUIRE(pick_surface(model, state, 1.0, down));
    State short_state = state;
    short_state.position.resize(3 * (model.masters - 1));
    CHECK_THROWS_AS(pick_surface(model, short_state, 1.0, down), RenderError);
    model.surface_triangles[4] = model.masters;
    CHECK_THROWS_WITH(pick_surface(model, state, 1.0, down),
                      Catch::Contains("names master " + std::to_string(model.masters)));
    model.surface_triangles.push_back(0);
    CHECK_THROWS_AS(pick_surface(model, state, 1.0, down), RenderError);
}

// Printed figures, not a test: nice ./build/hmps_tests "[.pick-timing]"
TEST_CASE("pick time on the cantilever and on a 40 401-master plate", "[.pick-timing]") {
    for (const double spacing : {1.0 / 3.0, 0.05}) {
        const ShellGeometry geometry = make_rectangle({10.0, 10.0, spacing});
        ModelSettings settings;
        settings.thickness = 0.1;
        settings.material = {1.0e6, 0.4, 1000.0};
        settings.support.assign(geometry.masters(), Support::free);
        const Model model = build_model(geometry, settings);
        const State state = make_rest_state(model);
        const DrawnView view = known_view(model, state, perspective_camera(), 1280, 720);
        int hits = 0, picks = 0;
        const auto start = std::chrono::steady_clock::now();
        const std::clock_t cpu_start = std::clock();
        for (int y = 0; y < 720; y += 24)
            for (int x = 0; x < 1280; x += 32, ++picks)
                hits += pick_surface(model, state, 1.0, pixel_ray(view, x, y)).has_value();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
        // CPU time as well: on a shared machine the wall time includes waiting for a core.
        std::printf("pick: %d masters, %zu triangles: %.4f ms wall, %.4f ms CPU per pick "
                    "(%d picks, %d hits)\n",
                    model.masters, model.surface_triangles.size() / 3, 1e3 * seconds / picks,
                    1e3 * cpu_seconds / picks, picks, hits);
    }
}
