// Self-contact of a shell (cloth): masters closer than a contact distance that are not
// stencil neighbours repel through a penalty potential. Candidates are kept across steps in
// Verlet lists (the distance plus a skin), rebuilt from a spatial hash when a master has moved
// half the skin. A model without it never calls into this file.
#pragma once

#include <vector>

namespace hmps {

struct Model;
struct State;

struct SelfContactSettings {
    bool enabled = false;
    // m: masters closer than this repel. 0 picks max(h, spacing): two layers' mid-surfaces
    // touch at h, and a master pressed through a square cell of the other layer stays at
    // least spacing / sqrt(2) from its corners, so only a distance above that (spacing gives
    // margin) stops a layer passing through the other between its masters.
    double distance = 0.0;
    // N/m^3 per reference area. 0 takes the obstacle contact stiffness when that is set,
    // otherwise a quarter of default_contact_stiffness(), so that a master pressed against
    // two others of the other layer (pair: reduced mass m / 2) vibrates at the highest
    // elastic frequency, and the step shrinks by 1/sqrt(2) as for obstacles.
    double stiffness = 0.0;
};

struct SelfContactModel {
    bool enabled = false;
    double distance = 0.0;    // m, resolved
    double stiffness = 0.0;   // N/m^3, resolved; a pair's k = stiffness * min(A_i, A_j)
    std::vector<double> area; // tributary reference area per master (m^2)
    // Pairs that never interact (CSR, sorted per master): sharing a slave stencil, or closer
    // than 1.5 distance in the reference configuration, so the rest lattice is contact-free.
    std::vector<int> exclusion_offset; // masters + 1
    std::vector<int> exclusion_master;
    int buckets = 0; // spatial hash size (power of two)
};

// Resolves the settings; default_stiffness is the value used when settings.stiffness is 0.
SelfContactModel make_self_contact_model(const Model& model, const SelfContactSettings& settings,
                                         double default_stiffness);

// Sizes the spatial-hash buffers of the state.
void allocate_self_contact_buffers(const Model& model, State& state);

// Adds the pair forces to state.force and half of each pair's energy to both masters'
// state.contact_energy, rebuilding the candidate lists first when they are stale.
void add_self_contact_forces(const Model& model, State& state);

// Squared frequency bound of the self-contact penalty: a master between two partners,
// 2 * 2 * stiffness / (rho h) (k_ij / m_i <= stiffness / (rho h) by the min area).
double self_contact_frequency_squared(const Model& model);

} // namespace hmps
