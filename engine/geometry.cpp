#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace hmps {

namespace {

int rounded_cells(double size, double spacing) {
    return std::max(1, static_cast<int>(std::lround(size / spacing)));
}

// rounded_cells() as a double, for any ratio (before the count is known to fit an int).
double cell_count(double size, double spacing) {
    return std::max(1.0, std::round(size / spacing));
}

void check_rectangle(const RectangleSpec& spec) {
    if (!(spec.size_x > 0.0) || !(spec.size_y > 0.0) || !(spec.spacing > 0.0))
        throw std::invalid_argument("rectangle: size and spacing must be positive");
}

} // namespace

void check_master_count(const char* what, double count) {
    if (count <= static_cast<double>(max_masters)) return;
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", count);
    throw std::invalid_argument(std::string(what) + ": " + text + " masters; allowed: at most " +
                                std::to_string(max_masters));
}

double rectangle_master_count(const RectangleSpec& spec) {
    check_rectangle(spec);
    return (cell_count(spec.size_x, spec.spacing) + (spec.periodic_x ? 0 : 1)) *
           (cell_count(spec.size_y, spec.spacing) + (spec.periodic_y ? 0 : 1));
}

RectangleLattice rectangle_lattice(const RectangleSpec& spec) {
    check_master_count("rectangle", rectangle_master_count(spec));
    RectangleLattice lattice;
    lattice.cells_x = rounded_cells(spec.size_x, spec.spacing);
    lattice.cells_y = rounded_cells(spec.size_y, spec.spacing);
    // A periodic direction needs three images of a master apart, or a bond would meet itself.
    if ((spec.periodic_x && lattice.cells_x < 3) || (spec.periodic_y && lattice.cells_y < 3))
        throw std::invalid_argument("rectangle: a periodic direction needs at least 3 cells");
    lattice.step_x = spec.size_x / lattice.cells_x;
    lattice.step_y = spec.size_y / lattice.cells_y;
    return lattice;
}

ShellGeometry make_rectangle(const RectangleSpec& spec) {
    const RectangleLattice lattice = rectangle_lattice(spec);
    const int nx = lattice.cells_x + (spec.periodic_x ? 0 : 1);
    const int ny = lattice.cells_y + (spec.periodic_y ? 0 : 1);
    ShellGeometry g;
    g.spacing = std::min(lattice.step_x, lattice.step_y);
    g.position.reserve(3 * nx * ny);
    g.normal.reserve(3 * nx * ny);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            g.position.insert(g.position.end(), {i * lattice.step_x, j * lattice.step_y, 0.0});
            g.normal.insert(g.normal.end(), {0.0, 0.0, 1.0});
        }
    g.face_offset.push_back(0);
    for (int j = 0; j < lattice.cells_y; ++j)
        for (int i = 0; i < lattice.cells_x; ++i) {
            const int corner_i[4] = {i, i + 1, i + 1, i};
            const int corner_j[4] = {j, j, j + 1, j + 1};
            for (int c = 0; c < 4; ++c) {
                g.face_vertex.push_back((corner_j[c] % ny) * nx + corner_i[c] % nx);
                g.face_corner_position.insert(
                    g.face_corner_position.end(),
                    {corner_i[c] * lattice.step_x, corner_j[c] * lattice.step_y, 0.0});
            }
            g.face_offset.push_back(static_cast<int>(g.face_vertex.size()));
        }
    return g;
}

std::vector<int> select_box(const ShellGeometry& geometry, const Box& box) {
    // Tolerance relative to the spacing so that a box drawn on a lattice line catches it.
    const double tolerance = 1e-9 * std::max(geometry.spacing, 1.0);
    std::vector<int> selected;
    for (int i = 0; i < geometry.masters(); ++i) {
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
            const double x = geometry.position[3 * i + k];
            inside = inside && x >= box.lo[k] - tolerance && x <= box.hi[k] + tolerance;
        }
        if (inside) selected.push_back(i);
    }
    return selected;
}

std::vector<int> select_edge(const ShellGeometry& geometry, Edge edge) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double lo[3] = {inf, inf, inf}, hi[3] = {-inf, -inf, -inf};
    for (int i = 0; i < geometry.masters(); ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], geometry.position[3 * i + k]);
            hi[k] = std::max(hi[k], geometry.position[3 * i + k]);
        }
    Box box{{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
    switch (edge) {
    case Edge::x_min:
        box.hi[0] = lo[0];
        break;
    case Edge::x_max:
        box.lo[0] = hi[0];
        break;
    case Edge::y_min:
        box.hi[1] = lo[1];
        break;
    case Edge::y_max:
        box.lo[1] = hi[1];
        break;
    }
    return select_box(geometry, box);
}

} // namespace hmps
