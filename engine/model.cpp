#include "model.hpp"

#include "edge_gradient.hpp"
#include "kernel.hpp"
#include "vec3.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace hmps {

namespace {

constexpr double shear_correction = 5.0 / 6.0; // k_s of docs/formulation.md §4

void check_settings(const ShellGeometry& geometry, const ModelSettings& s) {
    const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
    if (geometry.masters() < 3 || geometry.faces() < 1) fail("geometry: needs at least one face");
    if (!(s.thickness > 0.0)) fail("thickness must be positive");
    if (!(s.material.young > 0.0)) fail("Young's modulus must be positive");
    if (!(s.material.poisson > -1.0 && s.material.poisson < 0.5))
        fail("Poisson's ratio must lie in (-1, 0.5)");
    if (!(s.material.density > 0.0)) fail("density must be positive");
    if (!(s.shear_stabilization >= 0.0 && s.shear_stabilization <= 10.0))
        fail("shear stabilization must lie in [0, 10]");
    if (!(s.small_rotation_bound > 0.0 && s.small_rotation_bound < 1.0))
        fail("small-rotation bound must lie in (0, 1) rad");
    if (!s.support.empty() && static_cast<int>(s.support.size()) != geometry.masters())
        fail("support list must have one entry per master");
    check_damping(s.damping);
}

// Reference tangent frame of a master: t1 is the projection of the global x axis (or y
// when the normal is close to x), so every normal direction, -z included, gets a frame.
void master_frame(const double* normal, double* t1, double* t2) {
    const double x_axis[3] = {1, 0, 0}, y_axis[3] = {0, 1, 0};
    const double* seed = std::fabs(normal[0]) < 0.9 ? x_axis : y_axis;
    const double along = vec3::dot(seed, normal);
    for (int k = 0; k < 3; ++k)
        t1[k] = seed[k] - along * normal[k];
    const double length = vec3::norm(t1);
    for (int k = 0; k < 3; ++k)
        t1[k] /= length;
    vec3::cross(normal, t1, t2);
}

double face_area(const ShellGeometry& g, int face) {
    const int begin = g.face_offset[face], end = g.face_offset[face + 1];
    const double* p0 = &g.face_corner_position[3 * begin];
    double twice_area[3] = {0, 0, 0};
    for (int c = begin + 1; c + 1 < end; ++c) {
        const double* p1 = &g.face_corner_position[3 * c];
        const double* p2 = &g.face_corner_position[3 * (c + 1)];
        const double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        const double b[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double n[3];
        vec3::cross(a, b, n);
        for (int k = 0; k < 3; ++k)
            twice_area[k] += n[k];
    }
    return 0.5 * vec3::norm(twice_area);
}

// A slave's stencil: masters and their reference positions as seen from the bond.
struct StencilPoint {
    int master;
    Eigen::Vector3d position;
};

struct Bond {
    int a, b;                  // end masters
    std::vector<int> faces;    // faces sharing the bond (1 on a boundary, 2 inside)
    std::vector<int> corner_a; // corner index of master a in each face
    double area = 0.0;         // tributary area a_s
    double shear_area = 0.0;   // w_e: the faces' weights of the bond's tied shear (m^2)
};

// Weights alpha_e >= 0 of a polygon's edges (edge c from corner c to c + 1) for the bond
// shear, the nearest to the equal share 2 A / n with sum_e alpha_e t_e t_e^T = A I in the
// polygon's mean plane (t_e the unit edge vectors): a constant shear vector gamma, whose
// component along edge e is t_e . gamma, then costs k_s G h A |gamma|^2 / 2 in every
// direction. A square gives A / 2 to each edge, an equilateral triangle 2 A / 3 and a right
// triangle A to each leg and nothing to the hypotenuse. Edges whose weight would be negative
// get none, and the others are solved again (least squares when they cannot reach isotropy).
std::vector<double> polygon_shear_weights(const std::vector<Eigen::Vector3d>& corner, double area) {
    const int corners = static_cast<int>(corner.size());
    const auto at = [&](int c) { return corner[c % corners]; };
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int c = 1; c + 1 < corners; ++c)
        normal += (at(c) - at(0)).cross(at(c + 1) - at(0));
    normal.normalize();
    Eigen::Vector3d u = at(1) - at(0);
    u = (u - u.dot(normal) * normal).normalized();
    const Eigen::Vector3d v = normal.cross(u);
    Eigen::MatrixXd M(3, corners); // rows: t_u^2, t_v^2, t_u t_v of each edge
    for (int c = 0; c < corners; ++c) {
        const Eigen::Vector3d edge = at(c + 1) - at(c);
        Eigen::Vector2d t(edge.dot(u), edge.dot(v));
        t.normalize();
        M.col(c) << t[0] * t[0], t[1] * t[1], t[0] * t[1];
    }
    const Eigen::Vector3d isotropic(area, area, 0.0);
    std::vector<bool> active(corners, true);
    Eigen::VectorXd alpha(corners);
    for (int round = 0; round < corners; ++round) {
        Eigen::MatrixXd Ma = M;
        Eigen::VectorXd share = Eigen::VectorXd::Zero(corners);
        for (int c = 0; c < corners; ++c)
            if (active[c])
                share[c] = 2.0 * area / corners;
            else
                Ma.col(c).setZero();
        alpha = share + Ma.completeOrthogonalDecomposition().solve(isotropic - Ma * share);
        int most_negative = -1;
        for (int c = 0; c < corners; ++c)
            if (active[c] && alpha[c] < -1e-12 * area &&
                (most_negative < 0 || alpha[c] < alpha[most_negative]))
                most_negative = c;
        if (most_negative < 0) break;
        active[most_negative] = false;
    }
    std::vector<double> weights(corners);
    for (int c = 0; c < corners; ++c)
        weights[c] = active[c] ? std::max(alpha[c], 0.0) : 0.0;
    return weights;
}

// The bond shear's weight of every face edge (indexed by face corner: the edge from that
// corner to the next). Polygons weigh their own edges. Triangles are first paired into quads
// across a shared edge, which then carries no shear weight: a bond's tied shear is one
// constraint in the thin limit, and a triangle mesh has three bonds per master against three
// transverse unknowns (deflection and two tilts), so tying every bond locks, while the quads'
// two bonds per master do not. Pairs form across mutually longest edges first (a lattice split
// into right triangles gets its squares back, hypotenuses unweighted), then across the longest
// edge still free; a triangle left alone weighs its own three edges.
std::vector<double> edge_shear_weights(const ShellGeometry& g, const std::vector<double>& areas) {
    std::vector<double> weights(g.face_vertex.size(), 0.0);
    const auto corner_position = [&](int corner) {
        return Eigen::Vector3d(&g.face_corner_position[3 * corner]);
    };
    const auto is_triangle = [&](int f) { return g.face_offset[f + 1] - g.face_offset[f] == 3; };
    // The triangle across each triangle corner's edge, and that edge's length.
    std::map<std::pair<int, int>, std::vector<int>> edge_corners;
    for (int f = 0; f < g.faces(); ++f)
        if (is_triangle(f))
            for (int c = 0; c < 3; ++c) {
                const int a = g.face_vertex[g.face_offset[f] + c];
                const int b = g.face_vertex[g.face_offset[f] + (c + 1) % 3];
                edge_corners[std::minmax(a, b)].push_back(g.face_offset[f] + c);
            }
    std::vector<int> corner_face(g.face_vertex.size());
    for (int f = 0; f < g.faces(); ++f)
        for (int c = g.face_offset[f]; c < g.face_offset[f + 1]; ++c)
            corner_face[c] = f;
    const auto next_corner = [&](int corner) {
        const int f = corner_face[corner];
        return corner + 1 < g.face_offset[f + 1] ? corner + 1 : g.face_offset[f];
    };
    const auto edge_length = [&](int corner) {
        return (corner_position(next_corner(corner)) - corner_position(corner)).norm();
    };
    const auto across = [&](int corner) { // the other triangle's corner on this edge, or -1
        const int a = g.face_vertex[corner], b = g.face_vertex[next_corner(corner)];
        for (int other : edge_corners[std::minmax(a, b)])
            if (corner_face[other] != corner_face[corner]) return other;
        return -1;
    };
    const auto longest_corner = [&](int f, const std::vector<int>& partner) {
        int best = -1;
        for (int c = g.face_offset[f]; c < g.face_offset[f + 1]; ++c) {
            const int other = across(c);
            if (other < 0 || partner[corner_face[other]] >= 0) continue;
            if (best < 0 || edge_length(c) > edge_length(best)) best = c;
        }
        return best;
    };
    std::vector<int> partner(g.faces(), -1), shared(g.faces(), -1);
    const auto pair = [&](int corner, int other) {
        partner[corner_face[corner]] = corner_face[other];
        partner[corner_face[other]] = corner_face[corner];
        shared[corner_face[corner]] = corner;
        shared[corner_face[other]] = other;
    };
    for (int f = 0; f < g.faces(); ++f) {
        if (!is_triangle(f) || partner[f] >= 0) continue;
        const int c = longest_corner(f, partner);
        if (c < 0) continue;
        const int other = across(c);
        if (is_triangle(corner_face[other]) && longest_corner(corner_face[other], partner) == other)
            pair(c, other);
    }
    for (int f = 0; f < g.faces(); ++f) {
        if (!is_triangle(f) || partner[f] >= 0) continue;
        const int c = longest_corner(f, partner);
        if (c >= 0) pair(c, across(c));
    }
    for (int f = 0; f < g.faces(); ++f) {
        if (partner[f] >= 0 && partner[f] < f) continue;
        std::vector<int> edge_of;
        if (partner[f] < 0) {
            for (int c = g.face_offset[f]; c < g.face_offset[f + 1]; ++c)
                edge_of.push_back(c);
        } else {
            // The quad's edges in order: around this triangle from the shared edge's end, then
            // around the partner from its shared edge's end.
            for (const int start : {shared[f], shared[partner[f]]})
                for (int c = next_corner(start); c != start; c = next_corner(c))
                    edge_of.push_back(c);
        }
        std::vector<Eigen::Vector3d> corners;
        Eigen::Vector3d offset = Eigen::Vector3d::Zero();
        for (std::size_t k = 0; k < edge_of.size(); ++k) {
            // The partner's corners moved so that the shared edge's ends coincide with this
            // triangle's (they differ across a periodic seam).
            if (k == 2 && partner[f] >= 0)
                offset = corner_position(next_corner(edge_of[1])) - corner_position(edge_of[2]);
            corners.push_back(corner_position(edge_of[k]) + offset);
        }
        const double area = areas[f] + (partner[f] >= 0 ? areas[partner[f]] : 0.0);
        const std::vector<double> alpha = polygon_shear_weights(corners, area);
        for (std::size_t k = 0; k < edge_of.size(); ++k)
            weights[edge_of[k]] = alpha[k];
    }
    return weights;
}

std::vector<Bond> collect_bonds(const ShellGeometry& g, const std::vector<double>& areas) {
    const std::vector<double> shear_weights = edge_shear_weights(g, areas);
    std::vector<Bond> bonds;
    std::map<std::pair<int, int>, int> index;
    for (int f = 0; f < g.faces(); ++f) {
        const int begin = g.face_offset[f], end = g.face_offset[f + 1];
        const int corners = end - begin;
        for (int c = 0; c < corners; ++c) {
            const int ca = begin + c, cb = begin + (c + 1) % corners;
            const int a = g.face_vertex[ca], b = g.face_vertex[cb];
            const auto key = std::minmax(a, b);
            auto [it, inserted] =
                index.try_emplace({key.first, key.second}, static_cast<int>(bonds.size()));
            if (inserted) bonds.push_back(Bond{a, b, {}, {}, 0.0});
            Bond& bond = bonds[it->second];
            if (bond.faces.size() == 2)
                throw std::invalid_argument("geometry: an edge is shared by more than two faces");
            bond.faces.push_back(f);
            bond.corner_a.push_back(g.face_vertex[ca] == bond.a ? ca : cb);
            bond.area += areas[f] / corners;
            bond.shear_area += shear_weights[ca];
        }
    }
    return bonds;
}

std::vector<StencilPoint> bond_stencil(const ShellGeometry& g, const Bond& bond) {
    std::vector<StencilPoint> points;
    const auto corner_position = [&](int corner) {
        return Eigen::Vector3d(&g.face_corner_position[3 * corner]);
    };
    const Eigen::Vector3d anchor = corner_position(bond.corner_a[0]);
    // Ends first, then the other corners of the adjacent faces, each face's corners moved
    // so that master a sits where the first face sees it (matters across periodic seams).
    for (std::size_t k = 0; k < bond.faces.size(); ++k) {
        const int f = bond.faces[k];
        const Eigen::Vector3d shift = anchor - corner_position(bond.corner_a[k]);
        for (int c = g.face_offset[f]; c < g.face_offset[f + 1]; ++c) {
            const int master = g.face_vertex[c];
            const bool seen = std::any_of(points.begin(), points.end(), [&](const StencilPoint& p) {
                return p.master == master;
            });
            if (!seen) points.push_back({master, corner_position(c) + shift});
        }
    }
    std::stable_partition(points.begin(), points.end(), [&](const StencilPoint& p) {
        return p.master == bond.a || p.master == bond.b;
    });
    return points;
}

// The gradient weights B_j of a quadrilateral stencil (docs/formulation.md §3), offsets X_j in
// the slave frame (t1 along the bond, ends first). Along the bond the gradient is the ends'
// difference alone, (f_b - f_a) / L; across it, the least-squares fit of the other masters about
// the ends' mean value and that slope. This is the limit of least squares weighted towards the
// ends: equal weights would average the slope over the three rows of an interior stencil, whose
// factor (1 + 2 cos(k dx)) / 3 for a field of wavenumber k across the bond softens the plate
// (+2.4 % at dx = L/20 clamped, against +1.0 % with these weights).
std::vector<Eigen::Vector2d> bond_row_weights(const std::vector<Eigen::Vector2d>& offsets) {
    const Eigen::Vector2d middle = 0.5 * (offsets[0] + offsets[1]);
    const double length = offsets[1][0] - offsets[0][0];
    double yy = 0.0, y = 0.0, xy = 0.0;
    for (std::size_t j = 2; j < offsets.size(); ++j) {
        const Eigen::Vector2d x = offsets[j] - middle;
        yy += x[1] * x[1];
        y += x[1];
        xy += x[0] * x[1];
    }
    std::vector<Eigen::Vector2d> weights(offsets.size());
    weights[0] = {-1.0 / length, -0.5 * y / yy + xy / (yy * length)};
    weights[1] = {1.0 / length, -0.5 * y / yy - xy / (yy * length)};
    for (std::size_t j = 2; j < offsets.size(); ++j)
        weights[j] = {0.0, (offsets[j][1] - middle[1]) / yy};
    return weights;
}

// The transverse chords of one quadrilateral slave (AcrossBond::chords, Model::chord_*): the
// edges of the bond's faces from a bond end to another master. With e_k = (e1, e2) the unit
// direction of chord k in the slave frame, its Green strain is e1^2 eps_11 + 2 e1 e2 eps_12 +
// e2^2 eps_22 (and its turn c_k . t_k / |C_k|^2 the same form in kap); summed over the chords
// and solved for eps_22, that gives beta_k = 1 / (2 |C_k|^2 sum_k e2^2), p = sum_k e1^2 /
// sum_k e2^2, q = 2 sum_k e1 e2 / sum_k e2^2 (all 0 but beta on an orthogonal lattice).
void add_transverse_chords(const ShellGeometry& g, const Bond& bond,
                           const std::vector<StencilPoint>& points, const Eigen::Vector3d& t1,
                           const Eigen::Vector3d& t2, Model& m) {
    const int first = static_cast<int>(m.chord_coefficient.size());
    const int entry0 = m.stencil_offset[m.stencil_offset.size() - 2];
    const auto place_of = [&](int master) {
        return static_cast<int>(
            std::find_if(points.begin(), points.end(),
                         [&](const StencilPoint& p) { return p.master == master; }) -
            points.begin());
    };
    // (end, other) stencil places, in the order of the other master: on an interior lattice bond
    // chord c then runs to place c + 2, which the kernel's lanes rely on.
    std::vector<std::pair<int, int>> chords;
    for (const int f : bond.faces) {
        const int begin = g.face_offset[f], corners = g.face_offset[f + 1] - begin;
        for (int c = 0; c < corners; ++c) {
            const int u = g.face_vertex[begin + c], v = g.face_vertex[begin + (c + 1) % corners];
            const bool u_end = u == bond.a || u == bond.b, v_end = v == bond.a || v == bond.b;
            if (u_end == v_end) continue; // the bond itself, or an edge away from it
            chords.emplace_back(place_of(u_end ? u : v), place_of(u_end ? v : u));
        }
    }
    std::sort(chords.begin(), chords.end(),
              [](const auto& x, const auto& y) { return x.second < y.second; });
    double across = 0.0, along = 0.0, mixed = 0.0;
    for (const auto& [end, other] : chords) {
        const Eigen::Vector3d C = points[other].position - points[end].position;
        const Eigen::Vector2d e = Eigen::Vector2d(t1.dot(C), t2.dot(C)).normalized();
        const Eigen::Vector3d shift =
            (points[other].position - Eigen::Vector3d(&g.position[3 * points[other].master])) -
            (points[end].position - Eigen::Vector3d(&g.position[3 * points[end].master]));
        m.chord_entry.insert(m.chord_entry.end(), {entry0 + end, entry0 + other});
        m.chord_coefficient.push_back(0.5 / C.squaredNorm());
        m.chord_reference.push_back(C.squaredNorm());
        m.chord_curvature_reference.push_back(0.0); // set by the kernel's arithmetic
        m.chord_shift.insert(m.chord_shift.end(), shift.data(), shift.data() + 3);
        across += e[1] * e[1];
        along += e[0] * e[0];
        mixed += e[0] * e[1];
    }
    if (!(across > 0.0))
        throw std::invalid_argument("geometry: a slave has no chord across its bond");
    for (std::size_t k = first; k < m.chord_coefficient.size(); ++k)
        m.chord_coefficient[k] /= across;
    m.chord_tie.insert(m.chord_tie.end(), {along / across, 2.0 * mixed / across});
}

// The bond's faces as triangles of its stencil (edge_gradient.hpp), or none when a face is not
// a triangle (the lattices' quadrilaterals keep the least-squares weights).
std::vector<BondTriangle> bond_triangles(const ShellGeometry& g, const Bond& bond,
                                         const std::vector<StencilPoint>& points,
                                         const std::vector<double>& areas) {
    std::vector<BondTriangle> triangles;
    for (const int f : bond.faces) {
        if (g.face_offset[f + 1] - g.face_offset[f] != 3) return {};
        BondTriangle t{{0, 0, 0}, areas[f] / 3};
        for (int c = 0; c < 3; ++c) {
            const int master = g.face_vertex[g.face_offset[f] + c];
            const auto at = std::find_if(points.begin(), points.end(),
                                         [&](const StencilPoint& p) { return p.master == master; });
            t.corner[c] = static_cast<int>(at - points.begin());
        }
        triangles.push_back(t);
    }
    return triangles;
}

} // namespace

double Model::total_area() const {
    return std::accumulate(slave_area.begin(), slave_area.end(), 0.0);
}

double Model::total_mass() const {
    return std::accumulate(mass.begin(), mass.end(), 0.0);
}

Model build_model(const ShellGeometry& g, const ModelSettings& s) {
    check_settings(g, s);
    Model m;
    const int n = g.masters();
    m.masters = n;
    m.rotations = s.rotations;
    m.thickness = s.thickness;
    m.spacing = g.spacing;
    m.material = s.material;
    m.rotary_inertia_scaled = s.rotary_inertia_scaling;
    m.director_hourglass = s.director_hourglass;
    m.transverse_shear = s.transverse_shear;
    m.across_bond = s.across_bond;
    m.shear_stabilization = m.bond_shear() ? s.shear_stabilization : 0.0;
    m.options.small_rotation_bound = s.small_rotation_bound;

    const double E = s.material.young, nu = s.material.poisson, h = s.thickness;
    const double shear_modulus = E / (2.0 * (1.0 + nu));
    m.membrane_stiffness = E * h / (1.0 - nu * nu);
    m.shear_stiffness = shear_correction * shear_modulus * h;
    m.bending_stiffness = E * h * h * h / (12.0 * (1.0 - nu * nu));

    m.reference_position = g.position;
    m.reference_director.resize(3 * n);
    m.tangent1.resize(3 * n);
    m.tangent2.resize(3 * n);
    for (int i = 0; i < n; ++i) {
        double* d = &m.reference_director[3 * i];
        const double length = vec3::norm(&g.normal[3 * i]);
        if (!(length > 0.0)) throw std::invalid_argument("geometry: a master has a zero normal");
        for (int k = 0; k < 3; ++k)
            d[k] = g.normal[3 * i + k] / length;
        master_frame(d, &m.tangent1[3 * i], &m.tangent2[3 * i]);
    }

    // Tributary areas: each face gives an equal share to its corners (dx^2 inside, dx^2/2
    // on an edge, dx^2/4 at a corner of a square lattice).
    std::vector<double> areas(g.faces());
    std::vector<double> master_area(n, 0.0);
    for (int f = 0; f < g.faces(); ++f) {
        areas[f] = face_area(g, f);
        const int corners = g.face_offset[f + 1] - g.face_offset[f];
        for (int c = g.face_offset[f]; c < g.face_offset[f + 1]; ++c)
            master_area[g.face_vertex[c]] += areas[f] / corners;
    }
    const double rho = s.material.density;
    const double inertia_per_area =
        s.rotary_inertia_scaling ? std::max(h * h * h / 12.0, h * g.spacing * g.spacing / 9.0)
                                 : h * h * h / 12.0;
    m.mass.resize(n);
    m.rotary_inertia.resize(n);
    m.support = s.support.empty() ? std::vector<Support>(n, Support::free) : s.support;
    m.inverse_mass.resize(n);
    m.inverse_rotary_inertia.resize(n);
    for (int i = 0; i < n; ++i) {
        if (!(master_area[i] > 0.0))
            throw std::invalid_argument("geometry: a master belongs to no face");
        m.mass[i] = rho * h * master_area[i];
        m.rotary_inertia[i] = rho * inertia_per_area * master_area[i];
        m.inverse_mass[i] = m.support[i] == Support::free ? 1.0 / m.mass[i] : 0.0;
        m.inverse_rotary_inertia[i] =
            m.support[i] == Support::clamp ? 0.0 : 1.0 / m.rotary_inertia[i];
    }

    const std::vector<Bond> bonds = collect_bonds(g, areas);
    m.slaves = static_cast<int>(bonds.size());
    m.stencil_offset.assign(1, 0);
    m.chord_offset.assign(1, 0);
    m.slave_area.reserve(m.slaves);
    for (const Bond& bond : bonds) {
        const std::vector<StencilPoint> points = bond_stencil(g, bond);
        Eigen::Vector3d normal = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
        for (const StencilPoint& p : points) {
            normal += Eigen::Vector3d(&m.reference_director[3 * p.master]);
            centroid += p.position;
        }
        normal.normalize();
        centroid /= static_cast<double>(points.size());
        Eigen::Vector3d t1 = points[1].position - points[0].position;
        t1 -= t1.dot(normal) * normal;
        t1.normalize();
        const Eigen::Vector3d t2 = normal.cross(t1);

        std::vector<Eigen::Vector2d> offsets;
        Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
        for (const StencilPoint& p : points) {
            const Eigen::Vector3d x = p.position - centroid;
            offsets.emplace_back(t1.dot(x), t2.dot(x));
            A += offsets.back() * offsets.back().transpose();
        }
        // A degenerate (collinear) stencil cannot measure a surface gradient.
        if (A.determinant() < 1e-8 * A.trace() * A.trace())
            throw std::invalid_argument("geometry: a slave stencil is collinear");
        const Eigen::Matrix2d A_inverse = A.inverse(); // the hourglass fit's least squares
        // On triangles the edge-smoothed weights, which pass the patch test on any mesh.
        const std::vector<BondTriangle> triangles = bond_triangles(g, bond, points, areas);
        const std::vector<Eigen::Vector2d> weights =
            triangles.empty() ? bond_row_weights(offsets)
                              : edge_smoothed_weights(offsets, triangles);

        Eigen::Matrix<double, 3, 2> G0 = Eigen::Matrix<double, 3, 2>::Zero(), H0 = G0, shift = G0;
        Eigen::Vector3d director_sum = Eigen::Vector3d::Zero();
        for (std::size_t j = 0; j < points.size(); ++j) {
            const Eigen::Vector2d& B = weights[j];
            const int master = points[j].master;
            const Eigen::Vector3d D(&m.reference_director[3 * master]);
            m.stencil_master.push_back(master);
            m.stencil_weight.insert(m.stencil_weight.end(), {B[0], B[1]});
            if (s.director_hourglass) {
                const Eigen::Vector2d least_squares = A_inverse * offsets[j];
                m.stencil_position.insert(m.stencil_position.end(), {offsets[j][0], offsets[j][1]});
                m.hourglass_weight.insert(m.hourglass_weight.end(),
                                          {least_squares[0], least_squares[1]});
            }
            G0 += points[j].position * B.transpose();
            H0 += D * B.transpose();
            shift +=
                (points[j].position - Eigen::Vector3d(&g.position[3 * master])) * B.transpose();
            director_sum += D;
        }
        m.stencil_offset.push_back(static_cast<int>(m.stencil_master.size()));
        m.slave_area.push_back(bond.area);
        m.gradient_shift.insert(m.gradient_shift.end(), shift.data(), shift.data() + 6);
        const Eigen::Vector3d chord = points[1].position - points[0].position;
        const Eigen::Vector3d chord_shift =
            chord - (Eigen::Vector3d(&g.position[3 * points[1].master]) -
                     Eigen::Vector3d(&g.position[3 * points[0].master]));
        m.bond_inverse_length.push_back(1.0 / chord.norm());
        m.bond_shift.insert(m.bond_shift.end(), chord_shift.data(), chord_shift.data() + 3);
        const double bond_length = chord.norm();
        m.shear_weight.push_back(
            m.bond_shear() ? bond.shear_area / bond.area * h * h /
                                 (h * h + s.shear_stabilization * bond_length * bond_length)
                           : 1.0);
        const Eigen::Vector3d Ds0 = director_sum.normalized();
        const Eigen::Matrix2d metric = G0.transpose() * G0;
        const Eigen::Vector2d shear = G0.transpose() * Ds0;
        const Eigen::Matrix2d GH = G0.transpose() * H0;
        m.metric0.insert(m.metric0.end(), {metric(0, 0), metric(1, 1), metric(0, 1)});
        m.shear0.insert(m.shear0.end(), {shear[0], shear[1]});
        m.curvature0.insert(m.curvature0.end(), {GH(0, 0), GH(1, 1), 0.5 * (GH(0, 1) + GH(1, 0))});
        m.slave_tangent.insert(m.slave_tangent.end(), {t1[0], t1[1], t1[2], t2[0], t2[1], t2[2]});
        if (m.across_bond == AcrossBond::chords && triangles.empty())
            add_transverse_chords(g, bond, points, t1, t2, m);
        else
            m.chord_tie.insert(m.chord_tie.end(), {0.0, 0.0});
        m.chord_offset.push_back(static_cast<int>(m.chord_coefficient.size()));
    }

    const int entries = static_cast<int>(m.stencil_master.size());
    m.entry_slave.resize(entries);
    for (int s_index = 0; s_index < m.slaves; ++s_index)
        for (int e = m.stencil_offset[s_index]; e < m.stencil_offset[s_index + 1]; ++e)
            m.entry_slave[e] = s_index;
    m.gather_offset.assign(n + 1, 0);
    for (int e = 0; e < entries; ++e)
        ++m.gather_offset[m.stencil_master[e] + 1];
    std::partial_sum(m.gather_offset.begin(), m.gather_offset.end(), m.gather_offset.begin());
    m.gather_entry.resize(entries);
    std::vector<int> fill(m.gather_offset.begin(), m.gather_offset.end() - 1);
    for (int e = 0; e < entries; ++e)
        m.gather_entry[fill[m.stencil_master[e]]++] = e;
    m.gather_slave.resize(entries);
    m.gather_weight.resize(2 * entries);
    for (int k = 0; k < entries; ++k) {
        const int e = m.gather_entry[k];
        m.gather_slave[k] = m.entry_slave[e];
        m.gather_weight[2 * k] = m.stencil_weight[2 * e];
        m.gather_weight[2 * k + 1] = m.stencil_weight[2 * e + 1];
    }
    m.entry_shear.resize(2 * entries);
    for (int e = 0; e < entries; ++e) {
        const int place = e - m.stencil_offset[m.entry_slave[e]];
        m.entry_shear[2 * e] = !m.bond_shear() ? 0.0 : place == 0 ? -1.0 : place == 1 ? 1.0 : 0.0;
        m.entry_shear[2 * e + 1] = !m.bond_shear() || place < 2 ? 1.0 : 0.0;
    }
    m.gather_shear.resize(2 * entries);
    for (int k = 0; k < entries; ++k) {
        m.gather_shear[2 * k] = m.entry_shear[2 * m.gather_entry[k]];
        m.gather_shear[2 * k + 1] = m.entry_shear[2 * m.gather_entry[k] + 1];
    }
    // The gather's chord pairs: each chord appears at both its masters; per master the
    // pairs come in the order of their first chord and the terms in chord order (a fixed
    // order, as above).
    {
        struct ChordSide {
            int neighbour, slave;
            double shift[3], coefficient;
        };
        std::vector<std::vector<ChordSide>> sides(n);
        for (int s_index = 0; s_index < m.slaves; ++s_index)
            for (int k = m.chord_offset[s_index]; k < m.chord_offset[s_index + 1]; ++k) {
                const int end = m.stencil_master[m.chord_entry[2 * k]];
                const int other = m.stencil_master[m.chord_entry[2 * k + 1]];
                const double* shift = &m.chord_shift[3 * k];
                const double coefficient = m.chord_coefficient[k];
                sides[other].push_back({end, s_index, {shift[0], shift[1], shift[2]}, coefficient});
                sides[end].push_back(
                    {other, s_index, {-shift[0], -shift[1], -shift[2]}, coefficient});
            }
        m.chord_pair_offset.assign(1, 0);
        m.chord_term_offset.assign(1, 0);
        for (int i = 0; i < n; ++i) {
            std::vector<bool> taken(sides[i].size(), false);
            for (std::size_t a = 0; a < sides[i].size(); ++a) {
                if (taken[a]) continue;
                const ChordSide& pair = sides[i][a];
                m.chord_pair_master.push_back(pair.neighbour);
                m.chord_pair_shift.insert(m.chord_pair_shift.end(), pair.shift, pair.shift + 3);
                for (std::size_t b = a; b < sides[i].size(); ++b) {
                    const ChordSide& term = sides[i][b];
                    if (term.neighbour != pair.neighbour ||
                        !std::equal(term.shift, term.shift + 3, pair.shift))
                        continue;
                    taken[b] = true;
                    m.chord_term_slave.push_back(term.slave);
                    m.chord_term_coefficient.push_back(term.coefficient);
                }
                m.chord_term_offset.push_back(static_cast<int>(m.chord_term_slave.size()));
            }
            m.chord_pair_offset.push_back(static_cast<int>(m.chord_pair_master.size()));
        }
    }
    // Interior slaves: an interior bond's 6 masters and, with the chord strains, its 4 chords,
    // chord c from end 0 or 1 to place c + 2 (add_transverse_chords()).
    const bool tied = m.across_bond == AcrossBond::chords;
    const auto interior = [&](int s_index) {
        const int begin = m.stencil_offset[s_index], chord = m.chord_offset[s_index];
        if (m.stencil_offset[s_index + 1] - begin != 6) return false;
        if (m.chord_offset[s_index + 1] - chord != (tied ? 4 : 0)) return false;
        for (int c = 0; c < m.chord_offset[s_index + 1] - chord; ++c)
            if (m.chord_entry[2 * (chord + c) + 1] != begin + c + 2 ||
                m.chord_entry[2 * (chord + c)] > begin + 1)
                return false;
        return true;
    };
    for (int s_index = 0; s_index < m.slaves; ++s_index)
        (interior(s_index) ? m.interior_slaves : m.other_slaves).push_back(s_index);
    m.chord_shifted = std::any_of(m.chord_shift.begin(), m.chord_shift.end(),
                                  [](double shift) { return shift != 0.0; });

    for (int f = 0; f < g.faces(); ++f) {
        const int first = g.face_offset[f];
        for (int c = first + 1; c + 1 < g.face_offset[f + 1]; ++c)
            m.surface_triangles.insert(
                m.surface_triangles.end(),
                {g.face_vertex[first], g.face_vertex[c], g.face_vertex[c + 1]});
    }
    // The reference chord lengths by the kernel's own arithmetic, so a shell at rest is free of
    // membrane strain to the bit.
    for (int s_index = 0; s_index < m.slaves; ++s_index) {
        const kernel::SlaveGradients q =
            kernel::gradients(m, m.reference_position, m.reference_director, s_index);
        for (int k = m.chord_offset[s_index]; k < m.chord_offset[s_index + 1]; ++k) {
            const double* c = q.transverse[k - m.chord_offset[s_index]];
            m.chord_reference[k] = kernel::dot3(c, c);
            m.chord_curvature_reference[k] =
                kernel::dot3(c, q.transverse_turn[k - m.chord_offset[s_index]]);
        }
    }
    if (m.bond_shear()) {
        // The reference bond shear by the kernel's own arithmetic, so a shell at rest is free
        // of shear strain and force to the bit.
        for (int s_index = 0; s_index < m.slaves; ++s_index) {
            const kernel::SlaveGradients q =
                kernel::gradients(m, m.reference_position, m.reference_director, s_index);
            double ds[3];
            kernel::slave_director(m, q, ds);
            m.shear0[2 * s_index] = kernel::dot3(q.chord, ds) * m.bond_inverse_length[s_index];
            m.shear0[2 * s_index + 1] = 0.0;
        }
    }
    if (m.director_hourglass) {
        // The reference strains by the kernel's own arithmetic, so a shell at rest is free of
        // hourglass strain and force to the bit.
        m.hourglass_shear0.assign(2 * entries, 0.0);
        for (int s_index = 0; s_index < m.slaves; ++s_index) {
            const kernel::SlaveGradients q =
                kernel::gradients(m, m.reference_position, m.reference_director, s_index);
            for (int e = m.stencil_offset[s_index]; e < m.stencil_offset[s_index + 1]; ++e) {
                double r[3];
                kernel::hourglass_director(m, q, &m.reference_director[3 * m.stencil_master[e]], e,
                                           r);
                m.hourglass_shear0[2 * e] = vec3::dot(q.g1, r);
                m.hourglass_shear0[2 * e + 1] = vec3::dot(q.g2, r);
            }
        }
    }
    for (const LoadSpec& spec : s.loads)
        m.loads.push_back(make_load(m, spec));
    m.projections = make_projections(m, s.partial_supports);
    add_prescribed_motion(m, s.prescribed);
    m.options.damping = s.damping;
    m.contact = make_contact_model(m, s);
    m.options.friction = s.contact.friction;
    return m;
}

} // namespace hmps
