#include "obstacle_meshes.hpp"

#include "lighting.hpp"

#include <glm/gtc/constants.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace hmps::render {

namespace {

constexpr const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view;
uniform mat4 projection;
uniform bool orthographic;
uniform float push; // m, away from the eye, depth only (see depth_push())
out vec3 world_position;
out vec3 view_normal;
void main() {
    vec4 p = view * vec4(position, 1.0);
    world_position = position;
    view_normal = mat3(view) * normal;
    gl_Position = projection * p;
    vec3 away = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(p.xyz);
    vec4 pushed = projection * vec4(p.xyz + push * away, 1.0);
    gl_Position.z = pushed.z / pushed.w * gl_Position.w;
}
)";

// Outward normals, not flipped to the viewer: the camera sees a solid from outside, and a
// flip would light the rim where interpolated normals turn away. Matte, so the direction to
// the eye does not matter.
constexpr const char* fragment_shader_main = R"(
in vec3 world_position;
in vec3 view_normal;
uniform vec3 albedo;
uniform vec3 background;
uniform vec3 fade_centre;
uniform float fade_reach; // 0: no fade
out vec4 colour;
void main() {
    vec3 n = normalize(view_normal);
    vec3 lit = shade_with(albedo, n, vec3(0.0, 0.0, 1.0), 0.0);
    if (fade_reach > 0.0) {
        float distance_out = length(world_position - fade_centre);
        lit = mix(background, lit, 1.0 - smoothstep(0.35 * fade_reach, fade_reach, distance_out));
    }
    colour = vec4(lit, 1.0);
}
)";

// Sides of the polygons that stand in for circles: the chord's sag is R (1 - cos(pi / 64)),
// about 0.1 % of the radius, and smooth normals hide the facets.
constexpr int circle_segments = 64;

glm::dvec3 vec(const double v[3]) {
    return {v[0], v[1], v[2]};
}

// Unit vectors e1, e2 completing the unit axis to a right-handed frame.
void frame_of(const glm::dvec3& axis, glm::dvec3& e1, glm::dvec3& e2) {
    const glm::dvec3 other = std::fabs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(axis, other));
    e2 = glm::cross(axis, e1);
}

struct Builder {
    ObstacleTessellation& out;
    unsigned vertex(const glm::dvec3& p, const glm::dvec3& n) {
        for (int k = 0; k < 3; ++k) {
            out.positions.push_back(static_cast<float>(p[k]));
            out.normals.push_back(static_cast<float>(n[k]));
        }
        return static_cast<unsigned>(out.positions.size() / 3 - 1);
    }
    void triangle(unsigned a, unsigned b, unsigned c) {
        out.triangles.insert(out.triangles.end(), {a, b, c});
    }
    void quad(unsigned a, unsigned b, unsigned c, unsigned d) {
        triangle(a, b, c);
        triangle(a, c, d);
    }
};

void add_sphere(Builder& b, const glm::dvec3& centre, double radius) {
    const int slices = circle_segments, stacks = circle_segments / 2;
    const unsigned first = static_cast<unsigned>(b.out.positions.size() / 3);
    for (int j = 0; j <= stacks; ++j) {
        const double theta = glm::pi<double>() * j / stacks;
        for (int i = 0; i <= slices; ++i) {
            const double phi = 2 * glm::pi<double>() * i / slices;
            const glm::dvec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                               std::cos(theta));
            b.vertex(centre + radius * n, n);
        }
    }
    const auto at = [&](int i, int j) {
        return first + static_cast<unsigned>(j * (slices + 1) + i);
    };
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i)
            b.quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
}

void add_box(Builder& b, const glm::dvec3& centre, const glm::dvec3& half) {
    for (int axis = 0; axis < 3; ++axis)
        for (const double side : {-1.0, 1.0}) {
            glm::dvec3 n(0.0);
            n[axis] = side;
            const int p = (axis + 1) % 3, q = (axis + 2) % 3;
            std::array<unsigned, 4> corners;
            for (int k = 0; k < 4; ++k) {
                glm::dvec3 offset = n * half[axis];
                offset[p] = (k == 1 || k == 2 ? 1.0 : -1.0) * half[p];
                offset[q] = (k >= 2 ? 1.0 : -1.0) * half[q];
                corners[k] = b.vertex(centre + offset, n);
            }
            b.quad(corners[0], corners[1], corners[2], corners[3]);
        }
}

void add_cylinder(Builder& b, const glm::dvec3& centre, const glm::dvec3& axis, double radius,
                  double half_length) {
    glm::dvec3 e1, e2;
    frame_of(axis, e1, e2);
    const int slices = circle_segments;
    const auto radial = [&](int i) {
        const double phi = 2 * glm::pi<double>() * i / slices;
        return std::cos(phi) * e1 + std::sin(phi) * e2;
    };
    unsigned previous_low = 0, previous_high = 0;
    for (int i = 0; i <= slices; ++i) {
        const glm::dvec3 n = radial(i);
        const unsigned low = b.vertex(centre - half_length * axis + radius * n, n);
        const unsigned high = b.vertex(centre + half_length * axis + radius * n, n);
        if (i > 0) b.quad(previous_low, low, high, previous_high);
        previous_low = low, previous_high = high;
    }
    for (const double side : {-1.0, 1.0}) {
        const glm::dvec3 n = side * axis, middle = centre + half_length * n;
        const unsigned hub = b.vertex(middle, n);
        for (int i = 0; i < slices; ++i) {
            const unsigned a = b.vertex(middle + radius * radial(i), n);
            const unsigned c = b.vertex(middle + radius * radial(i + 1), n);
            b.triangle(hub, a, c);
        }
    }
}

bool same(const Obstacle& a, const Obstacle& b) {
    for (int k = 0; k < 3; ++k)
        if (a.center[k] != b.center[k] || a.axis[k] != b.axis[k] ||
            a.half_extent[k] != b.half_extent[k])
            return false;
    return a.kind == b.kind && a.radius == b.radius;
}

bool same(const std::vector<Obstacle>& a, const std::vector<Obstacle>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same(a[i], b[i])) return false;
    return true;
}

void float_attribute(GLuint index, GLuint buffer) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
}

void static_data(GLenum target, const GlHandle& buffer, const void* data, std::size_t bytes) {
    glBindBuffer(target, buffer.id());
    glBufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
}

} // namespace

double depth_push(const std::vector<Obstacle>& obstacles, double longest_edge) {
    double push = 0;
    for (const Obstacle& o : obstacles)
        if ((o.kind == ObstacleKind::sphere || o.kind == ObstacleKind::cylinder) && o.radius > 0)
            push = std::max(push,
                            std::min(longest_edge * longest_edge / (3 * o.radius), 0.1 * o.radius));
    return push;
}

ObstacleTessellation tessellate(const std::vector<Obstacle>& obstacles) {
    ObstacleTessellation out;
    Builder b{out};
    for (const Obstacle& o : obstacles) {
        const glm::dvec3 centre = vec(o.center);
        switch (o.kind) {
        case ObstacleKind::plane:
            break; // drawn around the framed box each frame instead
        case ObstacleKind::sphere:
            if (o.radius > 0) add_sphere(b, centre, o.radius);
            break;
        case ObstacleKind::box:
            add_box(b, centre, vec(o.half_extent));
            break;
        case ObstacleKind::cylinder: {
            const glm::dvec3 axis = vec(o.axis);
            if (o.radius > 0 && glm::length(axis) > 0)
                add_cylinder(b, centre, glm::normalize(axis), o.radius, o.half_extent[0]);
            break;
        }
        }
    }
    return out;
}

ObstacleMeshes::ObstacleMeshes()
    : program_(link_program(
          "obstacle", vertex_shader,
          (std::string("#version 330 core\n") + lighting_glsl + fragment_shader_main).c_str())),
      view_location_(uniform_location(program_, "view")),
      projection_location_(uniform_location(program_, "projection")),
      up_location_(uniform_location(program_, "up_in_view")),
      orthographic_location_(uniform_location(program_, "orthographic")),
      push_location_(uniform_location(program_, "push")),
      albedo_location_(uniform_location(program_, "albedo")),
      background_location_(uniform_location(program_, "background")),
      fade_centre_location_(uniform_location(program_, "fade_centre")),
      fade_reach_location_(uniform_location(program_, "fade_reach")),
      mesh_array_(GlKind::vertex_array), mesh_positions_(GlKind::buffer),
      mesh_normals_(GlKind::buffer), mesh_indices_(GlKind::buffer),
      plane_array_(GlKind::vertex_array) {
    glBindVertexArray(mesh_array_.id());
    float_attribute(0, mesh_positions_.id());
    float_attribute(1, mesh_normals_.id());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_indices_.id());
    glBindVertexArray(plane_array_.id());
    float_attribute(0, plane_positions_.id());
    float_attribute(1, plane_normals_.id());
    glBindVertexArray(0);
}

void ObstacleMeshes::draw(const std::vector<Obstacle>& obstacles, double push,
                          const std::vector<GroundPlane>& planes, Color colour, Color background,
                          const glm::dvec3& eye, const SceneView& view) {
    if (obstacles.empty()) return;
    if (!same(obstacles, tessellated_)) {
        const ObstacleTessellation mesh = tessellate(obstacles);
        static_data(GL_ARRAY_BUFFER, mesh_positions_, mesh.positions.data(),
                    mesh.positions.size() * sizeof(float));
        static_data(GL_ARRAY_BUFFER, mesh_normals_, mesh.normals.data(),
                    mesh.normals.size() * sizeof(float));
        static_data(GL_ELEMENT_ARRAY_BUFFER, mesh_indices_, mesh.triangles.data(),
                    mesh.triangles.size() * sizeof(unsigned));
        mesh_index_count_ = static_cast<GLsizei>(mesh.triangles.size());
        tessellated_ = obstacles;
    }

    glUseProgram(program_.id());
    glUniformMatrix4fv(view_location_, 1, GL_FALSE, glm::value_ptr(view.view));
    glUniformMatrix4fv(projection_location_, 1, GL_FALSE, glm::value_ptr(view.projection));
    glUniform3fv(up_location_, 1, glm::value_ptr(view.up_in_view));
    glUniform1i(orthographic_location_, view.orthographic);
    glUniform1f(push_location_, static_cast<float>(push));
    glUniform3f(albedo_location_, colour.r, colour.g, colour.b);
    glUniform3f(background_location_, background.r, background.g, background.b);
    glUniform1f(fade_reach_location_, 0.0f);
    if (mesh_index_count_ > 0) {
        glBindVertexArray(mesh_array_.id());
        glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
    }

    // Half way to the background: a floor is a large part of the frame, and paler it leaves
    // the shell and the solid obstacles standing out.
    const glm::vec3 ground = 0.5f * (glm::vec3(colour.r, colour.g, colour.b) +
                                     glm::vec3(background.r, background.g, background.b));
    glUniform3fv(albedo_location_, 1, glm::value_ptr(ground));
    glUniform1f(push_location_, 0.0f); // flat: a shell on it is a skin off everywhere
    glBindVertexArray(plane_array_.id());
    for (const GroundPlane& plane : planes) {
        if (!(plane.reach > 0) || !plane.seen_from(eye)) continue;
        std::array<float, 12> corners, normals;
        for (int k = 0; k < 4; ++k) {
            const glm::dvec3 corner = plane.corner(k);
            for (int c = 0; c < 3; ++c) {
                corners[3 * k + c] = static_cast<float>(corner[c]);
                normals[3 * k + c] = static_cast<float>(plane.normal[c]);
            }
        }
        plane_positions_.upload(corners.data(), sizeof(corners));
        plane_normals_.upload(normals.data(), sizeof(normals));
        const glm::vec3 centre(plane.centre);
        glUniform3fv(fade_centre_location_, 1, glm::value_ptr(centre));
        glUniform1f(fade_reach_location_, static_cast<float>(plane.reach));
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    glBindVertexArray(0);
}

} // namespace hmps::render
