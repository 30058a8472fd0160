#include "director_lines.hpp"

#include "camera_math.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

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

namespace {

// Masters of a lattice aligned with the axes (a rectangle, translated or not): every stride-th
// along each lattice direction, a regular grid of directors. Empty when the reference
// positions are not on such a lattice.
std::vector<int> lattice_choice(const Model& model, int stride) {
    const Bounds reference = reference_bounds(model);
    std::vector<int> chosen;
    for (int i = 0; i < model.masters; ++i) {
        bool on_stride = true;
        for (int k = 0; k < 3; ++k) {
            const double steps =
                (model.reference_position[3 * i + k] - reference.lo[k]) / model.spacing;
            if (std::fabs(steps - std::round(steps)) > 1e-6) return {};
            on_stride = on_stride && std::llround(steps) % stride == 0;
        }
        if (on_stride) chosen.push_back(i);
    }
    return chosen;
}

// Any other surface (curved, meshed, rotated): masters in index order, each kept unless a kept
// one lies closer than stride spacings in the reference configuration, found through a grid
// of cells that size. Evenly spread, and the same masters in every frame.
std::vector<int> spread_choice(const Model& model, int stride) {
    const double gap = 0.999 * stride * model.spacing;
    const auto reference = [&](int i) {
        return glm::dvec3(model.reference_position[3 * i], model.reference_position[3 * i + 1],
                          model.reference_position[3 * i + 2]);
    };
    const auto key = [](const glm::i64vec3& cell) {
        return (cell.x * 73856093) ^ (cell.y * 19349663) ^ (cell.z * 83492791);
    };
    std::unordered_multimap<std::int64_t, int> kept;
    std::vector<int> chosen;
    for (int i = 0; i < model.masters; ++i) {
        const glm::dvec3 p = reference(i);
        const glm::i64vec3 cell(glm::floor(p / gap));
        bool room = true;
        for (int n = 0; n < 27 && room; ++n) {
            const glm::i64vec3 neighbour = cell + glm::i64vec3(n % 3 - 1, n / 3 % 3 - 1, n / 9 - 1);
            const auto [first, last] = kept.equal_range(key(neighbour));
            for (auto it = first; it != last && room; ++it)
                room = glm::length(reference(it->second) - p) >= gap;
        }
        if (!room) continue;
        kept.emplace(key(cell), i);
        chosen.push_back(i);
    }
    return chosen;
}

} // namespace

const std::vector<int>& DirectorLines::choose(const Model& model, int stride) {
    if (stride == chosen_stride_ && model.reference_position == chosen_for_) return chosen_;
    chosen_.clear();
    if (stride == 1) {
        for (int i = 0; i < model.masters; ++i)
            chosen_.push_back(i);
    } else {
        chosen_ = lattice_choice(model, stride);
        if (chosen_.empty()) chosen_ = spread_choice(model, stride);
    }
    chosen_stride_ = stride;
    chosen_for_ = model.reference_position;
    return chosen_;
}

void DirectorLines::draw(const Model& model, const State& state, int stride, double length,
                         Color colour, float width_pixels, const SceneView& view) {
    if (model.masters == 0) return;
    vertices_.clear();
    for (const int i : choose(model, stride)) {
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
