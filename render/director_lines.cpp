#include "director_lines.hpp"

#include "camera_math.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace hmps::render {

namespace {

constexpr const char* vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view_projection;
void main() { gl_Position = view_projection * vec4(position, 1.0); }
)";

constexpr const char* fragment_shader = R"(#version 330 core
uniform vec3 line_colour;
out vec4 colour;
void main() { colour = vec4(line_colour, 1.0); }
)";

} // namespace

DirectorLines::DirectorLines()
    : program_(link_program("director", vertex_shader, fragment_shader)),
      view_projection_location_(uniform_location(program_, "view_projection")),
      colour_location_(uniform_location(program_, "line_colour")),
      vertex_array_(GlKind::vertex_array) {
    bind_position_attribute(vertex_array_, buffer_);
}

int director_stride(double spacing_pixels, double min_gap_pixels) {
    if (!(spacing_pixels > 0)) return 1;
    return std::clamp(static_cast<int>(std::ceil(min_gap_pixels / spacing_pixels)), 1, 1 << 16);
}

void DirectorLines::draw(const Model& model, const State& state, int stride, double length,
                         Color colour, float width_pixels, const SceneView& view) {
    if (model.masters == 0) return;
    const Bounds reference = reference_bounds(model);
    // Lattice coordinates of a master, in spacings from the reference box's low corner.
    const auto on_stride = [&](int i) {
        for (int k = 0; k < 3; ++k) {
            const double steps =
                (model.reference_position[3 * i + k] - reference.lo[k]) / model.spacing;
            if (std::llround(steps) % stride != 0) return false;
        }
        return true;
    };
    vertices_.clear();
    for (int i = 0; i < model.masters; ++i) {
        if (stride > 1 && !on_stride(i)) continue;
        for (int k = 0; k < 3; ++k)
            vertices_.push_back(static_cast<float>(state.position[3 * i + k]));
        for (int k = 0; k < 3; ++k)
            vertices_.push_back(
                static_cast<float>(state.position[3 * i + k] + length * state.director[3 * i + k]));
    }
    buffer_.upload(vertices_.data(), vertices_.size() * sizeof(float));

    glUseProgram(program_.id());
    const glm::mat4 view_projection = view.projection * view.view;
    glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform3f(colour_location_, colour.r, colour.g, colour.b);
    glLineWidth(width_pixels);
    glBindVertexArray(vertex_array_.id());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(vertices_.size() / 3));
    glBindVertexArray(0);
    glLineWidth(1.0f);
}

} // namespace hmps::render
