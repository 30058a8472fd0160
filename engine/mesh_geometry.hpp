// Reference surfaces from a triangle mesh, and rigid placement of any reference surface.
#pragma once

#include "geometry.hpp"

#include <vector>

namespace hmps {

// Masters at the vertices (3 doubles each), faces the triangles (3 vertex indices each,
// counter-clockwise about the intended normal). Normals are the area-weighted mean of the
// triangle normals. Throws std::invalid_argument for bad indices, degenerate triangles or
// vertices that belong to no triangle.
ShellGeometry make_mesh(const std::vector<double>& vertices, const std::vector<int>& triangles);

// Rigid motion of a reference surface: x -> R x + t (R a rotation, row-major 3x3).
void place(ShellGeometry& geometry, const double rotation[9], const double translation[3]);

} // namespace hmps
