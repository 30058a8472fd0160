#include "stability.hpp"

#include "contact.hpp"
#include "damping.hpp"
#include "forces.hpp"
#include "lanczos.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hmps {

namespace {

// Mass-weighted coordinates y of the system linearised about a configuration (positions and
// directors): per master 3 translations scaled by sqrt(m) and 2 director tilts along t1, t2,
// perpendicular to the director, scaled by sqrt(I); fixed ones have weight 0.
struct LinearisedSystem {
    const Model& model;
    std::vector<double> inverse_sqrt_mass; // 5 per master
    std::vector<double> tilt1, tilt2;      // 3 per master
    State about, probe;

    LinearisedSystem(const Model& m, const State& configuration)
        : model(m), about(configuration), probe(configuration) {
        // The stiffness only: rate-dependent forces (strain-rate damping) see no motion.
        zero_velocities(about);
        zero_velocities(probe);
        inverse_sqrt_mass.resize(5 * m.masters);
        tilt1 = m.tangent1, tilt2 = m.tangent2;
        for (int i = 0; i < m.masters; ++i) {
            for (int k = 0; k < 3; ++k)
                inverse_sqrt_mass[5 * i + k] = std::sqrt(m.inverse_mass[i]);
            for (int k = 3; k < 5; ++k)
                inverse_sqrt_mass[5 * i + k] = std::sqrt(m.inverse_rotary_inertia[i]);
            // A turned director tilts in its own tangent plane; an unturned one keeps the
            // reference tangents, so the estimate at rest is the same to the bit.
            const double* d = &about.director[3 * i];
            if (!std::equal(d, d + 3, &m.reference_director[3 * i]))
                vec3::perpendicular_pair(d, &tilt1[3 * i], &tilt2[3 * i]);
        }
    }

    // Mass-weighted generalised force at the configuration + epsilon * M^-1/2 y. The director
    // tilt d + a t1 + b t2 is a rotation to first order; the central difference in apply()
    // cancels the forces of a configuration that is not at rest.
    void weighted_force(const std::vector<double>& y, double epsilon, std::vector<double>& out) {
        const Model& m = model;
        for (int i = 0; i < m.masters; ++i) {
            const double* w = &inverse_sqrt_mass[5 * i];
            for (int k = 0; k < 3; ++k)
                probe.position[3 * i + k] =
                    about.position[3 * i + k] + epsilon * w[k] * y[5 * i + k];
            const double a = epsilon * w[3] * y[5 * i + 3], b = epsilon * w[4] * y[5 * i + 4];
            for (int k = 0; k < 3; ++k)
                probe.director[3 * i + k] =
                    about.director[3 * i + k] + a * tilt1[3 * i + k] + b * tilt2[3 * i + k];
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
                along1 += tilt1[3 * i + k] * g[k];
                along2 += tilt2[3 * i + k] * g[k];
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

} // namespace

double formula_time_step(const Model& model) {
    const double E = model.material.young, nu = model.material.poisson;
    const double rho = model.material.density, h = model.thickness;
    // Membrane waves: an upper estimate, 1.17 dx/c; measured dt_crit = 1.06-1.12 dx/c on the
    // bond-midpoint stencil (1.06 on the thick nu = 0.4 cantilever, 1.12 on a thin nu = 0.3
    // plate; its bond-row weights see the in-plane checkerboard whole), where the Lanczos
    // estimate below governs. A lower constant would cap thin sheets below their own limit
    // (1.10 cut cloth_drape's step by 7.5 %).
    const double wave_speed = std::sqrt(E / (rho * (1.0 - nu * nu)));
    const double membrane_limit = 1.17 * model.spacing / wave_speed;
    // Director rotation against transverse shear: omega^2 = k_s G h / (I per area), which is
    // 12 k_s G / (rho h^2) without rotary-inertia scaling. I/m = (I per area) / (rho h). The
    // bond shear's stabilization h^2 / (h^2 + alpha L^2) lowers it, least on the shortest bond.
    double inertia_to_mass = model.rotary_inertia[0] / model.mass[0];
    for (int i = 1; i < model.masters; ++i)
        inertia_to_mass = std::min(inertia_to_mass, model.rotary_inertia[i] / model.mass[i]);
    double longest_inverse_length = 0.0;
    for (double inverse_length : model.bond_inverse_length)
        longest_inverse_length = std::max(longest_inverse_length, inverse_length);
    const double shortest_bond = 1.0 / longest_inverse_length;
    const double stabilization =
        h * h / (h * h + model.shear_stabilization * shortest_bond * shortest_bond);
    const double omega_rotation =
        std::sqrt(model.shear_stiffness * stabilization / (rho * h * inertia_to_mass));
    return std::min(membrane_limit, 2.0 / omega_rotation);
}

double highest_frequency(const Model& model, int iterations) {
    return highest_frequency(model, make_rest_state(model), iterations);
}

double highest_frequency(const Model& model, const State& configuration, int iterations) {
    LinearisedSystem system(model, configuration);
    std::vector<double> scratch(system.inverse_sqrt_mass.size());
    return std::sqrt(
        lanczos_largest_eigenvalue(system.inverse_sqrt_mass, iterations,
                                   [&](const std::vector<double>& v, std::vector<double>& w) {
                                       system.apply(v, w, scratch);
                                   }));
}

double stable_time_step(const Model& model) {
    return stable_time_step(model, make_rest_state(model));
}

double stable_time_step(const Model& model, const State& initial) {
    return stable_time_step_from_elastic(model, elastic_time_step(model, initial));
}

double elastic_time_step(const Model& model, const State& initial) {
    const double omega_max = highest_frequency(model, initial);
    const double measured = omega_max > 0 ? 2.0 / omega_max : formula_time_step(model);
    return std::min(formula_time_step(model), measured);
}

double stable_time_step_from_elastic(const Model& model, double elastic) {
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
