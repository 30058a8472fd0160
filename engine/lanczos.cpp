#include "lanczos.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hmps {

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double sum = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
        sum += a[k] * b[k];
    return sum;
}

} // namespace

double lanczos_largest_eigenvalue(
    const std::vector<double>& present, int iterations,
    const std::function<void(const std::vector<double>& v, std::vector<double>& w)>& apply) {
    const std::size_t size = present.size();
    // Deterministic start with every present coordinate (a fixed linear congruence).
    std::vector<double> v(size), previous(size, 0.0), w(size);
    std::uint64_t seed = 0x2545F4914F6CDD1DULL;
    for (std::size_t a = 0; a < size; ++a) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        v[a] = present[a] != 0 ? static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5 : 0.0;
    }
    const double start_norm = std::sqrt(dot(v, v));
    if (start_norm == 0.0) return 0.0;
    for (double& x : v)
        x /= start_norm;

    std::vector<double> alpha, beta;
    double beta_previous = 0.0;
    for (int j = 0; j < iterations; ++j) {
        apply(v, w);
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
    return std::max(0.0, solver.eigenvalues().maxCoeff());
}

} // namespace hmps
