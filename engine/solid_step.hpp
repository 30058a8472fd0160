// The SolidState of a SolidModel, its exact forces and the kick-drift-kick leapfrog
// (docs/formulation.md §6) for the 3-D particle solid. St.Venant-Kirchhoff energy per slave:
// W = lambda/2 (tr E)^2 + mu E:E, E = (F^T F - I)/2, U = sum_s V_s W_s, and
// f_j = -dU/dx_j = -sum_s V_s P_s B_j with P = F S, S = lambda tr(E) I + 2 mu E.
#pragma once

#include "solid_model.hpp"

#include <vector>

namespace hmps {

struct SolidState {
    double time = 0.0;
    long long step = 0;
    std::vector<double> position, velocity, force; // 3 per master
    std::vector<double> slave_energy;              // 1 per slave: V_s W_s (J)
    std::vector<double> slave_stress;              // 9 per slave: V_s P_s, row-major
};

// At rest in the reference configuration, forces computed.
SolidState make_solid_rest_state(const SolidModel& model);

// Zeroes the velocities of fixed masters and recomputes forces: call after editing a state.
void finish_solid_edit(const SolidModel& model, SolidState& state);

// Forces and slave energies of the current positions.
void compute_solid_forces(const SolidModel& model, SolidState& state);

// One step of length dt. Expects forces valid for the current state; leaves them valid.
void solid_step(const SolidModel& model, SolidState& state, double dt);

// Deformation gradient of one slave, row-major.
void solid_deformation_gradient(const SolidModel& model, const SolidState& state, int slave,
                                double F[9]);

// out = K y for the stiffness K of the linearised system at rest (3 per master, fixed
// masters included: the caller weights them out).
void solid_rest_stiffness_apply(const SolidModel& model, const std::vector<double>& y,
                                std::vector<double>& out, std::vector<double>& scratch);

} // namespace hmps
