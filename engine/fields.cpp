#include "fields.hpp"

#include "kernel.hpp"
#include "vec3.hpp"

#include <cmath>

namespace hmps {

namespace {

double membrane_von_mises(const Model& model, const State& state, int slave) {
    const kernel::SlaveMeasures measures = kernel::slave_measures(model, state, slave);
    double n[3];
    kernel::plane_stress_resultant(model.membrane_stiffness, model.material.poisson, measures.eps,
                                   n);
    const double s11 = n[0] / model.thickness, s22 = n[1] / model.thickness;
    const double s12 = n[2] / model.thickness;
    return std::sqrt(s11 * s11 + s22 * s22 - s11 * s22 + 3 * s12 * s12);
}

// Area-weighted mean over each master's slaves of a per-slave value.
template <typename SlaveValue>
void average_to_masters(const Model& model, SlaveValue value, std::vector<double>& out) {
    std::vector<double> per_slave(model.slaves);
    for (int s = 0; s < model.slaves; ++s)
        per_slave[s] = value(s);
    for (int i = 0; i < model.masters; ++i) {
        double sum = 0, weight = 0;
        for (int k = model.gather_offset[i]; k < model.gather_offset[i + 1]; ++k) {
            const int s = model.entry_slave[model.gather_entry[k]];
            sum += model.slave_area[s] * per_slave[s];
            weight += model.slave_area[s];
        }
        out[i] = weight > 0 ? sum / weight : 0.0;
    }
}

} // namespace

void master_field(const Model& model, const State& state, Field field, std::vector<double>& out) {
    out.resize(model.masters);
    const auto energy_density = [&](int part) {
        return [&, part](int s) { return state.slave_energy[3 * s + part] / model.slave_area[s]; };
    };
    switch (field) {
    case Field::displacement:
    case Field::vertical_displacement:
        for (int i = 0; i < model.masters; ++i) {
            const double u[3] = {state.position[3 * i] - model.reference_position[3 * i],
                                 state.position[3 * i + 1] - model.reference_position[3 * i + 1],
                                 state.position[3 * i + 2] - model.reference_position[3 * i + 2]};
            out[i] = field == Field::displacement ? vec3::norm(u) : u[2];
        }
        return;
    case Field::membrane_energy_density:
        average_to_masters(model, energy_density(0), out);
        return;
    case Field::bending_energy_density:
        average_to_masters(model, energy_density(2), out);
        return;
    case Field::von_mises:
        average_to_masters(
            model, [&](int s) { return membrane_von_mises(model, state, s); }, out);
        return;
    case Field::director_angle:
        for (int i = 0; i < model.masters; ++i) {
            double c[3];
            vec3::cross(&state.director[3 * i], &model.reference_director[3 * i], c);
            out[i] = std::atan2(
                vec3::norm(c), vec3::dot(&state.director[3 * i], &model.reference_director[3 * i]));
        }
        return;
    }
}

} // namespace hmps
