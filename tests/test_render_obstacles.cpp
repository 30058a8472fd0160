// Contact obstacles in the frame (render/obstacle_meshes.cpp, the plane ground of
// ground_grid.cpp and the framing of camera_math.cpp): the tessellation lies on the analytic
// surfaces, a sphere shows in its colour exactly where it projects, a plane is a floor seen
// from its free side only, and the automatic camera holds the obstacles and stays still while
// a sheet falls onto them.
#include "render/camera_math.hpp"
#include "render/ground_grid.hpp"
#include "render/obstacle_meshes.hpp"
#include "render/renderer.hpp"
#include "test_render_support.hpp"

#include "engine/curved_geometry.hpp"
#include "engine/mesh_geometry.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace hmps;
using namespace hmps::render;
using hmps::test::Rgb;

namespace {

constexpr int width = 480, height = 270;
const Color background{0.90f, 0.95f, 1.00f};
const Color green{0.15f, 0.75f, 0.20f}; // an obstacle colour no other layer has

Obstacle sphere_at(double x, double y, double z, double radius) {
    Obstacle o;
    o.kind = ObstacleKind::sphere;
    o.center[0] = x, o.center[1] = y, o.center[2] = z;
    o.radius = radius;
    return o;
}

Obstacle floor_at(double z) {
    Obstacle o;
    o.kind = ObstacleKind::plane;
    o.center[2] = z;
    return o;
}

// A 1 m square sheet at height z, 5 cm spacing, with the obstacles.
Model sheet_model(double z, std::vector<Obstacle> obstacles) {
    ShellGeometry geometry = make_rectangle({1.0, 1.0, 0.05});
    const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, shift[3] = {-0.5, -0.5, z};
    place(geometry, identity, shift);
    ModelSettings settings;
    settings.thickness = 0.001;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.obstacles = std::move(obstacles);
    return build_model(geometry, settings);
}

DrawOptions plain_options() {
    DrawOptions options;
    options.directors = options.ground = options.markers = false;
    options.colour_bar = options.overlay = false;
    options.background = background;
    options.obstacle_colour = green;
    options.samples = 1; // no edge pixels blended with the background
    return options;
}

bool is_green(Rgb c) {
    return c.g > c.r + 40 && c.g > c.b + 40;
}

} // namespace

TEST_CASE("obstacles are tessellated on their analytic surfaces with outward normals", "[render]") {
    Obstacle box;
    box.kind = ObstacleKind::box;
    box.center[0] = 1, box.center[1] = 2, box.center[2] = 3;
    box.half_extent[0] = 0.5, box.half_extent[1] = 0.25, box.half_extent[2] = 0.125;
    Obstacle cylinder;
    cylinder.kind = ObstacleKind::cylinder;
    cylinder.axis[0] = 0.6, cylinder.axis[1] = 0.0, cylinder.axis[2] = 0.8;
    cylinder.radius = 0.3, cylinder.half_extent[0] = 0.7;
    const Obstacle sphere = sphere_at(-1, 0, 2, 0.4);

    const auto check = [](const Obstacle& obstacle, auto on_surface) {
        const ObstacleTessellation mesh = tessellate({obstacle});
        REQUIRE(mesh.positions.size() == mesh.normals.size());
        REQUIRE_FALSE(mesh.triangles.empty());
        for (const unsigned index : mesh.triangles)
            REQUIRE(index < mesh.positions.size() / 3);
        for (std::size_t v = 0; v < mesh.positions.size(); v += 3) {
            const glm::dvec3 p(mesh.positions[v], mesh.positions[v + 1], mesh.positions[v + 2]);
            const glm::dvec3 n(mesh.normals[v], mesh.normals[v + 1], mesh.normals[v + 2]);
            REQUIRE(glm::length(n) == Approx(1.0).epsilon(1e-6));
            on_surface(p, n);
        }
    };
    check(sphere, [&](const glm::dvec3& p, const glm::dvec3& n) {
        const glm::dvec3 out = p - glm::dvec3(-1, 0, 2);
        REQUIRE(glm::length(out) == Approx(0.4).epsilon(1e-6));
        REQUIRE(glm::dot(n, out) == Approx(0.4).epsilon(1e-5));
    });
    check(box, [&](const glm::dvec3& p, const glm::dvec3& n) {
        const glm::dvec3 q = p - glm::dvec3(1, 2, 3), half(0.5, 0.25, 0.125);
        int faces = 0;
        for (int k = 0; k < 3; ++k) {
            REQUIRE(std::fabs(q[k]) <= half[k] * (1 + 1e-6));
            if (std::fabs(n[k]) > 0.5) {
                REQUIRE(q[k] * n[k] == Approx(half[k]).epsilon(1e-6));
                ++faces;
            }
        }
        REQUIRE(faces == 1);
    });
    const glm::dvec3 axis(0.6, 0.0, 0.8);
    check(cylinder, [&](const glm::dvec3& p, const glm::dvec3& n) {
        const double along = glm::dot(p, axis);
        const double across = glm::length(p - along * axis);
        REQUIRE(std::fabs(along) <= 0.7 * (1 + 1e-6));
        REQUIRE(across <= 0.3 * (1 + 1e-6));
        if (std::fabs(glm::dot(n, axis)) > 0.5) // a cap
            REQUIRE(along * glm::dot(n, axis) == Approx(0.7).epsilon(1e-6));
        else // the side
            REQUIRE(across == Approx(0.3).epsilon(1e-6));
    });
    // A plane is drawn around the framed box each frame, not tessellated.
    CHECK(tessellate({floor_at(0.0)}).triangles.empty());
}

TEST_CASE("a sphere obstacle is drawn in its colour where it projects, and nowhere else",
          "[render]") {
    // Beside the sheet, so that nothing covers it.
    const Model model = sheet_model(0.0, {sphere_at(0.2, 1.1, 0.1, 0.3)});
    const State state = make_rest_state(model);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = plain_options();
    const Camera camera;
    const Image image = renderer.draw(model, state, options, camera, nullptr);

    const ViewTransform view =
        view_transform(camera, framing_bounds(model, state), static_cast<double>(width) / height);
    const glm::dvec3 centre(0.2, 1.1, 0.1);
    // The sphere's outline: its projection is inside the box of these projected points.
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j <= 32; ++j) {
            const double phi = 2 * M_PI * i / 64, theta = M_PI * j / 32;
            const glm::dvec2 p = to_pixel(view,
                                          centre + 0.3 * glm::dvec3(std::sin(theta) * std::cos(phi),
                                                                    std::sin(theta) * std::sin(phi),
                                                                    std::cos(theta)),
                                          width, height);
            x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
            y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        }
    int inside = 0, outside = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (!is_green(test::pixel(image, x, y))) continue;
            const bool in_box =
                x + 0.5 >= x0 - 1 && x + 0.5 <= x1 + 1 && y + 0.5 >= y0 - 1 && y + 0.5 <= y1 + 1;
            (in_box ? inside : outside) += 1;
        }
    CHECK(outside == 0);
    // A disc fills pi/4 of its bounding box.
    CHECK(inside > 0.7 * (x1 - x0) * (y1 - y0));
    const glm::dvec2 middle = to_pixel(view, centre, width, height);
    CHECK(is_green(test::pixel(image, static_cast<int>(middle.x), static_cast<int>(middle.y))));
    // Lit, not flat: the lit side is brighter than the shaded one.
    int darkest = 255, brightest = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (const Rgb c = test::pixel(image, x, y); is_green(c))
                darkest = std::min(darkest, c.g), brightest = std::max(brightest, c.g);
    CHECK(brightest - darkest > 40);

    options.obstacles = false;
    CHECK(test::count_pixels(renderer.draw(model, state, options, camera, nullptr), is_green) == 0);
}

TEST_CASE("a plane obstacle is a floor seen from its free side only", "[render]") {
    const Model model = sheet_model(0.0, {floor_at(-0.5)});
    const State state = make_rest_state(model);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = plain_options();
    Camera camera;
    const auto floor_pixels = [&] {
        return test::count_pixels(renderer.draw(model, state, options, camera, nullptr), is_green);
    };
    // From above, the floor fills much of the lower half, paler towards its rim.
    CHECK(floor_pixels() > width * height / 8);
    // Its grid is drawn on it, not at the bottom of the sheet's box.
    options.ground = true;
    const Image gridded = renderer.draw(model, state, options, camera, nullptr);
    CHECK(test::count_pixels(gridded, is_green) > width * height / 8);
    options.ground = false;
    CHECK(renderer.draw(model, state, options, camera, nullptr).rgb != gridded.rgb);
    // From below the floor, the camera looks up at the sheet, not at the floor's back.
    camera.elevation = -30;
    CHECK(floor_pixels() == 0);
}

TEST_CASE("the framing holds the obstacles and stays still while a sheet falls onto them",
          "[render]") {
    const Obstacle sphere = sphere_at(0.0, 0.0, 0.0, 0.25);
    const Model model = sheet_model(0.5, {sphere, floor_at(-0.25)});
    State state = make_rest_state(model);
    const Bounds start = framing_bounds(model, state);
    // The sphere's box and the floor under the sheet's centre.
    CHECK(start.lo.x <= -0.5);
    CHECK(start.hi.x >= 0.5);
    CHECK(start.lo.z == Approx(-0.25));
    CHECK(start.hi.z >= 0.5);
    // The sheet falls 0.5 m and drapes: its box shrinks across and reaches down to the floor,
    // all inside the box the camera frames from the first frame on.
    for (int frame = 1; frame <= 5; ++frame) {
        for (int i = 0; i < model.masters; ++i) {
            const double x = model.reference_position[3 * i],
                         y = model.reference_position[3 * i + 1];
            const double rho = std::hypot(x, y), pull = 1 - 0.05 * frame * rho;
            state.position[3 * i] = pull * x, state.position[3 * i + 1] = pull * y;
            state.position[3 * i + 2] = std::max(-0.24, 0.5 - 0.1 * frame - 0.3 * frame * rho);
        }
        const Bounds now = framing_bounds(model, state);
        INFO("frame " << frame);
        CHECK(now.lo == start.lo);
        CHECK(now.hi == start.hi);
    }

    Obstacle cylinder;
    cylinder.kind = ObstacleKind::cylinder;
    cylinder.center[0] = 3;
    cylinder.axis[0] = 1, cylinder.axis[1] = 0, cylinder.axis[2] = 0;
    cylinder.radius = 0.5, cylinder.half_extent[0] = 2;
    const Bounds rod = obstacle_bounds(cylinder, glm::dvec3(0.0));
    CHECK(rod.lo.x == Approx(1.0));
    CHECK(rod.hi.x == Approx(5.0));
    CHECK(rod.lo.y == Approx(-0.5));
    CHECK(rod.hi.z == Approx(0.5));
    // A wall stands for its foot point under the shell's centre.
    Obstacle wall;
    wall.kind = ObstacleKind::plane;
    wall.center[0] = 2;
    wall.axis[0] = -1, wall.axis[1] = 0, wall.axis[2] = 0;
    const Bounds foot = obstacle_bounds(wall, glm::dvec3(0.0, 1.0, 3.0));
    CHECK(foot.lo == glm::dvec3(2.0, 1.0, 3.0));
    CHECK(foot.hi == foot.lo);

    // The ground of a floor lies on it, about the framed box, inside the camera's depth range.
    const GroundPlane ground = ground_on(floor_at(-0.25), start);
    CHECK(ground.centre.z == Approx(-0.25));
    CHECK(ground.reach > 1.0);
    CHECK(ground.seen_from(glm::dvec3(0.0, 0.0, 1.0)));
    CHECK_FALSE(ground.seen_from(glm::dvec3(0.0, 0.0, -1.0)));
}

TEST_CASE("a sphere under a shell resting on it does not show through the shell", "[render]") {
    // A cap a 0.25 mm skin off a 0.25 m sphere, at a spacing whose flat triangles cut deeper
    // than the skin: only the depth push keeps the sphere behind them.
    SphereSpec spec;
    spec.radius = 0.25025, spec.spacing = 0.025, spec.extent = 2.2; // 126 degrees from the pole
    ModelSettings settings;
    settings.thickness = 0.0005;
    settings.material = {1.0e6, 0.3, 1000.0};
    settings.obstacles = {sphere_at(0.0, 0.0, 0.0, 0.25)};
    const Model model = build_model(make_sphere_cap(spec), settings);
    const State state = make_rest_state(model);
    Renderer renderer(test::shared_render_context(), width, height);
    DrawOptions options = plain_options();
    Camera camera;
    camera.elevation = 60; // sees the sphere down to 120 degrees from the pole: all covered
    const Image image = renderer.draw(model, state, options, camera, nullptr);
    // Along the outline the sphere's polygon may peek out by a pixel past the shell's; inside
    // it, nothing may show.
    const auto near_background = [&](int x, int y) {
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
                const int u = std::clamp(x + dx, 0, width - 1),
                          v = std::clamp(y + dy, 0, height - 1);
                if (test::near(test::pixel(image, u, v), test::to_rgb(background), 0)) return true;
            }
        return false;
    };
    int outline = 0, inside = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            if (is_green(test::pixel(image, x, y))) (near_background(x, y) ? outline : inside) += 1;
    CHECK(inside == 0);
    CHECK(outline < 50);
    // From below, the sphere shows through the cap's opening.
    camera.elevation = -60;
    CHECK(test::count_pixels(renderer.draw(model, state, options, camera, nullptr), is_green) >
          500);
}
