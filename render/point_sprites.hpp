// Spheres as point sprites: one vertex per sphere, shaded and depth-corrected per fragment so
// that a sphere half sunk in the surface looks like one. llvmpipe draws millions of small
// points a second, where instanced sphere meshes would cost seconds per frame.
#pragma once

#include "gl_resources.hpp"
#include "scene_view.hpp"

#include <vector>

namespace hmps::render {

struct Sprite {
    glm::vec3 centre; // m
    glm::vec3 colour; // sRGB
    float radius;     // m
};

class PointSprites {
  public:
    PointSprites();
    // Spheres smaller on screen than min_pixel_radius are drawn at that radius so that
    // markers stay visible on fine lattices. multisampled: edges are anti-aliased through
    // alpha-to-coverage, else cut at the rim.
    void draw(const std::vector<Sprite>& sprites, float min_pixel_radius, bool multisampled,
              const SceneView& view);

  private:
    GlHandle program_;
    GLint view_location_, projection_location_, up_location_, orthographic_location_;
    GLint viewport_height_location_, min_pixel_radius_location_, coverage_cut_location_;
    GlHandle vertex_array_;
    StreamingBuffer buffer_;
};

} // namespace hmps::render
