#include "damping.hpp"

#include "kernel.hpp"
#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hmps {

void check_damping(const DampingSettings& damping) {
    if (!(damping.mass >= 0.0 && std::isfinite(damping.mass)))
        throw std::invalid_argument("damping.mass must be a finite value >= 0 (1/s)");
    if (!(damping.strain_rate >= 0.0 && std::isfinite(damping.strain_rate)))
        throw std::invalid_argument("damping.strain_rate must be a finite value >= 0 (s)");
    if (!(damping.start >= 0.0 && std::isfinite(damping.start)))
        throw std::invalid_argument("damping.start must be a finite time >= 0 (s)");
}

void damp_velocities(const Model& model, State& state, double dt) {
    const double factor = std::exp(-model.options.damping.mass * dt);
    const double removed_fraction = 1.0 - factor * factor;
    const bool small = model.rotations == Rotations::small;
    double kinetic = 0.0; // serial sum in master order: identical for any thread count
    for (int i = 0; i < model.masters; ++i) {
        if (model.inverse_mass[i] > 0.0) {
            double* v = &state.velocity[3 * i];
            kinetic += 0.5 * model.mass[i] * vec3::dot(v, v);
            for (int k = 0; k < 3; ++k)
                v[k] *= factor;
        }
        if (model.inverse_rotary_inertia[i] > 0.0) {
            double* rate = small ? &state.theta_rate[2 * i] : &state.angular_velocity[3 * i];
            const int count = small ? 2 : 3;
            double squared = 0.0;
            for (int k = 0; k < count; ++k) {
                squared += rate[k] * rate[k];
                rate[k] *= factor;
            }
            kinetic += 0.5 * model.rotary_inertia[i] * squared;
        }
    }
    state.dissipated += removed_fraction * kinetic;
}

void remember_configuration(State& state) {
    if (state.previous_strain_valid && state.position == state.previous_position &&
        state.director == state.previous_director)
        return;
    std::copy(state.position.begin(), state.position.end(), state.previous_position.begin());
    std::copy(state.director.begin(), state.director.end(), state.previous_director.begin());
    state.previous_strain_valid = false;
}

namespace {

// A slave's measures as State::previous_strain holds them (strain_measures values).
void store_measures(const kernel::SlaveMeasures& m, double* out) {
    for (int k = 0; k < 3; ++k) {
        out[k] = m.eps[k];
        out[5 + k] = m.kap[k];
    }
    for (int k = 0; k < 2; ++k)
        out[3 + k] = m.gam[k];
}

// Elastic and viscous work of slave s, whose stencil has size masters (0: any number), so
// the gradients unroll for the lattice's 6 and 4 as in the slave pass.
template <int size>
void viscous_slave(const Model& model, State& state, int s, double viscous_factor) {
    const kernel::SlaveGradients q =
        kernel::gradients<size>(model, state.position, state.director, s);
    double ds[3];
    const double length = kernel::slave_director(model, q, ds);
    const kernel::SlaveMeasures m = kernel::measures(model, s, q, ds);
    // Strain increments of the step; differences of the objective measures, so a rigid
    // step gives zero to round-off.
    double* strain = &state.previous_strain[strain_measures * s];
    if (!state.previous_strain_valid) {
        const kernel::SlaveGradients start =
            kernel::gradients<size>(model, state.previous_position, state.previous_director, s);
        double ds_start[3];
        kernel::slave_director(model, start, ds_start);
        store_measures(kernel::measures(model, s, start, ds_start), strain);
    }
    kernel::SlaveMeasures increment;
    for (int k = 0; k < 3; ++k) {
        increment.eps[k] = m.eps[k] - strain[k];
        increment.kap[k] = m.kap[k] - strain[5 + k];
    }
    for (int k = 0; k < 2; ++k)
        increment.gam[k] = m.gam[k] - strain[3 + k];
    store_measures(m, strain);

    const double area = model.slave_area[s];
    const double shear_weight = model.shear_weight[s];
    kernel::Resultants r = kernel::elastic_resultants(model, m, shear_weight);
    kernel::work_densities(r, m, 0.5 * area, &state.slave_energy[3 * s]);
    const kernel::Resultants viscous =
        kernel::elastic_resultants(model, increment, shear_weight, viscous_factor);
    double work[3]; // a_s sigma_v : (strain increment), >= 0 as C is positive definite
    kernel::work_densities(viscous, increment, area, work);
    state.slave_dissipation[s] = work[0] + work[1] + work[2];
    for (int k = 0; k < 3; ++k) {
        r.n[k] += viscous.n[k];
        r.m[k] += viscous.m[k];
    }
    for (int k = 0; k < 2; ++k)
        r.q[k] += viscous.q[k];
    double* slave_work = &state.slave_work[kernel::slave_work_size * s];
    const kernel::BasicSlaveReference<double> reference = kernel::slave_reference(model, s);
    kernel::write_slave_work(area, kernel::gradient_resultants(r, q, reference), q, ds, length,
                             model.bond_inverse_length[s], model.bond_shear(), slave_work);
    kernel::write_chord_resultants(area, r, q, slave_work);
    if (model.director_hourglass)
        kernel::add_director_hourglass(model, q, state.director, s, state.slave_energy[3 * s + 1],
                                       slave_work, state.entry_director_work.data());
}

} // namespace

void viscous_slave_pass(const Model& model, State& state, double dt) {
    const double viscous_factor = model.options.damping.strain_rate / dt;
#pragma omp parallel for schedule(static)
    for (int s = 0; s < model.slaves; ++s) {
        switch (model.stencil_offset[s + 1] - model.stencil_offset[s]) {
        case 6:
            viscous_slave<6>(model, state, s, viscous_factor);
            break;
        case 4:
            viscous_slave<4>(model, state, s, viscous_factor);
            break;
        default:
            viscous_slave<0>(model, state, s, viscous_factor);
        }
    }
    // This configuration's measures are in previous_strain: they stand for the next step's
    // start while nothing moves the state before it (remember_configuration()).
    std::copy(state.position.begin(), state.position.end(), state.previous_position.begin());
    std::copy(state.director.begin(), state.director.end(), state.previous_director.begin());
    state.previous_strain_valid = true;
    double work = 0.0; // serial sum in slave order: identical for any thread count
    for (int s = 0; s < model.slaves; ++s)
        work += state.slave_dissipation[s];
    // The viscous forces of this step act in the kicks around its end, on the mean of this
    // and the next half-step velocity, so booking 3/4 of this step's viscous work and 1/4 of
    // the previous one's matches the kinetic energy they remove to O(dt^2); booking this
    // step's alone is off by dt/4 times the dissipation rate, O(dt). Both weights are >= 0,
    // so state.dissipated never decreases.
    state.dissipated += 0.75 * work + 0.25 * state.viscous_work;
    state.viscous_work = work;
}

double damped_time_step(const Model& model, double undamped_dt) {
    const double zeta = model.options.damping.strain_rate / undamped_dt; // (2/dt) tau / 2
    if (zeta == 0.0) return undamped_dt;
    return undamped_dt * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

} // namespace hmps
