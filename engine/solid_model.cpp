#include "solid_model.hpp"

#include "geometry.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace hmps {

namespace {

void check_spec(const SolidSpec& s) {
    const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
    const char* axis[3] = {"x", "y", "z"};
    if (!(s.spacing > 0.0) || !std::isfinite(s.spacing))
        fail("solid: spacing must be positive and finite");
    for (int k = 0; k < 3; ++k) {
        if (!(s.size[k] > 0.0) || !std::isfinite(s.size[k]))
            fail(std::string("solid: size along ") + axis[k] + " must be positive and finite");
        // Fewer than 2 masters along an axis leave the stencils flat: no 3-D gradient.
        if (std::lround(s.size[k] / s.spacing) < 1)
            fail(std::string("solid: spacing must not exceed the size along ") + axis[k] +
                 " (at least 2 masters along every axis)");
    }
    check_master_count("solid", solid_master_count(s));
    if (!(s.material.young > 0.0)) fail("solid: Young's modulus must be positive");
    if (!(s.material.poisson > -1.0 && s.material.poisson < 0.5))
        fail("solid: Poisson's ratio must lie in (-1, 0.5)");
    if (!(s.material.density > 0.0)) fail("solid: density must be positive");
}

// Half weight on a boundary layer of the lattice (trapezoidal tributary share).
double share(int index, int count) {
    return index == 0 || index == count - 1 ? 0.5 : 1.0;
}

} // namespace

double solid_master_count(const SolidSpec& spec) {
    double count = 1.0;
    for (int k = 0; k < 3; ++k)
        count *= std::round(spec.size[k] / spec.spacing) + 1;
    return count;
}

double SolidModel::total_mass() const {
    return std::accumulate(mass.begin(), mass.end(), 0.0);
}

double SolidModel::total_volume() const {
    return std::accumulate(slave_volume.begin(), slave_volume.end(), 0.0);
}

std::vector<int> solid_face_masters(const SolidModel& m, BlockFace face) {
    const int axis = static_cast<int>(face) / 2;
    const int layer = static_cast<int>(face) % 2 == 0 ? 0 : m.counts[axis] - 1;
    std::vector<int> out;
    for (int k = 0; k < m.counts[2]; ++k)
        for (int j = 0; j < m.counts[1]; ++j)
            for (int i = 0; i < m.counts[0]; ++i) {
                const int ijk[3] = {i, j, k};
                if (ijk[axis] == layer) out.push_back(m.index(i, j, k));
            }
    return out;
}

SolidModel build_solid_model(const SolidSpec& spec) {
    check_spec(spec);
    SolidModel m;
    m.material = spec.material;
    const double E = spec.material.young, nu = spec.material.poisson;
    m.lame_lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
    m.shear_modulus = E / (2 * (1 + nu));
    for (int k = 0; k < 3; ++k) {
        const int cells = static_cast<int>(std::lround(spec.size[k] / spec.spacing));
        m.counts[k] = cells + 1;
        m.spacing[k] = spec.size[k] / cells;
    }
    const int nx = m.counts[0], ny = m.counts[1], nz = m.counts[2];
    m.masters = nx * ny * nz;
    m.reference_position.resize(3 * m.masters);
    m.mass.resize(m.masters);
    m.inverse_mass.resize(m.masters);
    m.fixed.assign(m.masters, 0);
    const double cell_volume = m.spacing[0] * m.spacing[1] * m.spacing[2];
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const int a = m.index(i, j, k);
                const int ijk[3] = {i, j, k};
                for (int c = 0; c < 3; ++c)
                    m.reference_position[3 * a + c] = ijk[c] * m.spacing[c];
                m.mass[a] = spec.material.density * cell_volume * share(i, nx) * share(j, ny) *
                            share(k, nz);
            }
    for (BlockFace face : spec.clamped)
        for (int a : solid_face_masters(m, face))
            m.fixed[a] = 1;
    for (int a = 0; a < m.masters; ++a)
        m.inverse_mass[a] = m.fixed[a] ? 0.0 : 1.0 / m.mass[a];

    // One slave per bond, bonds along x, then y, then z, each family in master order. The
    // stencil: the bond's two ends and their lattice neighbours across the bond (4 each,
    // fewer on the boundary), the 3-D analogue of the shell's bond stencil
    // (docs/formulation.md §2). Its point reflection swaps the two ends, to which a checkerboard
    // gives opposite signs, so the gradient sees the checkerboard: no hourglass modes (6 zero modes
    // on a free block).
    m.stencil_offset.push_back(0);
    for (int axis = 0; axis < 3; ++axis) {
        const int across[2] = {(axis + 1) % 3, (axis + 2) % 3};
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    int ends[2][3] = {{i, j, k}, {i, j, k}};
                    ends[1][axis] += 1;
                    if (ends[1][axis] >= m.counts[axis]) continue;
                    std::vector<int> points;
                    for (const auto& end : ends) {
                        points.push_back(m.index(end[0], end[1], end[2]));
                        for (int b : across)
                            for (int side : {-1, 1}) {
                                int p[3] = {end[0], end[1], end[2]};
                                p[b] += side;
                                if (p[b] < 0 || p[b] >= m.counts[b]) continue;
                                points.push_back(m.index(p[0], p[1], p[2]));
                            }
                    }
                    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
                    for (int p : points)
                        centroid += Eigen::Vector3d(&m.reference_position[3 * p]);
                    centroid /= static_cast<double>(points.size());
                    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
                    for (int p : points) {
                        const Eigen::Vector3d x =
                            Eigen::Vector3d(&m.reference_position[3 * p]) - centroid;
                        A += x * x.transpose();
                    }
                    const Eigen::Matrix3d A_inverse = A.inverse();
                    for (int p : points) {
                        const Eigen::Vector3d B =
                            A_inverse * (Eigen::Vector3d(&m.reference_position[3 * p]) - centroid);
                        m.stencil_master.push_back(p);
                        m.stencil_weight.insert(m.stencil_weight.end(), {B[0], B[1], B[2]});
                    }
                    m.stencil_offset.push_back(static_cast<int>(m.stencil_master.size()));
                    // A third of the cell volume per bond family, shared like the masses
                    // across the bond, so each family integrates the block once.
                    const int* e = ends[0];
                    m.slave_volume.push_back(cell_volume / 3.0 *
                                             share(e[across[0]], m.counts[across[0]]) *
                                             share(e[across[1]], m.counts[across[1]]));
                }
    }
    m.slaves = static_cast<int>(m.slave_volume.size());

    const int entries = static_cast<int>(m.stencil_master.size());
    m.entry_slave.resize(entries);
    for (int s = 0; s < m.slaves; ++s)
        for (int e = m.stencil_offset[s]; e < m.stencil_offset[s + 1]; ++e)
            m.entry_slave[e] = s;
    m.gather_offset.assign(m.masters + 1, 0);
    for (int e = 0; e < entries; ++e)
        ++m.gather_offset[m.stencil_master[e] + 1];
    std::partial_sum(m.gather_offset.begin(), m.gather_offset.end(), m.gather_offset.begin());
    std::vector<int> fill(m.gather_offset.begin(), m.gather_offset.end() - 1);
    m.gather_entry.resize(entries);
    for (int e = 0; e < entries; ++e) // ascending e, hence ascending slave per master
        m.gather_entry[fill[m.stencil_master[e]]++] = e;
    return m;
}

} // namespace hmps
