#include "forces.hpp"

#include "contact.hpp"
#include "kernel.hpp"
#include "loads.hpp"

namespace hmps {

void compute_forces(const Model& model, State& state) {
    kernel::slave_pass(model, state);
    kernel::gather_pass(model, state, 0.0);
    if (!model.loads.empty()) apply_loads(model, state, 0.0);
    if (model.contact.active()) add_contact_forces(model, state);
}

void slave_membrane_strain(const Model& model, const State& state, int slave, double out[9]) {
    const kernel::SlaveMeasures s = kernel::slave_measures(model, state, slave);
    const double* t = &model.slave_tangent[6 * slave];
    // eps in the slave frame, (11, 22, 12) -> T eps T^T.
    const double eps[2][2] = {{s.eps[0], s.eps[2]}, {s.eps[2], s.eps[1]}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            double value = 0.0;
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                    value += t[3 * a + r] * eps[a][b] * t[3 * b + c];
            out[3 * r + c] = value;
        }
}

} // namespace hmps
