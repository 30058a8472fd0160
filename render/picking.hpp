// What lies under a pixel of a drawn frame: the ray through it, the drawn surface triangle it
// meets first, and where a grabbed point is dragged to (SERVE.md §4.8). Everything is computed
// from the DrawnView of the frame the user saw, so a press picks what was on screen.
#pragma once

#include "drawn_view.hpp"

#include "engine/model.hpp"
#include "engine/solid_model.hpp"
#include "engine/solid_step.hpp"
#include "engine/state.hpp"

#include <glm/glm.hpp>

#include <array>
#include <optional>
#include <vector>

namespace hmps::render {

struct Ray {
    glm::dvec3 origin, direction; // direction of unit length; origin on the eye's plane
};

// The ray through the centre of the pixel that holds frame point (x, y) (x right from the left
// edge, y down from the top row, as to_pixel gives), from the inverse of the drawn frame's
// projection × view: from the eye (perspective) or from the eye's plane (orthographic).
Ray pixel_ray(const DrawnView& view, double x, double y);

struct Pick {
    int triangle = -1;               // index into model.surface_triangles / 3
    std::array<int, 3> masters{};    // the triangle's masters i, j, k
    std::array<double, 3> weights{}; // barycentric (w_i, w_j, w_k), summing to 1
    double distance = 0;             // along the ray from its origin
    glm::dvec3 drawn_point{0.0};     // Σ w (X + s (x − X)) = origin + distance · direction
};

// The nearest surface triangle in front of the ray's origin (Möller–Trumbore), at the DRAWN
// positions X + s (x − X) with s = displacement_scale; nullopt when the ray meets none.
std::optional<Pick> pick_surface(const Model& model, const State& state, double displacement_scale,
                                 const Ray& ray);
// A solid block: its outer faces as drawn (Pick::triangle counts the boundary's triangles,
// render/solid_surface.hpp's solid_boundary order).
std::optional<Pick> pick_surface(const SolidModel& model, const SolidState& state,
                                 double displacement_scale, const Ray& ray);

// Σ w p over the pick's three masters: with a model's reference_position the grabbed point's
// reference position X_a (for grab_target), with a state's positions its true position x_a.
glm::dvec3 attachment_point(const std::vector<double>& xyz, const Pick& pick);

// Where a ray meets the plane through drawn_point perpendicular to the view direction
// (eye → target), mapped from drawn to true coordinates: X_a + (t_drawn − X_a) / s, with
// X_a = reference_point (the grabbed point's reference position) and s the view's
// displacement scale.
glm::dvec3 grab_target(const DrawnView& view, const Ray& ray, const glm::dvec3& drawn_point,
                       const glm::dvec3& reference_point);

} // namespace hmps::render
