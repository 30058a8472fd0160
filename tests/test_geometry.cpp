// The rectangle lattice builder and reference-coordinate selections.
#include "engine/geometry.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace hmps;

TEST_CASE("a spacing that does not divide the size is rounded to one that does", "[geometry]") {
    const RectangleLattice lattice = rectangle_lattice({10.0, 5.0, 0.333});
    CHECK(lattice.cells_x == 30);
    CHECK(lattice.cells_y == 15);
    CHECK(lattice.step_x == Approx(10.0 / 30));
    CHECK(lattice.step_y == Approx(5.0 / 15));
    const RectangleLattice uneven = rectangle_lattice({1.0, 0.3, 0.25});
    CHECK(uneven.cells_x == 4);
    CHECK(uneven.cells_y == 1); // 0.3 / 0.25 rounds to one cell of 0.3
    CHECK(uneven.step_y == Approx(0.3));
}

TEST_CASE("a rectangle has (nx+1)(ny+1) masters, nx*ny quads and +z normals", "[geometry]") {
    const ShellGeometry g = make_rectangle({2.0, 1.0, 0.5});
    CHECK(g.masters() == 5 * 3);
    CHECK(g.faces() == 4 * 2);
    CHECK(g.spacing == Approx(0.5));
    for (int i = 0; i < g.masters(); ++i)
        CHECK(g.normal[3 * i + 2] == 1.0);
    // Corners as seen from the faces equal the master positions without periodic seams.
    for (std::size_t c = 0; c < g.face_vertex.size(); ++c)
        for (int k = 0; k < 3; ++k)
            CHECK(g.face_corner_position[3 * c + k] == g.position[3 * g.face_vertex[c] + k]);
}

TEST_CASE("a periodic rectangle wraps its faces across the seam", "[geometry]") {
    const ShellGeometry g = make_rectangle({1.0, 1.0, 0.25, true, true});
    CHECK(g.masters() == 16);
    CHECK(g.faces() == 16);
    // The last face in x reaches past x = 1 to the image of the first column.
    const int last = 3;
    const int corner = g.face_offset[last] + 1;
    CHECK(g.face_vertex[corner] == 0);
    CHECK(g.face_corner_position[3 * corner] == Approx(1.0));
    CHECK_THROWS_AS(make_rectangle({1.0, 1.0, 0.5, true, false}), std::invalid_argument);
}

TEST_CASE("edges and boxes select the masters on them", "[geometry]") {
    const ShellGeometry g = make_rectangle({2.0, 1.0, 0.5});
    CHECK(select_edge(g, Edge::x_min).size() == 3);
    CHECK(select_edge(g, Edge::x_max).size() == 3);
    CHECK(select_edge(g, Edge::y_min).size() == 5);
    CHECK(select_edge(g, Edge::y_max).size() == 5);
    for (int i : select_edge(g, Edge::x_max))
        CHECK(g.position[3 * i] == Approx(2.0));
    const Box box{{0.4, 0.4, -1}, {1.1, 0.6, 1}};
    CHECK(select_box(g, box).size() == 2); // x = 0.5, 1.0 at y = 0.5
    const Box empty{{0.1, 0.1, -1}, {0.2, 0.2, 1}};
    CHECK(select_box(g, empty).empty());
}

TEST_CASE("invalid rectangles are rejected", "[geometry]") {
    CHECK_THROWS_AS(rectangle_lattice({0.0, 1.0, 0.1}), std::invalid_argument);
    CHECK_THROWS_AS(rectangle_lattice({1.0, 1.0, -0.1}), std::invalid_argument);
}
