#include "picking.hpp"

#include "offscreen_context.hpp"
#include "solid_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hmps::render {

namespace {

glm::dvec3 point(const std::vector<double>& xyz, int master) {
    const std::size_t k = 3 * static_cast<std::size_t>(master);
    return {xyz[k], xyz[k + 1], xyz[k + 2]};
}

// A ray grazing the edge shared by two triangles must not slip between them through rounding.
constexpr double edge_tolerance = 1e-12;

// The nearest of the triangles (3 masters each) at the drawn positions X + s (x - X).
std::optional<Pick> nearest_hit(const std::vector<int>& triangle_masters,
                                const std::vector<double>& reference,
                                const std::vector<double>& current, int masters,
                                double displacement_scale, const Ray& ray) {
    if (current.size() != reference.size() || reference.size() != 3 * std::size_t(masters))
        throw RenderError("picking: the state's positions do not match the model's masters");
    if (triangle_masters.size() % 3 != 0)
        throw RenderError("picking: surface_triangles is not 3 masters per triangle");
    const auto drawn = [&](int master) {
        const glm::dvec3 at_rest = point(reference, master);
        return at_rest + displacement_scale * (point(current, master) - at_rest);
    };
    std::optional<Pick> nearest;
    double nearest_distance = std::numeric_limits<double>::infinity();
    const int triangles = static_cast<int>(triangle_masters.size() / 3);
    for (int t = 0; t < triangles; ++t) {
        const int* corner = &triangle_masters[3 * static_cast<std::size_t>(t)];
        for (int c = 0; c < 3; ++c)
            if (corner[c] < 0 || corner[c] >= masters)
                throw RenderError("picking: surface triangle " + std::to_string(t) +
                                  " names master " + std::to_string(corner[c]) + " of " +
                                  std::to_string(masters));
        const glm::dvec3 a = drawn(corner[0]), b = drawn(corner[1]), c = drawn(corner[2]);
        // Möller–Trumbore: origin + t d = a + u (b - a) + v (c - a), by Cramer's rule.
        const glm::dvec3 edge1 = b - a, edge2 = c - a;
        const glm::dvec3 p = glm::cross(ray.direction, edge2);
        const double determinant = glm::dot(edge1, p);
        if (determinant == 0) continue;
        const double inverse = 1.0 / determinant;
        const glm::dvec3 s = ray.origin - a;
        const double u = glm::dot(s, p) * inverse;
        if (u < -edge_tolerance || u > 1 + edge_tolerance) continue;
        const glm::dvec3 q = glm::cross(s, edge1);
        const double v = glm::dot(ray.direction, q) * inverse;
        if (v < -edge_tolerance || u + v > 1 + edge_tolerance) continue;
        const double distance = glm::dot(edge2, q) * inverse;
        if (!(distance > 0) || !(distance < nearest_distance)) continue;
        // A ray along the triangle's plane (or a degenerate triangle) meets it nowhere
        // definite: |det| = |d · (e1 × e2)| is at most |e1 × e2|. Tested last, as it is the
        // dearest and only the few candidates get here.
        if (!(std::fabs(determinant) > 1e-12 * glm::length(glm::cross(edge1, edge2)))) continue;
        nearest_distance = distance;
        Pick pick;
        pick.triangle = t;
        pick.masters = {corner[0], corner[1], corner[2]};
        pick.weights = {1 - u - v, u, v};
        pick.distance = distance;
        pick.drawn_point = pick.weights[0] * a + pick.weights[1] * b + pick.weights[2] * c;
        nearest = pick;
    }
    return nearest;
}

} // namespace

Ray pixel_ray(const DrawnView& view, double x, double y) {
    const double width = std::max(view.width, 1), height = std::max(view.height, 1);
    const double centre_x = std::floor(x) + 0.5, centre_y = std::floor(y) + 0.5;
    // The inverse of to_pixel: normalised device coordinates, y up.
    const double ndc_x = 2 * centre_x / width - 1, ndc_y = 1 - 2 * centre_y / height;
    const glm::dmat4 unproject = glm::inverse(view.transform.projection * view.transform.view);
    const glm::dvec4 near_clip = unproject * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
    const glm::dvec4 far_clip = unproject * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
    const glm::dvec3 near_point = glm::dvec3(near_clip) / near_clip.w;
    const glm::dvec3 far_point = glm::dvec3(far_clip) / far_clip.w;
    Ray ray;
    ray.direction = glm::normalize(far_point - near_point);
    const glm::dvec3& eye = view.transform.eye;
    // Orthographic rays are parallel: start each on the eye's plane, so that "in front of the
    // eye" means the same for both projections.
    ray.origin = view.transform.orthographic
                     ? near_point - glm::dot(near_point - eye, ray.direction) * ray.direction
                     : eye;
    return ray;
}

std::optional<Pick> pick_surface(const Model& model, const State& state, double displacement_scale,
                                 const Ray& ray) {
    return nearest_hit(model.surface_triangles, model.reference_position, state.position,
                       model.masters, displacement_scale, ray);
}

std::optional<Pick> pick_surface(const SolidModel& model, const SolidState& state,
                                 double displacement_scale, const Ray& ray) {
    // The block's outer faces as the renderer draws them (solid_surface.hpp), by master. Built
    // per pick: a press, not a frame.
    const SolidBoundary boundary = solid_boundary(model);
    std::vector<int> triangle_masters(boundary.triangles.size());
    for (std::size_t k = 0; k < triangle_masters.size(); ++k)
        triangle_masters[k] = boundary.vertex_master[boundary.triangles[k]];
    return nearest_hit(triangle_masters, model.reference_position, state.position, model.masters,
                       displacement_scale, ray);
}

glm::dvec3 attachment_point(const std::vector<double>& xyz, const Pick& pick) {
    glm::dvec3 sum(0.0);
    for (int c = 0; c < 3; ++c)
        sum += pick.weights[c] * point(xyz, pick.masters[c]);
    return sum;
}

glm::dvec3 grab_target(const DrawnView& view, const Ray& ray, const glm::dvec3& drawn_point,
                       const glm::dvec3& reference_point) {
    const double scale = view.displacement_scale > 0 ? view.displacement_scale : 1.0;
    const glm::dvec3 normal = glm::normalize(view.transform.target - view.transform.eye);
    const double along = glm::dot(ray.direction, normal);
    glm::dvec3 drawn_target = drawn_point;
    // A ray of a drawn frame always points into the view (field of view < 180°); one along the
    // plane would meet it at infinity, so the point stays where it is.
    if (std::fabs(along) > 1e-12)
        drawn_target =
            ray.origin + (glm::dot(drawn_point - ray.origin, normal) / along) * ray.direction;
    return reference_point + (drawn_target - reference_point) / scale;
}

} // namespace hmps::render
