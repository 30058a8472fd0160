#include "kernel.hpp"

#include "director.hpp"

#include <cmath>

namespace hmps::kernel {

SlaveMeasures slave_measures(const Model& model, const State& state, int slave) {
    const SlaveGradients q = gradients(model, state.position, state.director, slave);
    double ds[3];
    slave_director(q, ds);
    return measures(model, slave, q, ds);
}

void slave_pass(const Model& model, State& state) {
#pragma omp parallel for schedule(static)
    for (int s = 0; s < model.slaves; ++s) {
        const SlaveGradients q = gradients(model, state.position, state.director, s);
        double ds[3];
        const double length = slave_director(q, ds);
        const SlaveMeasures m = measures(model, s, q, ds);

        const Resultants r = elastic_resultants(model, m);
        const double area = model.slave_area[s];
        work_densities(r, m, 0.5 * area, &state.slave_energy[3 * s]);
        write_slave_work(area, r, q, ds, length, &state.slave_work[15 * s]);
        if (model.director_hourglass)
            add_director_hourglass(model, q, state.director, s, state.slave_energy[3 * s + 1],
                                   &state.slave_work[15 * s], state.entry_director_work.data());
    }
}

void gather_pass(const Model& model, State& state, double kick_dt) {
    const bool small = model.rotations == Rotations::small;
    const bool hourglass = model.director_hourglass;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i) {
        double f[3] = {0, 0, 0}, g[3] = {0, 0, 0};
        for (int k = model.gather_offset[i]; k < model.gather_offset[i + 1]; ++k) {
            const int e = model.gather_entry[k];
            const double b1 = model.stencil_weight[2 * e], b2 = model.stencil_weight[2 * e + 1];
            const double* w = &state.slave_work[15 * model.entry_slave[e]];
            for (int c = 0; c < 3; ++c) {
                f[c] -= b1 * w[c] + b2 * w[3 + c];
                g[c] -= b1 * w[6 + c] + b2 * w[9 + c] + w[12 + c];
            }
            if (hourglass)
                for (int c = 0; c < 3; ++c)
                    g[c] -= state.entry_director_work[3 * e + c];
        }
        for (int c = 0; c < 3; ++c) {
            state.force[3 * i + c] = f[c];
            state.director_force[3 * i + c] = g[c];
        }
        if (kick_dt > 0.0) kick_master(model, state, i, kick_dt, small);
    }
}

void kick_pass(const Model& model, State& state, double dt) {
    const bool small = model.rotations == Rotations::small;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i)
        kick_master(model, state, i, dt, small);
}

} // namespace hmps::kernel
