// Reference mid-surface of a shell: masters at vertices of polygonal faces.
// The force kernel never sees this; build_model() turns it into stencils, so a new
// builder (curved panels, meshes) only has to fill this structure.
#pragma once

#include <vector>

namespace hmps {

struct ShellGeometry {
    std::vector<double> position; // 3 per master: reference position X_i (m)
    std::vector<double> normal;   // 3 per master: unit reference director D_i
    std::vector<int> face_offset; // faces + 1 offsets into face_vertex (CSR)
    std::vector<int> face_vertex; // master index of each face corner, counter-clockwise about D
    // 3 per face corner: the corner's reference position as seen from its face. Equal to
    // position[] except across a periodic seam, where it is the neighbouring image.
    std::vector<double> face_corner_position;
    double spacing = 0.0; // characteristic master spacing (m): min lattice step

    int masters() const { return static_cast<int>(position.size() / 3); }
    int faces() const { return static_cast<int>(face_offset.size()) - 1; }
};

// Most masters a shell may have: every int index into the per-stencil-entry arrays (up to
// about 54 values per master: three slaves per master on a triangle mesh, six stencil entries
// per slave, three values per entry) then fits. Builders throw std::invalid_argument beyond it.
constexpr long long max_masters = 1LL << 25;

// Throws std::invalid_argument("WHAT: ... masters; allowed: at most max_masters") when count
// (a double, so that a lattice far beyond any int is still counted) exceeds max_masters.
void check_master_count(const char* what, double count);

struct RectangleSpec {
    double size_x = 1.0, size_y = 1.0; // m
    double spacing = 0.1;              // requested spacing (m)
    bool periodic_x = false, periodic_y = false;
};

// Cell counts and actual steps of a rectangle lattice: the requested spacing is rounded
// to the nearest one that divides each side (at least one cell per side).
struct RectangleLattice {
    int cells_x = 0, cells_y = 0;
    double step_x = 0.0, step_y = 0.0;
};
RectangleLattice rectangle_lattice(const RectangleSpec& spec);

// The masters make_rectangle() would give, counted without building (any size, as a double).
double rectangle_master_count(const RectangleSpec& spec);

// Flat plate on [0, size_x] x [0, size_y] at z = 0 with normal +z, quadrilateral faces.
ShellGeometry make_rectangle(const RectangleSpec& spec);

// Axis-aligned box in reference coordinates, bounds inclusive.
struct Box {
    double lo[3], hi[3];
};
std::vector<int> select_box(const ShellGeometry& geometry, const Box& box);

// Masters on one face of the geometry's bounding box.
enum class Edge { x_min, x_max, y_min, y_max };
std::vector<int> select_edge(const ShellGeometry& geometry, Edge edge);

} // namespace hmps
