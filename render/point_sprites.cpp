#include "point_sprites.hpp"

#include "lighting.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <cstddef>
#include <string>

namespace hmps::render {

namespace {

constexpr const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 centre;
layout(location = 1) in vec3 colour;
layout(location = 2) in float radius;
uniform mat4 view;
uniform mat4 projection;
uniform float viewport_height;
uniform float min_pixel_radius;
out vec3 sphere_centre;
out vec3 sphere_colour;
out float sphere_radius;
out float pixel_radius;
void main() {
    vec4 p = view * vec4(centre, 1.0);
    gl_Position = projection * p;
    // projection[1][1] / w: the projected size of one metre, in half viewport heights.
    float projected = radius * projection[1][1] * 0.5 * viewport_height / gl_Position.w;
    // Point sprites stop at 255 pixels across.
    pixel_radius = clamp(projected, min_pixel_radius, 126.0);
    sphere_radius = radius * pixel_radius / max(projected, 1e-6);
    sphere_centre = p.xyz;
    sphere_colour = colour;
    gl_PointSize = 2.0 * pixel_radius + 1.0; // a pixel of room for the anti-aliased rim
}
)";

constexpr const char* fragment_shader_main = R"(
in vec3 sphere_centre;
in vec3 sphere_colour;
in float sphere_radius;
in float pixel_radius;
uniform mat4 projection;
uniform bool orthographic;
uniform float coverage_cut;
out vec4 colour;
void main() {
    vec2 q = (gl_PointCoord * 2.0 - 1.0) * (pixel_radius + 0.5) / pixel_radius;
    q.y = -q.y; // point coordinates run down the screen
    float r2 = dot(q, q);
    float coverage = clamp((1.0 - sqrt(r2)) * pixel_radius + 0.5, 0.0, 1.0);
    if (coverage <= coverage_cut) discard;
    vec3 n = vec3(q, sqrt(max(1.0 - r2, 0.0)));
    vec3 p = sphere_centre + sphere_radius * n;
    // Depth as if the sphere sat a radius nearer the viewer: a marker centred on the surface
    // shows whole instead of cut by it, yet hides behind anything farther in front.
    vec4 clip = projection * vec4(p + vec3(0.0, 0.0, sphere_radius), 1.0);
    gl_FragDepth = 0.5 + 0.5 * clip.z / clip.w;
    vec3 to_eye = orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-p);
    colour = vec4(shade(sphere_colour, n, to_eye), coverage);
}
)";

} // namespace

PointSprites::PointSprites()
    : program_(link_program(
          "point sprite", vertex_shader,
          (std::string("#version 330 core\n") + lighting_glsl + fragment_shader_main).c_str())),
      view_location_(uniform_location(program_, "view")),
      projection_location_(uniform_location(program_, "projection")),
      up_location_(uniform_location(program_, "up_in_view")),
      orthographic_location_(uniform_location(program_, "orthographic")),
      viewport_height_location_(uniform_location(program_, "viewport_height")),
      min_pixel_radius_location_(uniform_location(program_, "min_pixel_radius")),
      coverage_cut_location_(uniform_location(program_, "coverage_cut")),
      vertex_array_(GlKind::vertex_array) {
    glBindVertexArray(vertex_array_.id());
    glBindBuffer(GL_ARRAY_BUFFER, buffer_.id());
    const auto field = [](GLuint index, int components, std::size_t offset) {
        glEnableVertexAttribArray(index);
        glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, sizeof(Sprite),
                              reinterpret_cast<const void*>(offset));
    };
    field(0, 3, offsetof(Sprite, centre));
    field(1, 3, offsetof(Sprite, colour));
    field(2, 1, offsetof(Sprite, radius));
    glBindVertexArray(0);
}

void PointSprites::draw(const std::vector<Sprite>& sprites, float min_pixel_radius,
                        bool multisampled, const SceneView& view) {
    if (sprites.empty()) return;
    buffer_.upload(sprites.data(), sprites.size() * sizeof(Sprite));

    glUseProgram(program_.id());
    glUniformMatrix4fv(view_location_, 1, GL_FALSE, glm::value_ptr(view.view));
    glUniformMatrix4fv(projection_location_, 1, GL_FALSE, glm::value_ptr(view.projection));
    glUniform3fv(up_location_, 1, glm::value_ptr(view.up_in_view));
    glUniform1i(orthographic_location_, view.orthographic);
    glUniform1f(viewport_height_location_, static_cast<float>(view.height));
    glUniform1f(min_pixel_radius_location_, min_pixel_radius);
    glUniform1f(coverage_cut_location_, multisampled ? 0.0f : 0.5f);

    glEnable(GL_PROGRAM_POINT_SIZE);
    if (multisampled) glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glBindVertexArray(vertex_array_.id());
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(sprites.size()));
    glBindVertexArray(0);
    glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glDisable(GL_PROGRAM_POINT_SIZE);
}

} // namespace hmps::render
