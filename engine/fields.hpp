// Per-master scalar fields for colour maps and exports, derived from a state.
#pragma once

#include "state.hpp"

#include <vector>

namespace hmps {

enum class Field {
    displacement,            // |r - X| (m)
    vertical_displacement,   // r_z - X_z (m)
    membrane_energy_density, // membrane strain energy per reference area (J/m^2)
    bending_energy_density,  // bending strain energy per reference area (J/m^2)
    von_mises,               // von Mises stress of the mid-surface membrane stress N/h (Pa)
    director_angle,          // angle between d and D (rad)
};

// One value per master. Slave quantities are averaged over the slaves whose stencils hold
// the master, weighted by slave area. Uses state.slave_energy: call after compute_forces().
void master_field(const Model& model, const State& state, Field field, std::vector<double>& out);

} // namespace hmps
