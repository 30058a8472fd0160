#include "solid_diagnostics.hpp"

#include "vec3.hpp"

namespace hmps {

SolidEnergies solid_energies(const SolidModel& model, const SolidState& state) {
    SolidEnergies e;
    for (int i = 0; i < model.masters; ++i)
        e.kinetic +=
            0.5 * model.mass[i] * vec3::dot(&state.velocity[3 * i], &state.velocity[3 * i]);
    for (double w : state.slave_energy)
        e.strain += w;
    return e;
}

Momenta solid_momenta(const SolidModel& model, const SolidState& state) {
    Momenta p;
    for (int i = 0; i < model.masters; ++i) {
        const double* v = &state.velocity[3 * i];
        double moment[3];
        vec3::cross(&state.position[3 * i], v, moment);
        for (int a = 0; a < 3; ++a) {
            p.linear[a] += model.mass[i] * v[a];
            p.angular[a] += model.mass[i] * moment[a];
        }
    }
    return p;
}

} // namespace hmps
