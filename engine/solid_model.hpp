// The immutable SolidModel of a 3-D Hamiltonian particle solid: the baseline the seed paper
// compares its shell with (issue 5). Masters on a box lattice through the thickness too, one
// slave at the midpoint of every lattice bond, each with a least-squares deformation gradient
// F = sum_j x_j B_j^T over a fixed stencil of masters, exact for affine motion.
#pragma once

#include "model.hpp"

#include <vector>

namespace hmps {

enum class BlockFace { x_min, x_max, y_min, y_max, z_min, z_max };

struct SolidSpec {
    double size[3] = {1.0, 1.0, 1.0}; // m, the block [0, size_x] x [0, size_y] x [0, size_z]
    double spacing = 0.25;            // m, rounded per axis to divide its size
    Material material{1.0e6, 0.3, 1000.0};
    std::vector<BlockFace> clamped; // faces whose masters are fixed at their reference place
};

// The masters build_solid_model() would give, counted without building (any size, as a double).
double solid_master_count(const SolidSpec& spec);

struct SolidModel {
    int counts[3] = {0, 0, 0}; // masters along x, y, z
    double spacing[3] = {0, 0, 0};
    int masters = 0, slaves = 0;
    Material material;
    double lame_lambda = 0.0, shear_modulus = 0.0;

    std::vector<double> reference_position; // 3 per master
    std::vector<double> mass, inverse_mass; // 1 per master; inverse 0 for a clamped master
    std::vector<unsigned char> fixed;       // 1 per master

    // Slave s uses entries stencil_offset[s] .. stencil_offset[s + 1]: master stencil_master[e]
    // with weight vector B_e (3 per entry), B = A^-1 (X_j - X_c) about the stencil centroid
    // X_c, so sum_j B_j = 0 and sum_j X_j B_j^T = I.
    std::vector<int> stencil_offset, stencil_master;
    std::vector<double> stencil_weight;
    std::vector<double> slave_volume; // sums to the block volume
    // The stencil entries of master i, in ascending slave order: gather_entry[gather_offset[i]
    // .. gather_offset[i + 1]], and the slave of every entry.
    std::vector<int> gather_offset, gather_entry, entry_slave;

    int index(int i, int j, int k) const { return i + counts[0] * (j + counts[1] * k); }
    double total_mass() const;
    double total_volume() const;
};

// Throws std::invalid_argument naming the setting when the spec is not a valid block.
SolidModel build_solid_model(const SolidSpec& spec);

// The masters of one face of the block, ascending.
std::vector<int> solid_face_masters(const SolidModel& model, BlockFace face);

} // namespace hmps
