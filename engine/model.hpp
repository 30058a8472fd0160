// The immutable Model: everything built once from a scene (reference geometry, stencils and
// their weights, masses, material, supports). Flat arrays, indexed by master or slave.
#pragma once

#include "contact.hpp"
#include "damping.hpp"
#include "geometry.hpp"
#include "loads.hpp"
#include "partial_supports.hpp"
#include "prescribed_motion.hpp"
#include "self_contact.hpp"

#include <vector>

namespace hmps {

enum class Rotations { small, finite }; // docs/formulation.md §5
enum class Support : unsigned char { free, pin, clamp };
// Transverse shear of a slave (docs/formulation.md, "Transverse shear"): `bond` the one
// component along its bond from the bond's two masters (locking-free), `stencil` the two
// components G^T d_s from the whole stencil (the seed's, which locks when h << dx; kept for
// comparison).
enum class TransverseShear { bond, stencil };
// The strains across a slave's bond (docs/formulation.md, "Strains across a bond"): `chords`
// takes the membrane strain and the curvature across a quadrilateral slave's bond from the
// stretch and turn of the chords between the bond's ends and their neighbours, so that a curved
// shell bends without stretching (no membrane locking) and a circle is measured to (k L)^2 / 12;
// `stencil` takes them from the stencil's gradients (kept for comparison). Along the bond both
// use the bond's own chord and directors.
enum class AcrossBond { chords, stencil };

struct Material {
    double young = 0.0;   // Pa
    double poisson = 0.0; // -
    double density = 0.0; // kg/m^3
};

struct ModelSettings {
    double thickness = 0.0; // m
    Material material;
    Rotations rotations = Rotations::small;
    // I' = rho A max(h^3/12, h dx^2/9) (docs/formulation.md §6) instead of rho A h^3/12.
    bool rotary_inertia_scaling = false;
    // Shear stiffness for the director checkerboard the stencil means cannot see (kernel.hpp,
    // director_hourglass): needed when h < dx, where bending alone leaves it nearly free.
    bool director_hourglass = false;
    TransverseShear transverse_shear = TransverseShear::bond;
    AcrossBond across_bond = AcrossBond::chords;
    // alpha of the bond shear's stiffness k_s G h h^2 / (h^2 + alpha L^2) (L the bond length;
    // docs/formulation.md, "Transverse shear"): 0 is the plain Reissner-Mindlin shear.
    double shear_stabilization = 0.01;
    double small_rotation_bound = 0.3; // rad: largest |theta| the small model accepts
    std::vector<Support> support;      // per master; empty means all free
    std::vector<LoadSpec> loads;
    std::vector<PartialSupportSpec> partial_supports;
    std::vector<PrescribedMotionSpec> prescribed;
    DampingSettings damping;
    std::vector<Obstacle> obstacles;
    ContactSettings contact;
    SelfContactSettings self_contact;
};

// The scalars a step only reads and a running session may change between two steps
// (app/live_parameters.hpp), as MuJoCo's mjOption: the engine never writes them. The loads'
// vectors, pressures and ramps (Model::loads) are the other such values.
struct StepOptions {
    DampingSettings damping;
    double friction = 0.0;             // Coulomb coefficient against the obstacles (-)
    double small_rotation_bound = 0.3; // rad: largest |theta| the small model accepts
};

struct Model {
    int masters = 0, slaves = 0;
    Rotations rotations = Rotations::small;
    double thickness = 0.0, spacing = 0.0;
    Material material;
    bool rotary_inertia_scaled = false;
    bool director_hourglass = false;
    TransverseShear transverse_shear = TransverseShear::bond;
    bool bond_shear() const { return transverse_shear == TransverseShear::bond; }
    AcrossBond across_bond = AcrossBond::chords;
    double shear_stabilization = 0.0;
    StepOptions options;

    // Stiffness per unit reference area (docs/formulation.md §4).
    double membrane_stiffness = 0.0; // E h / (1 - nu^2)
    double shear_stiffness = 0.0;    // k_s G h
    double bending_stiffness = 0.0;  // E h^3 / (12 (1 - nu^2))

    // Masters (3 per master unless noted).
    std::vector<double> reference_position, reference_director, tangent1, tangent2;
    std::vector<double> mass, rotary_inertia;                 // 1 per master
    std::vector<double> inverse_mass, inverse_rotary_inertia; // 1 per master, 0 where fixed
    std::vector<Support> support;                             // 1 per master

    // Slaves at bond midpoints (docs/formulation.md §2-3). Stencil entries in CSR form.
    std::vector<int> stencil_offset;    // slaves + 1
    std::vector<int> stencil_master;    // per entry
    std::vector<double> stencil_weight; // 2 per entry: B_j = A^-1 X_j
    std::vector<double> slave_area;     // a_s (m^2)
    // Constant part of the surface gradient (3x2, column-major): sum_j s_j B_j^T for the
    // periodic image shifts s_j of the stencil; zero without periodic seams.
    std::vector<double> gradient_shift; // 6 per slave
    std::vector<double> metric0;        // 3 per slave: G0^T G0 as (11, 22, 12)
    std::vector<double> shear0;         // 2 per slave: G0^T D_s0, or the bond shear's and 0
    // The transverse shear (TransverseShear): shear_weight multiplies k_s G h (the bond
    // shear's w_e / a_s, 2 on a square lattice, times its stabilization h^2 / (h^2 + alpha
    // L^2); 1 for the stencil shear); the bond's 1 / L and
    // the periodic image shift of its chord (zero without seams).
    std::vector<double> shear_weight;        // 1 per slave
    std::vector<double> bond_inverse_length; // 1 per slave
    std::vector<double> bond_shift;          // 3 per slave
    // How the shear's terms of a slave act on a stencil entry: the sign of its chord term (-1
    // at bond end a, +1 at b, else 0) and the weight of its director term (1 at the bond's
    // ends for the bond shear, 1 everywhere for the stencil shear, else 0).
    std::vector<double> entry_shear; // 2 per stencil entry
    std::vector<double> curvature0;  // 3 per slave: sym(G0^T H0) as (11, 22, 12)
    // The transverse chords of AcrossBond::chords (none on triangle stencils or with
    // `stencil`): per slave up to 4, the face edges from a bond end to another stencil master,
    // in CSR form. eps_22 = sum_k beta_k (|c_k|^2 - |C_k|^2) - p eps_11 - q eps_12 and
    // kap_22 = 2 sum_k beta_k (c_k . t_k - C_k . T_k) - p kap_11 - q kap_12 (kernel::measures),
    // with c_k = r_other - r_end (+ periodic shift) and t_k = d_other - d_end.
    std::vector<int> chord_offset;         // slaves + 1
    std::vector<int> chord_entry;          // 2 per chord: stencil entries of its end, other
    std::vector<double> chord_coefficient; // 1 per chord: beta_k
    std::vector<double> chord_reference;   // 1 per chord: |C_k|^2, by the kernel's arithmetic
    std::vector<double> chord_curvature_reference; // 1 per chord: C_k . T_k, the same way
    std::vector<double> chord_shift;               // 3 per chord: periodic image shift of c_k
    bool chord_shifted = false;                    // some chord_shift is not zero (periodic seams)
    std::vector<double> chord_tie;                 // 2 per slave: p, q
    // The gather's chord pairs: per master i the neighbours j it shares transverse chords with
    // (one pair per j and periodic shift), each with the shift that makes r_i - r_j the chord
    // seen from i (+ the chord's at its other master, - at its bond end) and the chords'
    // (slave, beta_k) terms, so that the force is formed once per neighbour
    // (kernel::write_chord_resultants()).
    std::vector<int> chord_pair_offset;         // masters + 1
    std::vector<int> chord_pair_master;         // per pair: j
    std::vector<double> chord_pair_shift;       // 3 per pair
    std::vector<int> chord_term_offset;         // pairs + 1
    std::vector<int> chord_term_slave;          // per term
    std::vector<double> chord_term_coefficient; // per term: beta_k
    std::vector<double> slave_tangent;          // 6 per slave: reference frame t1, t2 of the slave
    // Only with director_hourglass: X_j, the stencil offsets from their centroid in the slave
    // frame, and the reference hourglass shear strains (kernel::director_hourglass).
    std::vector<double> stencil_position; // 2 per entry
    std::vector<double> hourglass_weight; // 2 per entry: A^-1 X_j, the least-squares weights
    std::vector<double> hourglass_shear0; // 2 per entry

    // Master -> stencil-entry lists, so forces are gathered in a fixed order (no atomics,
    // identical results for any thread count).
    std::vector<int> gather_offset; // masters + 1
    std::vector<int> gather_entry;  // stencil entry index
    std::vector<int> entry_slave;   // slave of each stencil entry
    // The same lists resolved for kernel::gather_pass, which then streams through them
    // instead of following gather_entry to scattered entries: the slave and B_j of each.
    std::vector<int> gather_slave;     // per gather entry
    std::vector<double> gather_weight; // 2 per gather entry
    std::vector<double> gather_shear;  // 2 per gather entry: entry_shear of each
    // The slave pass's split: slaves whose stencil is an interior bond's 6 masters (index
    // order; four at a time in SIMD lanes where the machine has AVX2) and all the others. A
    // thread takes half of each list, so boundary slaves, which lanes cannot take, share out
    // evenly however the lattice numbers them.
    std::vector<int> interior_slaves, other_slaves;

    std::vector<Load> loads;                      // empty: no load pass
    std::vector<Projection> projections;          // partial supports; empty: no projection pass
    std::vector<PrescribedMotionSpec> prescribed; // moving pins and clamps; empty: none
    ContactModel contact; // obstacles and self-contact; inactive: no contact pass
    // True when a step is just the bare kernel (no loads, projections, prescribed motion,
    // damping or contact to apply).
    bool bare_kernel() const {
        return loads.empty() && projections.empty() && prescribed.empty() &&
               !options.damping.any() && !contact.active();
    }

    // Faces of the reference surface split into triangles (3 masters each), for output
    // and follower pressure.
    std::vector<int> surface_triangles;

    double total_area() const;
    double total_mass() const;
};

// Throws std::invalid_argument naming the offending setting.
Model build_model(const ShellGeometry& geometry, const ModelSettings& settings);

} // namespace hmps
