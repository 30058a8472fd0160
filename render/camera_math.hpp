// Where the camera stands and how it projects, from a Camera and the box it has to keep in
// view. Public so that tests can check where the shell lands in an image with the same math.
#pragma once

#include "renderer.hpp"
#include "view_transform.hpp"

#include <glm/glm.hpp>

namespace hmps::render {

struct Bounds {
    glm::dvec3 lo{0.0}, hi{0.0};
    glm::dvec3 centre() const { return 0.5 * (lo + hi); }
    double largest_extent() const;
};

// Of points given as 3 coordinates each (a zero box at the origin for none).
Bounds point_bounds(const std::vector<double>& xyz);
Bounds reference_bounds(const Model& model);
Bounds current_bounds(const State& state);

// Room for the deformation, as a fraction of the largest reference extent (at least one
// spacing): the reference box grows by it along the directions in which the shell is thin
// (out of a plate's plane), scaled down along those in which it is thick. The camera and the
// ground stay still while the shell moves less than this.
inline constexpr double deformation_margin = 0.15;

// The box of an obstacle. A plane has none: it stands for its foot point under the shell's
// centre, so that the framed box reaches down to a floor (or across to a wall).
Bounds obstacle_bounds(const Obstacle& obstacle, const glm::dvec3& shell_centre);

// The box the automatic camera frames and the ground lies under: the reference box grown for
// the deformation (by at least spacing), united with the current box so that a body deforming
// further stays in view, and with the obstacles. Only the current box changes from frame to
// frame, and continuously, so a movie's camera glides rather than jumps; a shell that falls
// onto an obstacle (a drape over a sphere onto a floor) moves inside a box that holds still.
Bounds framing_bounds(const Bounds& reference, const Bounds& current, double spacing,
                      const std::vector<Obstacle>& obstacles = {});
// A shell: its reference and current boxes, its spacing and its obstacles.
Bounds framing_bounds(const Model& model, const State& state);

// aspect: the frame's width / height. The view centre moves to the middle of the band (a lens
// shift: the camera does not turn) and the automatic distance fits the framed box into it.
// Throws RenderError for a camera that defines no view (look-at eye on the target, up along the
// line of sight, field of view outside (0, 180) degrees, negative distance).
ViewTransform view_transform(const Camera& camera, const Bounds& framing, double aspect,
                             FrameBand band = {});

// Pixel coordinates of a point: x to the right from the left edge, y down from the top row,
// as in the images draw() returns.
glm::dvec2 to_pixel(const ViewTransform& transform, const glm::dvec3& point, int width, int height);

} // namespace hmps::render
