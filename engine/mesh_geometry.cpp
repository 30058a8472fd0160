#include "mesh_geometry.hpp"

#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hmps {

ShellGeometry make_mesh(const std::vector<double>& vertices, const std::vector<int>& triangles) {
    if (vertices.size() % 3 != 0 || triangles.size() % 3 != 0 || triangles.empty())
        throw std::invalid_argument(
            "mesh: needs 3 coordinates per vertex and 3 indices per triangle");
    check_master_count("mesh", static_cast<double>(vertices.size() / 3));
    const int n = static_cast<int>(vertices.size() / 3);
    ShellGeometry g;
    g.position = vertices;
    g.normal.assign(3 * n, 0.0);
    g.face_offset.push_back(0);
    double shortest = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < triangles.size(); t += 3) {
        const int triangle = static_cast<int>(t / 3);
        for (int c = 0; c < 3; ++c)
            if (triangles[t + c] < 0 || triangles[t + c] >= n)
                throw std::invalid_argument("mesh: triangle " + std::to_string(triangle) +
                                            " has a vertex index out of range");
        const double* a = &vertices[3 * triangles[t]];
        const double* b = &vertices[3 * triangles[t + 1]];
        const double* c = &vertices[3 * triangles[t + 2]];
        const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
        double twice_area[3];
        vec3::cross(ab, ac, twice_area);
        const double longest = std::max({vec3::norm(ab), vec3::norm(ac), vec3::norm(bc)});
        if (!(vec3::norm(twice_area) > 1e-10 * longest * longest))
            throw std::invalid_argument("mesh: triangle " + std::to_string(triangle) +
                                        " is degenerate");
        shortest = std::min({shortest, vec3::norm(ab), vec3::norm(ac), vec3::norm(bc)});
        for (int k = 0; k < 3; ++k) {
            const int v = triangles[t + k];
            for (int d = 0; d < 3; ++d)
                g.normal[3 * v + d] += twice_area[d]; // area-weighted
            g.face_vertex.push_back(v);
            g.face_corner_position.insert(g.face_corner_position.end(), &vertices[3 * v],
                                          &vertices[3 * v] + 3);
        }
        g.face_offset.push_back(static_cast<int>(g.face_vertex.size()));
    }
    for (int i = 0; i < n; ++i) {
        double* normal = &g.normal[3 * i];
        const double length = vec3::norm(normal);
        if (!(length > 0))
            throw std::invalid_argument("mesh: vertex " + std::to_string(i) +
                                        " belongs to no triangle (or its normals cancel)");
        for (int k = 0; k < 3; ++k)
            normal[k] /= length;
    }
    g.spacing = shortest;
    return g;
}

void place(ShellGeometry& geometry, const double rotation[9], const double translation[3]) {
    const auto apply = [&](double* x, bool shift) {
        const double r[3] = {x[0], x[1], x[2]};
        for (int k = 0; k < 3; ++k)
            x[k] = rotation[3 * k] * r[0] + rotation[3 * k + 1] * r[1] +
                   rotation[3 * k + 2] * r[2] + (shift ? translation[k] : 0.0);
    };
    for (std::size_t i = 0; i < geometry.position.size(); i += 3) {
        apply(&geometry.position[i], true);
        apply(&geometry.normal[i], false);
    }
    for (std::size_t c = 0; c < geometry.face_corner_position.size(); c += 3)
        apply(&geometry.face_corner_position[c], true);
}

} // namespace hmps
