#include "diagnostics.hpp"

#include "director.hpp"
#include "vec3.hpp"

#include <cmath>
#include <limits>

namespace hmps {

// Sums run serially in index order: diagnostics are identical for any thread count.
Energies energies(const Model& model, const State& state) {
    Energies e;
    e.external_work = state.external_work;
    e.dissipated = state.dissipated;
    for (int i = 0; i < model.masters; ++i) {
        e.kinetic_translational +=
            0.5 * model.mass[i] * vec3::dot(&state.velocity[3 * i], &state.velocity[3 * i]);
        if (model.rotations == Rotations::small) {
            const double* r = &state.theta_rate[2 * i];
            e.kinetic_rotational += 0.5 * model.rotary_inertia[i] * (r[0] * r[0] + r[1] * r[1]);
        } else {
            const double* w = &state.angular_velocity[3 * i];
            e.kinetic_rotational += 0.5 * model.rotary_inertia[i] * vec3::dot(w, w);
        }
    }
    for (int s = 0; s < model.slaves; ++s) {
        e.membrane += state.slave_energy[3 * s];
        e.shear += state.slave_energy[3 * s + 1];
        e.bending += state.slave_energy[3 * s + 2];
    }
    for (double u : state.contact_energy) // empty without contact
        e.contact += u;
    return e;
}

Momenta momenta(const Model& model, const State& state) {
    Momenta p;
    for (int i = 0; i < model.masters; ++i) {
        const double m = model.mass[i];
        const double* r = &state.position[3 * i];
        const double* v = &state.velocity[3 * i];
        double orbital[3], rate[3], spin[3];
        vec3::cross(r, v, orbital);
        director::director_rate(model, state, i, rate);
        vec3::cross(&state.director[3 * i], rate, spin);
        for (int k = 0; k < 3; ++k) {
            p.linear[k] += m * v[k];
            p.angular[k] += m * orbital[k] + model.rotary_inertia[i] * spin[k];
        }
    }
    return p;
}

RotationExtent max_rotation(const Model& model, const State& state) {
    RotationExtent extent;
    for (int i = 0; i < model.masters; ++i) {
        double value;
        if (model.rotations == Rotations::small) {
            const double* t = &state.theta[2 * i];
            value = std::sqrt(t[0] * t[0] + t[1] * t[1]);
        } else {
            const double* d = &state.director[3 * i];
            const double* D = &model.reference_director[3 * i];
            double c[3];
            vec3::cross(d, D, c);
            value = std::atan2(vec3::norm(c), vec3::dot(d, D));
        }
        if (value > extent.value || extent.master < 0) extent = {value, i};
    }
    return extent;
}

Health check_health(const Model& model, const State& state) {
    const auto finite = [](const std::vector<double>& values, int per_master, int i) {
        for (int k = 0; k < per_master; ++k)
            if (!std::isfinite(values[per_master * i + k])) return false;
        return true;
    };
    const bool small = model.rotations == Rotations::small;
    for (int i = 0; i < model.masters; ++i) {
        const bool ok = finite(state.position, 3, i) && finite(state.velocity, 3, i) &&
                        finite(state.director, 3, i) && finite(state.force, 3, i) &&
                        (small ? finite(state.theta, 2, i) && finite(state.theta_rate, 2, i)
                               : finite(state.angular_velocity, 3, i));
        if (!ok) return {Trouble::not_finite, i, std::numeric_limits<double>::quiet_NaN()};
    }
    if (small) {
        const RotationExtent extent = max_rotation(model, state);
        if (extent.value > model.options.small_rotation_bound)
            return {Trouble::rotation_bound, extent.master, extent.value};
    }
    return {};
}

void displacement(const Model& model, const State& state, int master, double out[3]) {
    for (int k = 0; k < 3; ++k)
        out[k] = state.position[3 * master + k] - model.reference_position[3 * master + k];
}

int nearest_master(const Model& model, const double point[3]) {
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int i = 0; i < model.masters; ++i) {
        const double* x = &model.reference_position[3 * i];
        const double d[3] = {x[0] - point[0], x[1] - point[1], x[2] - point[2]};
        const double distance = vec3::dot(d, d);
        if (distance < best_distance) best = i, best_distance = distance;
    }
    return best;
}

} // namespace hmps
