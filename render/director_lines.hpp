// Directors as line segments from the masters' current positions along their current
// directors, so they turn with the shell's cross-sections, not with its mid-surface. On a fine
// lattice only every stride-th master along each lattice direction carries one (on a curved or
// meshed surface, masters about stride spacings apart): a director per pixel is a grey smear,
// not a picture of the rotations.
#pragma once

#include "gl_resources.hpp"
#include "renderer.hpp"
#include "scene_view.hpp"

#include <vector>

namespace hmps::render {

class DirectorLines {
  public:
    DirectorLines();
    void draw(const Model& model, const State& state, int stride, double length, Color colour,
              float width_pixels, const SceneView& view);

  private:
    // The masters that carry a director at this stride; kept while model and stride stay.
    const std::vector<int>& choose(const Model& model, int stride);

    GlHandle program_;
    GLint view_projection_location_, colour_location_;
    GlHandle vertex_array_;
    StreamingBuffer buffer_;
    std::vector<float> vertices_; // two end points per director
    std::vector<int> chosen_;
    int chosen_stride_ = 0;
    std::vector<double> chosen_for_; // reference positions the choice was made for
};

// The smallest stride that puts drawn directors at least min_gap pixels apart, given the
// lattice spacing's size on screen.
int director_stride(double spacing_pixels, double min_gap_pixels);

} // namespace hmps::render
