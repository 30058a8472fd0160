// The State that steps: positions, velocities, directors and their rates, time, plus the
// forces and per-slave energies derived from them (valid after compute_forces()).
#pragma once

#include "model.hpp"

#include <vector>

namespace hmps {

// Strain measures of a slave in State::previous_strain: eps (3), gam (2), kap (3).
inline constexpr int strain_measures = 8;

struct State {
    double time = 0.0;
    long long step = 0;
    std::vector<double> position, velocity; // 3 per master
    std::vector<double> director;           // 3 per master, unit
    std::vector<double> angular_velocity;   // 3 per master, finite model only (perpendicular to d)
    std::vector<double> theta,
        theta_rate; // 2 per master, small model only (reference tangent frame)

    std::vector<double> force;          // 3 per master: -dU/dr plus external loads
    std::vector<double> external_force; // 3 per master, only with loads
    double external_work = 0.0;         // J done by the loads and prescribed motion since t = 0
    double dissipated = 0.0;            // J removed by damping and friction since t = 0
    std::vector<double> director_force; // 3 per master: -dU/dd
    std::vector<double> external_director_force; // 3 per master, only with loads (moments)
    // Only with strain-rate damping: the configuration at the start of the step, the
    // viscous work of each slave over the step, and the strain measures of the configuration
    // the last viscous pass saw (eps 3, gam 2, kap 3 per slave), valid while the state is
    // still in that configuration at the next step's start (remember_configuration()), so
    // each step evaluates its slaves' measures once instead of twice.
    std::vector<double> previous_position, previous_director; // 3 per master
    std::vector<double> previous_strain;                      // strain_measures per slave
    bool previous_strain_valid = false;
    std::vector<double> slave_dissipation; // 1 per slave (J)
    double viscous_work = 0.0;             // J, sum of slave_dissipation of the last step
    std::vector<double> slave_energy;      // 3 per slave: membrane, shear, bending (J)
    std::vector<double> slave_work;        // kernel::slave_work_size per slave (kernel.hpp)
    // Only with director_hourglass: its dU/dd_j per stencil entry (3 each), gathered per master.
    std::vector<double> entry_director_work;

    // Contact (engine/contact.hpp), allocated only when the model has obstacles or
    // self-contact: penalty energy per master, obstacle normal force per master (for
    // friction), and the self-contact spatial hash and candidate lists.
    std::vector<double> contact_energy;       // 1 per master
    std::vector<double> contact_normal_force; // 3 per master, with obstacles
    std::vector<int> hash_cell;               // 3 per master: grid cell of the position
    std::vector<int> hash_bucket;             // 1 per master
    std::vector<int> hash_start;              // buckets + 1 offsets into hash_master
    std::vector<int> hash_master;             // masters sorted by bucket, in master order
    // Self-contact candidates (Verlet lists): per master the partners within the contact
    // distance plus a skin at the positions contact_anchor held, in ascending index, rebuilt
    // when a master has moved half the skin from its anchor. Only the pairs closer than the
    // distance act, summed in index order, so the forces do not depend on when a list was
    // built. They are rebuilt too when the reach they were built for is not the model's
    // (0: none yet; a changed contact distance).
    std::vector<int> contact_list_offset; // masters + 1
    std::vector<int> contact_list;        // partners
    std::vector<double> contact_anchor;   // 3 per master
    double contact_list_reach = 0.0;      // m
    long long contact_list_builds = 0;    // rebuilds so far (a figure for the benchmarks)
};

// At rest in the reference configuration, forces computed.
State make_rest_state(const Model& model);

// Zeroes velocities, angular velocities and theta rates (a state at rest).
void zero_velocities(State& state);

// Directors from theta (small model); zeroes velocities of fixed degrees of freedom and
// recomputes forces. Call after editing a state by hand.
void finish_state_edit(const Model& model, State& state);

} // namespace hmps
