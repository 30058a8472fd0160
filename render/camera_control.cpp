#include "camera_control.hpp"

#include <algorithm>
#include <cmath>

namespace hmps::render {

namespace {

// Keeps a dolly's distance positive and finite however far the wheel turns.
constexpr double shortest_distance = 1e-12, longest_distance = 1e12; // m

glm::dvec3 vec(const double v[3]) {
    return {v[0], v[1], v[2]};
}

void assign(double out[3], const glm::dvec3& v) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}

// The orbit's unit vectors, as view_transform (camera_math.cpp) builds them: from the target
// towards the eye, and the image's up.
glm::dvec3 orbit_back(const Camera& camera) {
    const double azimuth = glm::radians(camera.azimuth), elevation = glm::radians(camera.elevation);
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
}

glm::dvec3 orbit_up(const Camera& camera) {
    const double azimuth = glm::radians(camera.azimuth), elevation = glm::radians(camera.elevation);
    return {-std::sin(elevation) * std::cos(azimuth), -std::sin(elevation) * std::sin(azimuth),
            std::cos(elevation)};
}

// A look-at camera as an orbit about its target with the same eye. The orbit's up is +z
// tilted with the elevation, so a look-at camera with another up loses its roll.
void to_orbit_form(Camera& camera) {
    if (!camera.look_at) return;
    camera.look_at = false;
    camera.auto_target = false;
    const glm::dvec3 offset = vec(camera.position) - vec(camera.target);
    const double distance = glm::length(offset);
    if (!(distance > 0)) return; // no view defined: keep the angles, fit the distance
    camera.distance = distance;
    camera.azimuth = glm::degrees(std::atan2(offset.y, offset.x));
    camera.elevation =
        std::clamp(glm::degrees(std::asin(std::clamp(offset.z / distance, -1.0, 1.0))),
                   -elevation_limit_degrees, elevation_limit_degrees);
}

// An automatic camera with the distance and target the drawn view used, so that a gesture
// starts from the picture on screen.
void make_explicit(Camera& camera, const DrawnView& view) {
    to_orbit_form(camera);
    if (view.width <= 0 || view.height <= 0) return; // nothing drawn yet
    if (camera.auto_target) {
        assign(camera.target, view.transform.target);
        camera.auto_target = false;
    }
    if (camera.distance > 0) return;
    if (view.transform.orthographic) {
        // An explicit orthographic distance sets the view's half-height to distance ·
        // tan(fov / 2); the automatic one fits the half-height instead, read back from the
        // projection (its lens shift changes only the x row).
        const double half_height = 1.0 / view.transform.projection[1][1];
        camera.distance = half_height / std::tan(glm::radians(camera.field_of_view) / 2);
    } else {
        camera.distance = glm::length(view.transform.eye - view.transform.target);
    }
}

} // namespace

void orbit(Camera& camera, double dx_pixels, double dy_pixels) {
    if (!std::isfinite(dx_pixels) || !std::isfinite(dy_pixels)) return;
    to_orbit_form(camera);
    camera.azimuth = std::remainder(camera.azimuth - orbit_degrees_per_pixel * dx_pixels, 360.0);
    camera.elevation = std::clamp(camera.elevation + orbit_degrees_per_pixel * dy_pixels,
                                  -elevation_limit_degrees, elevation_limit_degrees);
}

void pan(Camera& camera, const DrawnView& view, double dx_pixels, double dy_pixels) {
    if (!std::isfinite(dx_pixels) || !std::isfinite(dy_pixels)) return;
    make_explicit(camera, view);
    if (!(camera.distance > 0) || view.height <= 0) return;
    // One pixel at the target's depth: the view's height there is 2 · distance · tan(fov / 2)
    // for both projections (view_transform), and pixels are square.
    const double metres_per_pixel =
        2 * camera.distance * std::tan(glm::radians(camera.field_of_view) / 2) / view.height;
    const glm::dvec3 back = orbit_back(camera), up = orbit_up(camera);
    const glm::dvec3 right = glm::cross(up, back);
    // The shell follows the pointer, so the target moves the other way along x; the image's y
    // runs down.
    const glm::dvec3 shift = metres_per_pixel * (-dx_pixels * right + dy_pixels * up);
    assign(camera.target, vec(camera.target) + shift);
}

void dolly(Camera& camera, const DrawnView& view, double wheel_lines) {
    if (!std::isfinite(wheel_lines)) return;
    make_explicit(camera, view);
    if (!(camera.distance > 0)) return;
    camera.distance = std::clamp(camera.distance * std::pow(dolly_factor_per_line, -wheel_lines),
                                 shortest_distance, longest_distance);
}

void centre_on(Camera& camera, const DrawnView& view, const glm::dvec3& point) {
    if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) return;
    make_explicit(camera, view);
    assign(camera.target, point);
    camera.auto_target = false;
}

} // namespace hmps::render
