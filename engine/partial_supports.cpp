#include "partial_supports.hpp"

#include "model.hpp"
#include "state.hpp"

#include <Eigen/Dense>

#include <map>
#include <stdexcept>

namespace hmps {

namespace {

// Fixed directions collected for one master; the projector removes their span.
struct FixedDirections {
    std::vector<Eigen::Vector3d> translation, rotation;
};

Eigen::Matrix3d complement_projector(const std::vector<Eigen::Vector3d>& fixed) {
    // Orthonormal basis of span(fixed) by Gram-Schmidt, dropping dependent directions.
    std::vector<Eigen::Vector3d> basis;
    for (Eigen::Vector3d v : fixed) {
        for (const Eigen::Vector3d& b : basis)
            v -= v.dot(b) * b;
        if (v.norm() > 1e-9) basis.push_back(v.normalized());
    }
    Eigen::Matrix3d p = Eigen::Matrix3d::Identity();
    for (const Eigen::Vector3d& b : basis)
        p -= b * b.transpose();
    return p;
}

// Two unit vectors spanning the plane perpendicular to n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> plane_basis(const Eigen::Vector3d& n) {
    const Eigen::Vector3d seed =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d a = (seed - seed.dot(n) * n).normalized();
    return {a, n.cross(a)};
}

} // namespace

std::vector<Projection> make_projections(const Model& model,
                                         const std::vector<PartialSupportSpec>& specs) {
    std::map<int, FixedDirections> held;
    for (const PartialSupportSpec& spec : specs) {
        Eigen::Vector3d n(spec.normal);
        if (!(n.norm() > 0))
            throw std::invalid_argument("partial support: the normal must not be zero");
        if (spec.masters.empty()) throw std::invalid_argument("partial support: selects no master");
        n.normalize();
        const auto [a, b] = plane_basis(n);
        for (int i : spec.masters) {
            if (i < 0 || i >= model.masters)
                throw std::invalid_argument("partial support: master out of range");
            FixedDirections& fixed = held[i];
            if (spec.kind == PartialKind::symmetry) {
                fixed.translation.push_back(n);
                fixed.rotation.insert(fixed.rotation.end(), {a, b});
            } else {
                fixed.translation.insert(fixed.translation.end(), {a, b});
            }
        }
    }
    std::vector<Projection> projections;
    for (const auto& [master, fixed] : held) {
        Projection p;
        p.master = master;
        const Eigen::Matrix3d translation = complement_projector(fixed.translation);
        const Eigen::Matrix3d rotation = complement_projector(fixed.rotation);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                p.translation[3 * r + c] = translation(r, c);
                p.rotation[3 * r + c] = rotation(r, c);
            }
        // Small model: theta_rate gives the director rate t1 r1 + t2 r2 (at small theta). Keep
        // the part that an allowed rotation can produce, (P_w w) x D.
        const Eigen::Vector3d D(&model.reference_director[3 * master]);
        std::vector<Eigen::Vector3d> allowed_rates;
        for (int k = 0; k < 3; ++k)
            allowed_rates.push_back(rotation.col(k).cross(D));
        const Eigen::Matrix3d onto_allowed =
            Eigen::Matrix3d::Identity() - complement_projector(allowed_rates);
        Eigen::Matrix<double, 3, 2> tangents;
        tangents.col(0) = Eigen::Vector3d(&model.tangent1[3 * master]);
        tangents.col(1) = Eigen::Vector3d(&model.tangent2[3 * master]);
        const Eigen::Matrix2d theta = tangents.transpose() * onto_allowed * tangents;
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c)
                p.theta[2 * r + c] = theta(r, c);
        projections.push_back(p);
    }
    return projections;
}

void project_velocities(const Model& model, State& state) {
    const bool small = model.rotations == Rotations::small;
    for (const Projection& p : model.projections) {
        const auto project = [](const double* matrix, double* x, int n) {
            double y[3] = {0, 0, 0};
            for (int r = 0; r < n; ++r)
                for (int c = 0; c < n; ++c)
                    y[r] += matrix[n * r + c] * x[c];
            for (int r = 0; r < n; ++r)
                x[r] = y[r];
        };
        project(p.translation, &state.velocity[3 * p.master], 3);
        if (small)
            project(p.theta, &state.theta_rate[2 * p.master], 2);
        else
            project(p.rotation, &state.angular_velocity[3 * p.master], 3);
    }
}

} // namespace hmps
