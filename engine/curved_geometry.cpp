#include "curved_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace hmps {

namespace {

// length / spacing rounded, at least 1, as a double: a count is checked against max_masters
// before any becomes an int.
double cells_for(double length, double spacing) {
    return std::max(1.0, std::round(length / spacing));
}

// The grid of a curved shell: cells along u and v, v wrapping for a full revolution.
struct GridCells {
    double u = 1, v = 1;
    bool wrap_v = false;
    double masters() const { return (u + 1) * (wrap_v ? v : v + 1); }
};

GridCells cylinder_cells(const CylinderSpec& spec) {
    constexpr double two_pi = 2 * std::numbers::pi;
    if (!(spec.radius > 0) || !(spec.length > 0) || !(spec.spacing > 0))
        throw std::invalid_argument("cylinder: radius, length and spacing must be positive");
    if (!(spec.angle > 0) || spec.angle > two_pi * (1 + 1e-12))
        throw std::invalid_argument("cylinder: angle must lie in (0, 2 pi]");
    GridCells cells;
    cells.wrap_v = spec.angle > two_pi * (1 - 1e-12);
    cells.u = cells_for(spec.length, spec.spacing);
    cells.v = std::max(cells.wrap_v ? 3.0 : 1.0, cells_for(spec.radius * spec.angle, spec.spacing));
    return cells;
}

// With a hole: theta along u, psi along v. Without one: the square grid mapped onto the cap.
GridCells sphere_cap_cells(const SphereSpec& spec) {
    constexpr double pi = std::numbers::pi;
    if (!(spec.radius > 0) || !(spec.spacing > 0))
        throw std::invalid_argument("sphere: radius and spacing must be positive");
    if (!(spec.extent > 0 && spec.extent < pi))
        throw std::invalid_argument("sphere: extent must lie in (0, pi)");
    if (!(spec.hole >= 0 && spec.hole < spec.extent))
        throw std::invalid_argument("sphere: hole must lie in [0, extent)");
    if (!(spec.azimuth > 0) || spec.azimuth > 2 * pi * (1 + 1e-12))
        throw std::invalid_argument("sphere: azimuth must lie in (0, 2 pi]");
    const bool full = spec.azimuth > 2 * pi * (1 - 1e-12);
    GridCells cells;
    if (spec.hole > 0) {
        cells.wrap_v = full;
        cells.u = cells_for(spec.radius * (spec.extent - spec.hole), spec.spacing);
        const double mean_sine =
            0.5 * (std::sin(spec.hole) + std::sin(std::min(spec.extent, pi / 2)));
        cells.v = std::max(full ? 3.0 : 1.0,
                           cells_for(spec.radius * spec.azimuth * mean_sine, spec.spacing));
    } else {
        if (!full)
            throw std::invalid_argument("sphere: a cap without a hole must span the full azimuth");
        cells.u = cells.v =
            std::max(2.0, cells_for(2 * spec.radius * spec.extent * 0.8, spec.spacing));
    }
    return cells;
}

// A structured (nu + 1) x (nv + 1) grid, or nu+1 x nv with v wrapping, of masters placed by
// point(u_index, v_index, position, normal); faces counter-clockwise in (u, v).
template <typename Point>
ShellGeometry structured_grid(int cells_u, int cells_v, bool wrap_v, Point point) {
    const int nu = cells_u + 1, nv = wrap_v ? cells_v : cells_v + 1;
    ShellGeometry g;
    g.position.resize(3 * nu * nv);
    g.normal.resize(3 * nu * nv);
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
            point(i, j, &g.position[3 * (j * nu + i)], &g.normal[3 * (j * nu + i)]);
    g.face_offset.push_back(0);
    for (int j = 0; j < cells_v; ++j)
        for (int i = 0; i < cells_u; ++i) {
            const int corner_i[4] = {i, i + 1, i + 1, i};
            const int corner_j[4] = {j, j, j + 1, j + 1};
            for (int c = 0; c < 4; ++c) {
                const int master = (corner_j[c] % nv) * nu + corner_i[c];
                g.face_vertex.push_back(master);
                g.face_corner_position.insert(g.face_corner_position.end(), &g.position[3 * master],
                                              &g.position[3 * master] + 3);
            }
            g.face_offset.push_back(static_cast<int>(g.face_vertex.size()));
        }
    return g;
}

double shortest_edge(const ShellGeometry& g) {
    double shortest = std::numeric_limits<double>::infinity();
    for (int f = 0; f < g.faces(); ++f) {
        const int begin = g.face_offset[f], end = g.face_offset[f + 1];
        for (int c = begin; c < end; ++c) {
            const double* a = &g.face_corner_position[3 * c];
            const double* b = &g.face_corner_position[3 * (c + 1 < end ? c + 1 : begin)];
            shortest = std::min(shortest, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
        }
    }
    return shortest;
}

void sphere_point(double radius, double theta, double psi, double* position, double* normal) {
    const double n[3] = {std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi),
                         std::cos(theta)};
    for (int k = 0; k < 3; ++k) {
        normal[k] = n[k];
        position[k] = radius * n[k];
    }
}

} // namespace

double cylinder_master_count(const CylinderSpec& spec) {
    return cylinder_cells(spec).masters();
}

ShellGeometry make_cylinder(const CylinderSpec& spec) {
    const GridCells cells = cylinder_cells(spec);
    check_master_count("cylinder", cells.masters());
    const bool full = cells.wrap_v;
    const int cells_x = static_cast<int>(cells.u), cells_phi = static_cast<int>(cells.v);
    const double step_x = spec.length / cells_x, step_phi = spec.angle / cells_phi;
    const double start = full ? 0.0 : -0.5 * spec.angle;
    ShellGeometry g =
        structured_grid(cells_x, cells_phi, full, [&](int i, int j, double* x, double* n) {
            const double phi = start + j * step_phi;
            n[0] = 0, n[1] = std::sin(phi), n[2] = std::cos(phi);
            x[0] = i * step_x, x[1] = spec.radius * n[1], x[2] = spec.radius * n[2];
        });
    g.spacing = shortest_edge(g);
    return g;
}

double sphere_cap_master_count(const SphereSpec& spec) {
    return sphere_cap_cells(spec).masters();
}

ShellGeometry make_sphere_cap(const SphereSpec& spec) {
    const GridCells cells = sphere_cap_cells(spec);
    check_master_count("sphere", cells.masters());
    const bool full = spec.azimuth > 2 * std::numbers::pi * (1 - 1e-12);
    ShellGeometry g;
    if (spec.hole > 0) {
        const int cells_theta = static_cast<int>(cells.u), cells_psi = static_cast<int>(cells.v);
        const double step_theta = (spec.extent - spec.hole) / cells_theta;
        const double step_psi = spec.azimuth / cells_psi;
        g = structured_grid(cells_theta, cells_psi, full, [&](int i, int j, double* x, double* n) {
            sphere_point(spec.radius, spec.hole + i * step_theta, j * step_psi, x, n);
        });
    } else {
        // The square [-1, 1]^2 onto the unit disc (a -> a sqrt(1 - b^2/2)), then the disc
        // radius onto the polar angle: quadrilaterals everywhere, none degenerate.
        const int side = static_cast<int>(cells.u);
        g = structured_grid(side, side, false, [&](int i, int j, double* x, double* n) {
            const double a = -1 + 2.0 * i / side, b = -1 + 2.0 * j / side;
            const double u = a * std::sqrt(1 - 0.5 * b * b), v = b * std::sqrt(1 - 0.5 * a * a);
            const double rho = std::min(1.0, std::hypot(u, v));
            sphere_point(spec.radius, rho * spec.extent, std::atan2(v, u), x, n);
        });
    }
    g.spacing = shortest_edge(g);
    return g;
}

} // namespace hmps
