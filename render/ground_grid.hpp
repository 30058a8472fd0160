// A ground plane under the shell: anti-aliased grid lines at a round spacing (1, 2 or 5 times a
// power of ten metres, major lines every fifth), a soft shadow under the shell's current
// footprint, all fading out with distance so that the plane has no hard edge.
#pragma once

#include "camera_math.hpp"
#include "gl_resources.hpp"
#include "scene_view.hpp"

namespace hmps::render {

// The plane lies at the bottom of the framing box; see framing_bounds().
double ground_height(const Bounds& framing);

class GroundGrid {
  public:
    GroundGrid();
    // Blended over what is drawn already: draw it after the opaque objects. Not drawn for an
    // eye below the plane.
    void draw(const Bounds& framing, const Bounds& shell, const glm::dvec3& eye, Color background,
              const SceneView& view);

  private:
    GlHandle program_;
    GLint view_projection_location_, centre_location_, reach_location_, spacing_location_;
    GLint footprint_location_, softness_location_, line_colour_location_;
    GlHandle vertex_array_;
    StreamingBuffer buffer_;
};

} // namespace hmps::render
