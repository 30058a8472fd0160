#include "stability.hpp"

#include "damping.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "state.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hmps {

namespace {

// Mass-weighted coordinates y of the linearised system: per master 3 translations scaled by
// sqrt(m) and 2 director tilts along t1, t2 scaled by sqrt(I); fixed ones have weight 0.
struct LinearisedSystem {
    const Model& model;
    std::vector<double> inverse_sqrt_mass; // 5 per master
    State rest, probe;

    explicit LinearisedSystem(const Model& m) : model(m), rest(make_rest_state(m)), probe(rest) {
        inverse_sqrt_mass.resize(5 * m.masters);
        for (int i = 0; i < m.masters; ++i) {
            for (int k = 0; k < 3; ++k)
                inverse_sqrt_mass[5 * i + k] = std::sqrt(m.inverse_mass[i]);
            for (int k = 3; k < 5; ++k)
                inverse_sqrt_mass[5 * i + k] = std::sqrt(m.inverse_rotary_inertia[i]);
        }
    }

    // Mass-weighted generalised force at rest + epsilon * M^-1/2 y. At rest the forces vanish,
    // so the linear director tilt D + a t1 + b t2 gives the same stiffness as a rotation.
    void weighted_force(const std::vector<double>& y, double epsilon, std::vector<double>& out) {
        const Model& m = model;
        for (int i = 0; i < m.masters; ++i) {
            const double* w = &inverse_sqrt_mass[5 * i];
            for (int k = 0; k < 3; ++k)
                probe.position[3 * i + k] =
                    m.reference_position[3 * i + k] + epsilon * w[k] * y[5 * i + k];
            const double a = epsilon * w[3] * y[5 * i + 3], b = epsilon * w[4] * y[5 * i + 4];
            for (int k = 0; k < 3; ++k)
                probe.director[3 * i + k] = m.reference_director[3 * i + k] +
                                            a * m.tangent1[3 * i + k] + b * m.tangent2[3 * i + k];
        }
        compute_forces(m, probe);
        for (int i = 0; i < m.masters; ++i) {
            const double* w = &inverse_sqrt_mass[5 * i];
            const double* f = &probe.force[3 * i];
            const double* g = &probe.director_force[3 * i];
            for (int k = 0; k < 3; ++k)
                out[5 * i + k] = w[k] * f[k];
            double along1 = 0, along2 = 0;
            for (int k = 0; k < 3; ++k) {
                along1 += m.tangent1[3 * i + k] * g[k];
                along2 += m.tangent2[3 * i + k] * g[k];
            }
            out[5 * i + 3] = w[3] * along1;
            out[5 * i + 4] = w[4] * along2;
        }
    }

    // A y = M^-1/2 K M^-1/2 y by central differences; y has unit norm, and epsilon makes the
    // largest displacement 1e-7 of the spacing, far below any nonlinearity, far above round-off.
    void apply(const std::vector<double>& y, std::vector<double>& out,
               std::vector<double>& scratch) {
        double largest = 0;
        for (int i = 0; i < model.masters; ++i)
            for (int k = 0; k < 3; ++k)
                largest = std::max(largest, std::fabs(inverse_sqrt_mass[5 * i + k] * y[5 * i + k]));
        const double epsilon = largest > 0 ? 1e-7 * model.spacing / largest : 1e-7;
        weighted_force(y, epsilon, out);
        weighted_force(y, -epsilon, scratch);
        for (std::size_t a = 0; a < out.size(); ++a)
            out[a] = -(out[a] - scratch[a]) / (2 * epsilon);
    }
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double sum = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
        sum += a[k] * b[k];
    return sum;
}

} // namespace

double formula_time_step(const Model& model) {
    const double E = model.material.young, nu = model.material.poisson;
    const double rho = model.material.density, h = model.thickness;
    // Membrane waves: measured dt_crit = 1.17 dx/c on the bond-midpoint stencil.
    const double wave_speed = std::sqrt(E / (rho * (1.0 - nu * nu)));
    const double membrane_limit = 1.17 * model.spacing / wave_speed;
    // Director rotation against transverse shear: omega^2 = k_s G h / (I per area), which is
    // 12 k_s G / (rho h^2) without rotary-inertia scaling. I/m = (I per area) / (rho h).
    double inertia_to_mass = model.rotary_inertia[0] / model.mass[0];
    for (int i = 1; i < model.masters; ++i)
        inertia_to_mass = std::min(inertia_to_mass, model.rotary_inertia[i] / model.mass[i]);
    const double omega_rotation = std::sqrt(model.shear_stiffness / (rho * h * inertia_to_mass));
    return std::min(membrane_limit, 2.0 / omega_rotation);
}

double highest_frequency(const Model& model, int iterations) {
    LinearisedSystem system(model);
    const std::size_t size = system.inverse_sqrt_mass.size();
    // Deterministic start with every free coordinate present (a fixed linear congruence).
    std::vector<double> v(size), previous(size, 0.0), w(size), scratch(size);
    std::uint64_t seed = 0x2545F4914F6CDD1DULL;
    for (std::size_t a = 0; a < size; ++a) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        v[a] = system.inverse_sqrt_mass[a] > 0 ? static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5
                                               : 0.0;
    }
    const double start_norm = std::sqrt(dot(v, v));
    if (start_norm == 0.0) return 0.0; // everything fixed
    for (double& x : v)
        x /= start_norm;

    std::vector<double> alpha, beta;
    double beta_previous = 0.0;
    for (int j = 0; j < iterations; ++j) {
        system.apply(v, w, scratch);
        const double a = dot(w, v);
        for (std::size_t k = 0; k < size; ++k)
            w[k] -= a * v[k] + beta_previous * previous[k];
        alpha.push_back(a);
        const double b = std::sqrt(dot(w, w));
        if (b < 1e-12 * std::fabs(a)) break; // invariant subspace found: the Ritz values are exact
        beta.push_back(b);
        previous.swap(v);
        for (std::size_t k = 0; k < size; ++k)
            v[k] = w[k] / b;
        beta_previous = b;
    }
    const int k = static_cast<int>(alpha.size());
    Eigen::VectorXd diagonal = Eigen::Map<Eigen::VectorXd>(alpha.data(), k);
    Eigen::VectorXd off_diagonal = Eigen::Map<Eigen::VectorXd>(beta.data(), k - 1);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
    solver.computeFromTridiagonal(diagonal, off_diagonal, Eigen::EigenvaluesOnly);
    return std::sqrt(std::max(0.0, solver.eigenvalues().maxCoeff()));
}

double stable_time_step(const Model& model) {
    const double omega_max = highest_frequency(model);
    const double measured = omega_max > 0 ? 2.0 / omega_max : formula_time_step(model);
    const double elastic = std::min(formula_time_step(model), measured);
    // The penalty springs add their squared frequency to the elastic one (a master in contact
    // sees both); at rest out of contact the Lanczos estimate does not see them.
    const double undamped =
        model.contact.active()
            ? 2.0 / std::sqrt(4.0 / (elastic * elastic) + contact_frequency_squared(model))
            : elastic;
    // Strain-rate damping lowers the limit; mass damping (an exact decay) does not.
    return damped_time_step(model, undamped);
}

} // namespace hmps
