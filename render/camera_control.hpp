// Mouse gestures on a Camera (SERVE.md §4.7): orbit, pan, dolly, centre on a point. A look-at
// camera becomes the orbit form (same eye and target) so that every gesture works on it; the
// first pan, dolly or centring turns an automatic camera (distance 0, auto_target) into the
// explicit distance and target of the drawn view, so the picture does not jump.
#pragma once

#include "drawn_view.hpp"
#include "renderer.hpp"

#include <glm/glm.hpp>

namespace hmps::render {

inline constexpr double orbit_degrees_per_pixel = 0.4;
inline constexpr double elevation_limit_degrees = 89.9;
// Distance factor per wheel line towards the user (a line away divides by it).
inline constexpr double dolly_factor_per_line = 0.9;

// Dragging right turns the shell to the right (azimuth decreases by 0.4°/px); dragging down
// tilts its top towards the viewer (elevation increases by 0.4°/px, clamped to ±89.9°).
void orbit(Camera& camera, double dx_pixels, double dy_pixels);
// The target (and the eye with it) moves in the view plane so that a point at the target's
// depth follows the pointer by (dx, dy) pixels.
void pan(Camera& camera, const DrawnView& view, double dx_pixels, double dy_pixels);
// wheel_lines < 0 (scroll up, away from the user) moves the eye towards the target: distance
// × 0.9 per line; > 0 moves it away. The distance stays positive and finite.
void dolly(Camera& camera, const DrawnView& view, double wheel_lines);
// The target moves to the point, in drawn coordinates as the camera sees them (a Pick's
// drawn_point); the distance and the direction of view stay.
void centre_on(Camera& camera, const DrawnView& view, const glm::dvec3& point);

} // namespace hmps::render
