#include "contact.hpp"

#include "model.hpp"
#include "stability.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hmps {

namespace {

// Any unit vector perpendicular to a unit axis (for a point exactly on a cylinder's axis).
void perpendicular(const double* axis, double* out) {
    const double x_axis[3] = {1, 0, 0}, y_axis[3] = {0, 1, 0};
    const double* seed = std::fabs(axis[0]) < 0.9 ? x_axis : y_axis;
    const double along = vec3::dot(seed, axis);
    for (int k = 0; k < 3; ++k)
        out[k] = seed[k] - along * axis[k];
    const double length = vec3::norm(out);
    for (int k = 0; k < 3; ++k)
        out[k] /= length;
}

const char* kind_name(ObstacleKind kind) {
    switch (kind) {
    case ObstacleKind::plane:
        return "plane";
    case ObstacleKind::sphere:
        return "sphere";
    case ObstacleKind::box:
        return "box";
    case ObstacleKind::cylinder:
        return "cylinder";
    }
    return "?";
}

bool all_finite(const double* v, int n) {
    return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

// Checks one obstacle and returns it with its axis normalised.
Obstacle checked_obstacle(const Obstacle& o, int index) {
    const std::string name =
        "obstacle " + std::to_string(index + 1) + " (" + kind_name(o.kind) + "): ";
    const auto fail = [&](const std::string& what) { throw std::invalid_argument(name + what); };
    if (!all_finite(o.center, 3))
        fail(o.kind == ObstacleKind::plane ? "point must be finite" : "center must be finite");
    Obstacle out = o;
    const auto normalise_axis = [&](const char* setting) {
        const double length = vec3::norm(o.axis);
        if (!all_finite(o.axis, 3) || !(length > 0.0))
            fail(std::string(setting) + " must be a non-zero vector");
        for (int k = 0; k < 3; ++k)
            out.axis[k] = o.axis[k] / length;
    };
    switch (o.kind) {
    case ObstacleKind::plane:
        normalise_axis("normal");
        break;
    case ObstacleKind::sphere:
        if (!(o.radius > 0.0) || !std::isfinite(o.radius)) fail("radius must be positive");
        break;
    case ObstacleKind::box:
        for (int k = 0; k < 3; ++k)
            if (!(o.half_extent[k] >= 0.0) || !std::isfinite(o.half_extent[k]))
                fail("min must not exceed max in any coordinate");
        break;
    case ObstacleKind::cylinder:
        normalise_axis("axis");
        if (!(o.radius > 0.0) || !std::isfinite(o.radius)) fail("radius must be positive");
        if (!(o.half_extent[0] > 0.0) || !std::isfinite(o.half_extent[0]))
            fail("length must be positive");
        break;
    }
    return out;
}

void check_non_negative(double value, const char* setting, const char* allowed) {
    if (!(value >= 0.0) || !std::isfinite(value))
        throw std::invalid_argument(std::string(setting) + " must be >= 0" + allowed);
}

} // namespace

double signed_distance(const Obstacle& o, const double point[3], double normal[3]) {
    const double y[3] = {point[0] - o.center[0], point[1] - o.center[1], point[2] - o.center[2]};
    switch (o.kind) {
    case ObstacleKind::plane:
        std::copy_n(o.axis, 3, normal);
        return vec3::dot(y, o.axis);
    case ObstacleKind::sphere: {
        const double r = vec3::norm(y);
        if (r > 0.0)
            for (int k = 0; k < 3; ++k)
                normal[k] = y[k] / r;
        else
            normal[0] = 0, normal[1] = 0, normal[2] = 1;
        return r - o.radius;
    }
    case ObstacleKind::box: {
        double q[3], outside[3], sign[3];
        for (int k = 0; k < 3; ++k) {
            sign[k] = y[k] >= 0.0 ? 1.0 : -1.0;
            q[k] = std::fabs(y[k]) - o.half_extent[k];
            outside[k] = std::max(q[k], 0.0);
        }
        const double out = vec3::norm(outside);
        if (out > 0.0) {
            for (int k = 0; k < 3; ++k)
                normal[k] = sign[k] * outside[k] / out;
            return out;
        }
        // Inside: the nearest face.
        const int face = static_cast<int>(std::max_element(q, q + 3) - q);
        for (int k = 0; k < 3; ++k)
            normal[k] = k == face ? sign[k] : 0.0;
        return q[face];
    }
    case ObstacleKind::cylinder: {
        const double* a = o.axis;
        const double s = vec3::dot(y, a);
        double radial[3];
        for (int k = 0; k < 3; ++k)
            radial[k] = y[k] - s * a[k];
        const double rho = vec3::norm(radial);
        if (rho > 0.0)
            for (int k = 0; k < 3; ++k)
                radial[k] /= rho;
        else
            perpendicular(a, radial);
        const double side = s >= 0.0 ? 1.0 : -1.0;
        const double radial_gap = rho - o.radius, axial_gap = std::fabs(s) - o.half_extent[0];
        if (radial_gap > 0.0 || axial_gap > 0.0) {
            const double r = std::max(radial_gap, 0.0), z = std::max(axial_gap, 0.0);
            const double out = std::hypot(r, z);
            for (int k = 0; k < 3; ++k)
                normal[k] = (r * radial[k] + z * side * a[k]) / out;
            return out;
        }
        if (radial_gap >= axial_gap) {
            std::copy_n(radial, 3, normal);
            return radial_gap;
        }
        for (int k = 0; k < 3; ++k)
            normal[k] = side * a[k];
        return axial_gap;
    }
    }
    return 0.0;
}

// Contact frequency over the highest elastic one for the default stiffness. A bounce then
// lasts about 2.5 steps at 0.9 of the stable step, and one bounce of a one-sided spring
// changes the energy of the masters involved by up to about 50 % at that resolution
// (omega_c dt = 1.27); 0.25 would cut that to about 4 % for 4 times the penetration.
constexpr double contact_frequency_ratio = 1.0;

double default_contact_stiffness(const Model& model) {
    const double omega = contact_frequency_ratio * 2.0 / formula_time_step(model);
    return model.material.density * model.thickness * omega * omega;
}

ContactModel make_contact_model(const Model& model, const ModelSettings& settings) {
    const ContactSettings& c = settings.contact;
    check_non_negative(c.stiffness, "contact.stiffness", " (0: automatic)");
    check_non_negative(c.friction, "contact.friction", "");
    check_non_negative(c.distance, "contact.distance", " (0: half the thickness)");
    check_non_negative(settings.self_contact.distance, "self_contact.distance", " (0: automatic)");
    check_non_negative(settings.self_contact.stiffness, "self_contact.stiffness",
                       " (0: the contact stiffness)");
    ContactModel out;
    for (std::size_t k = 0; k < settings.obstacles.size(); ++k)
        out.obstacles.push_back(checked_obstacle(settings.obstacles[k], static_cast<int>(k)));
    if (out.obstacles.empty() && !settings.self_contact.enabled) return out;

    const double automatic = default_contact_stiffness(model);
    out.skin = c.distance > 0.0 ? c.distance : 0.5 * model.thickness;
    out.stiffness = c.stiffness > 0.0 ? c.stiffness : automatic;
    if (!out.obstacles.empty()) {
        // Tributary area A_i = m_i / (rho h), so k_i / m_i = stiffness / (rho h) everywhere.
        const double per_mass = out.stiffness / (model.material.density * model.thickness);
        out.master_stiffness.resize(model.masters);
        for (int i = 0; i < model.masters; ++i)
            out.master_stiffness[i] = per_mass * model.mass[i];
    }
    out.self = make_self_contact_model(model, settings.self_contact,
                                       c.stiffness > 0.0 ? c.stiffness : 0.25 * automatic);
    return out;
}

Penetration deepest_penetration(const Model& model, const State& state) {
    Penetration deepest;
    for (int i = 0; i < model.masters; ++i)
        for (std::size_t k = 0; k < model.contact.obstacles.size(); ++k) {
            double normal[3];
            const double distance =
                signed_distance(model.contact.obstacles[k], &state.position[3 * i], normal);
            if (deepest.master < 0 || distance < deepest.distance)
                deepest = {i, static_cast<int>(k), distance};
        }
    return deepest;
}

void allocate_contact_buffers(const Model& model, State& state) {
    if (!model.contact.active()) return;
    state.contact_energy.assign(model.masters, 0.0);
    if (!model.contact.obstacles.empty()) state.contact_normal_force.assign(3 * model.masters, 0.0);
    if (model.contact.self.enabled) allocate_self_contact_buffers(model, state);
}

void add_contact_forces(const Model& model, State& state) {
    const ContactModel& c = model.contact;
    if (c.obstacles.empty()) {
        std::fill(state.contact_energy.begin(), state.contact_energy.end(), 0.0);
    } else {
#pragma omp parallel for schedule(static)
        for (int i = 0; i < model.masters; ++i) {
            const double* x = &state.position[3 * i];
            const double k = c.master_stiffness[i];
            double f[3] = {0, 0, 0}, energy = 0.0;
            bool touching = false;
            for (const Obstacle& o : c.obstacles) {
                double n[3];
                const double p = c.skin - signed_distance(o, x, n);
                if (!(p > 0.0)) continue;
                touching = true;
                for (int a = 0; a < 3; ++a)
                    f[a] += k * p * n[a];
                energy += 0.5 * k * p * p;
            }
            // Forces of masters out of contact stay untouched (not even + 0.0, which would
            // turn a -0.0 into +0.0), so such masters step bit for bit as without obstacles.
            for (int a = 0; a < 3; ++a) {
                if (touching) state.force[3 * i + a] += f[a];
                state.contact_normal_force[3 * i + a] = f[a];
            }
            state.contact_energy[i] = energy;
        }
    }
    if (c.self.enabled) add_self_contact_forces(model, state);
}

void apply_friction(const Model& model, State& state, double dt, double kicked_dt) {
    const double mu = model.options.friction;
    // Serial in master order: the dissipated sum is the same for any thread count.
    for (int i = 0; i < model.masters; ++i) {
        const double* fn = &state.contact_normal_force[3 * i];
        const double pressing = vec3::norm(fn);
        if (!(pressing > 0.0) || model.inverse_mass[i] == 0.0) continue;
        double* v = &state.velocity[3 * i];
        const double normal[3] = {fn[0] / pressing, fn[1] / pressing, fn[2] / pressing};
        const double along = vec3::dot(v, normal);
        double tangential[3];
        for (int k = 0; k < 3; ++k)
            tangential[k] = v[k] - along * normal[k];
        const double sliding = vec3::norm(tangential);
        if (!(sliding > 0.0)) continue;
        const double change = std::min(sliding, dt * mu * pressing * model.inverse_mass[i]);
        // Energy removed: m change (t . v_before) - m change^2 / 2 for the impulse -change t
        // acting on v_before = v - kicked_dt f / m (see contact.hpp).
        double before = 0.0;
        for (int k = 0; k < 3; ++k)
            before += tangential[k] / sliding *
                      (v[k] - kicked_dt * model.inverse_mass[i] * state.force[3 * i + k]);
        for (int k = 0; k < 3; ++k)
            v[k] -= change * tangential[k] / sliding;
        state.dissipated += model.mass[i] * change * (before - 0.5 * change);
    }
}

double contact_frequency_squared(const Model& model) {
    const ContactModel& c = model.contact;
    double largest = 0.0;
    for (std::size_t i = 0; i < c.master_stiffness.size(); ++i)
        largest = std::max(largest, c.master_stiffness[i] * model.inverse_mass[i]);
    return largest + (c.self.enabled ? self_contact_frequency_squared(model) : 0.0);
}

} // namespace hmps
