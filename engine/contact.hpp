// Contact of the shell with fixed analytic obstacles (plane, sphere, box, cylinder): a penalty
// potential on each master's penetration of the obstacle's skin, which enters the energy, and
// Coulomb friction, which removes energy and is counted as dissipated. A model without
// obstacles never calls into this file: the step runs the bare kernel.
#pragma once

#include <vector>

namespace hmps {

struct Model;
struct State;

enum class ObstacleKind { plane, sphere, box, cylinder };

struct Obstacle {
    ObstacleKind kind = ObstacleKind::plane;
    double center[3] = {0, 0, 0};      // plane: a point on it; others: the centre
    double axis[3] = {0, 0, 1};        // plane: unit normal towards the free side; cylinder: unit axis
    double radius = 0.0;               // sphere, cylinder (m)
    double half_extent[3] = {0, 0, 0}; // box: half sizes along x, y, z (axis-aligned, m);
                                       // cylinder: [0] is the half length along the axis
};

struct ContactSettings {
    double stiffness = 0.0; // N/m^3: normal force per reference area and metre of penetration
    double friction = 0.0;  // Coulomb coefficient (-)
    double distance = 0.0;  // m: skin between the mid-surface and an obstacle (0: half the thickness)
};

} // namespace hmps
