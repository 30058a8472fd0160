#include "solid_stability.hpp"

#include "lanczos.hpp"
#include "solid_step.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace hmps {

double solid_highest_frequency(const SolidModel& model, int iterations) {
    const std::size_t size = 3 * static_cast<std::size_t>(model.masters);
    std::vector<double> weight(size); // M^-1/2, 0 on fixed masters
    for (int i = 0; i < model.masters; ++i)
        for (int a = 0; a < 3; ++a)
            weight[3 * i + a] = std::sqrt(model.inverse_mass[i]);
    std::vector<double> y(size), scratch(9 * static_cast<std::size_t>(model.slaves));
    // M^-1/2 K M^-1/2 v with K the exact stiffness at rest.
    return std::sqrt(lanczos_largest_eigenvalue(
        weight, iterations, [&](const std::vector<double>& v, std::vector<double>& w) {
            for (std::size_t a = 0; a < size; ++a)
                y[a] = weight[a] * v[a];
            solid_rest_stiffness_apply(model, y, w, scratch);
            for (std::size_t a = 0; a < size; ++a)
                w[a] *= weight[a];
        }));
}

double solid_stable_time_step(const SolidModel& model) {
    const double omega = solid_highest_frequency(model);
    if (!(omega > 0.0)) throw std::invalid_argument("solid: every master is clamped");
    return 2.0 / omega;
}

} // namespace hmps
