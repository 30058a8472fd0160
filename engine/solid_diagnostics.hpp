// Energies and momenta of the 3-D particle solid (valid after solid_step()).
#pragma once

#include "diagnostics.hpp"
#include "solid_step.hpp"

namespace hmps {

struct SolidEnergies {
    double kinetic = 0.0, strain = 0.0;
    double total() const { return kinetic + strain; }
};
SolidEnergies solid_energies(const SolidModel& model, const SolidState& state);

// Linear momentum and angular momentum about the origin.
Momenta solid_momenta(const SolidModel& model, const SolidState& state);

} // namespace hmps
