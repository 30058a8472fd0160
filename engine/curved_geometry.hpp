// Curved reference surfaces with analytic normals: cylinders and spheres. Masters on a
// structured grid of quadrilateral faces; a full revolution wraps onto the same masters.
#pragma once

#include "geometry.hpp"

namespace hmps {

// Cylinder of the given radius around the x axis, x in [0, length], arc angle phi in
// [-angle/2, angle/2] from +z: X = (x, R sin phi, R cos phi), outward normal. angle = 2 pi
// gives the full cylinder. The spacing is rounded per direction as for rectangles.
struct CylinderSpec {
    double radius = 1.0, length = 1.0;
    double angle = 1.0; // rad, (0, 2 pi]
    double spacing = 0.1;
};
ShellGeometry make_cylinder(const CylinderSpec& spec);
// The masters make_cylinder() would give, counted without building (any size, as a double).
double cylinder_master_count(const CylinderSpec& spec);

// Spherical cap about +z of the given radius: polar angle theta in [hole, extent] (a polar
// hole when hole > 0), azimuth psi in [0, azimuth]: X = R (sin t cos p, sin t sin p, cos t),
// outward normal. extent = pi/2 is the hemisphere; azimuth = pi/2 a quarter model.
// With a hole the grid is latitude-longitude; without one (full azimuth only) it is a square
// grid mapped onto the cap, so no master sits at a degenerate pole.
struct SphereSpec {
    double radius = 1.0;
    double hole = 0.0;                  // rad, [0, extent)
    double extent = 1.5707963267948966; // rad, (0, pi)
    double azimuth = 6.283185307179586; // rad, (0, 2 pi]
    double spacing = 0.1;
};
ShellGeometry make_sphere_cap(const SphereSpec& spec);
// The masters make_sphere_cap() would give, counted without building (any size, as a double).
double sphere_cap_master_count(const SphereSpec& spec);

} // namespace hmps
