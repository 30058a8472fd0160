#include "solid_initial.hpp"

#include "initial.hpp"

#include <cmath>
#include <stdexcept>

namespace hmps {

void set_solid_uniform_velocity(const SolidModel& model, SolidState& state,
                                const double velocity[3]) {
    for (int i = 0; i < model.masters; ++i)
        for (int a = 0; a < 3; ++a)
            state.velocity[3 * i + a] = velocity[a];
    finish_solid_edit(model, state);
}

void set_solid_cantilever_mode(const SolidModel& model, SolidState& state, double clamp_x,
                               double length, double tip_velocity) {
    if (!(length > 0.0))
        throw std::invalid_argument("cantilever mode: the length must be positive");
    for (int i = 0; i < model.masters; ++i) {
        const double x = model.reference_position[3 * i] - clamp_x;
        state.velocity[3 * i + 2] = tip_velocity * cantilever_mode_shape(x, length);
    }
    finish_solid_edit(model, state);
}

} // namespace hmps
