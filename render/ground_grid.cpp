#include "ground_grid.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace hmps::render {

namespace {

constexpr const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
out vec2 ground_xy;
void main() {
    ground_xy = position.xy;
    gl_Position = view_projection * vec4(position, 1.0);
}
)";

constexpr const char* fragment_shader = R"(#version 330 core
in vec2 ground_xy;
uniform vec2 centre;
uniform float reach;
uniform float spacing;
uniform vec4 footprint; // the shell's x-y box: lo.x, lo.y, hi.x, hi.y
uniform float softness;
uniform vec3 line_colour;
out vec4 colour;

// 1 on a grid line about a pixel wide, 0 between lines; lines closer together than a few
// pixels fade out instead of turning into moire.
float grid(float cell) {
    vec2 c = ground_xy / cell;
    vec2 width = fwidth(c);
    vec2 d = abs(fract(c - 0.5) - 0.5) / width;
    float line = 1.0 - clamp(min(d.x, d.y), 0.0, 1.0);
    return line * (1.0 - smoothstep(0.08, 0.16, max(width.x, width.y)));
}

void main() {
    float fade = 1.0 - smoothstep(0.35 * reach, reach, length(ground_xy - centre));
    float line = max(0.18 * grid(spacing), 0.4 * grid(5.0 * spacing)) * fade;
    vec2 half_size = 0.5 * (footprint.zw - footprint.xy);
    vec2 q = abs(ground_xy - 0.5 * (footprint.xy + footprint.zw)) - half_size;
    float outside = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0); // signed distance to the box
    float shadow = 0.14 * (1.0 - smoothstep(-softness, softness, outside)) * fade;
    float alpha = line + (1.0 - line) * shadow;
    if (alpha < 1.0 / 512.0) discard; // most of the plane: spares the blend of every sample
    colour = vec4(line * line_colour, alpha); // premultiplied: the line over the (black) shadow
}
)";

double round_spacing(double approximate) {
    const double decade = std::pow(10.0, std::floor(std::log10(approximate)));
    for (const double step : {1.0, 2.0, 5.0})
        if (step * decade >= approximate * 0.75) return step * decade;
    return 10.0 * decade;
}

} // namespace

double ground_height(const Bounds& framing) {
    return framing.lo.z;
}

GroundGrid::GroundGrid()
    : program_(link_program("ground", vertex_shader, fragment_shader)),
      view_projection_location_(uniform_location(program_, "view_projection")),
      centre_location_(uniform_location(program_, "centre")),
      reach_location_(uniform_location(program_, "reach")),
      spacing_location_(uniform_location(program_, "spacing")),
      footprint_location_(uniform_location(program_, "footprint")),
      softness_location_(uniform_location(program_, "softness")),
      line_colour_location_(uniform_location(program_, "line_colour")),
      vertex_array_(GlKind::vertex_array) {
    bind_position_attribute(vertex_array_, buffer_);
}

void GroundGrid::draw(const Bounds& framing, const Bounds& shell, const glm::dvec3& eye,
                      Color background, const SceneView& view) {
    const glm::dvec3 extent = framing.hi - framing.lo;
    const double plan = std::max(extent.x, extent.y);
    // Seen from below, the ground would veil the shell.
    if (!(plan > 0) || eye.z <= ground_height(framing)) return;
    const glm::dvec3 centre = framing.centre();
    // The camera's depth range covers three framing radii (camera_math.cpp); this stays inside.
    const double reach = 1.5 * plan;
    const float z = static_cast<float>(ground_height(framing));
    const float x0 = static_cast<float>(centre.x - reach),
                x1 = static_cast<float>(centre.x + reach);
    const float y0 = static_cast<float>(centre.y - reach),
                y1 = static_cast<float>(centre.y + reach);
    const std::array<float, 12> quad{x0, y0, z, x1, y0, z, x0, y1, z, x1, y1, z};
    buffer_.upload(quad.data(), sizeof(quad));

    glUseProgram(program_.id());
    const glm::mat4 view_projection = view.projection * view.view;
    glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform2f(centre_location_, static_cast<float>(centre.x), static_cast<float>(centre.y));
    glUniform1f(reach_location_, static_cast<float>(reach));
    glUniform1f(spacing_location_, static_cast<float>(round_spacing(plan / 12)));
    glUniform4f(footprint_location_, static_cast<float>(shell.lo.x), static_cast<float>(shell.lo.y),
                static_cast<float>(shell.hi.x), static_cast<float>(shell.hi.y));
    glUniform1f(softness_location_, static_cast<float>(0.06 * plan));
    const float luminance =
        0.2126f * background.r + 0.7152f * background.g + 0.0722f * background.b;
    const float line = luminance > 0.5f ? 0.0f : 1.0f;
    glUniform3f(line_colour_location_, line, line, line);

    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glBindVertexArray(vertex_array_.id());
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

} // namespace hmps::render
