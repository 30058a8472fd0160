// The model's contact obstacles, drawn matte in one colour under the shell's lighting. Spheres,
// boxes and finite cylinders are tessellated once into a static mesh, rebuilt only when the
// obstacle list changes; a plane is a square of the ground around the framed box (see
// GroundPlane) in a paler shade of that colour, fading into the background towards its edge so
// that it has no hard rim.
#pragma once

#include "gl_resources.hpp"
#include "ground_grid.hpp"
#include "renderer.hpp"
#include "scene_view.hpp"

#include "engine/contact.hpp"

#include <vector>

namespace hmps::render {

// Triangles (3 vertex indices each) with unit outward normals, for every obstacle but planes.
struct ObstacleTessellation {
    std::vector<float> positions, normals; // 3 per vertex
    std::vector<unsigned> triangles;
};
ObstacleTessellation tessellate(const std::vector<Obstacle>& obstacles);

// A shell lying on a sphere or cylinder rests a contact skin (half its thickness or less) off
// the surface, but its flat triangles, up to longest_edge long, cut inside that by up to
// longest_edge^2 / (6 R). So that the obstacle does not show through a shell in contact, its
// depth is pushed away from the eye by twice that (at most a tenth of the radius): the
// obstacle keeps its true size, and only a surface closer behind it than the push (a shell
// penetrating it) shows through. 0 without round obstacles.
double depth_push(const std::vector<Obstacle>& obstacles, double longest_edge);

class ObstacleMeshes {
  public:
    ObstacleMeshes();
    // planes: one per plane obstacle, from ground_on(); those seen from behind are not drawn
    // (the camera is inside the solid, where it would only see the plane's back).
    void draw(const std::vector<Obstacle>& obstacles, double push,
              const std::vector<GroundPlane>& planes, Color colour, Color background,
              const glm::dvec3& eye, const SceneView& view);

  private:
    GlHandle program_;
    GLint view_location_, projection_location_, up_location_, orthographic_location_;
    GLint push_location_;
    GLint albedo_location_, background_location_, fade_centre_location_, fade_reach_location_;
    GlHandle mesh_array_, mesh_positions_, mesh_normals_, mesh_indices_;
    GlHandle plane_array_;
    StreamingBuffer plane_positions_, plane_normals_;
    std::vector<Obstacle> tessellated_; // what the mesh buffers hold
    GLsizei mesh_index_count_ = 0;
};

} // namespace hmps::render
