#include "initial.hpp"

#include "director.hpp"
#include "vec3.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hmps {

namespace {

// Sets the director rate of master i to the rigid-body rate omega x d.
void set_director_rate(const Model& model, State& state, int i, const double omega[3]) {
    double rate[3];
    vec3::cross(omega, &state.director[3 * i], rate);
    if (model.rotations == Rotations::finite) {
        for (int k = 0; k < 3; ++k)
            state.angular_velocity[3 * i + k] = omega[k];
        return;
    }
    // Least squares J theta_rate = omega x d with J = dd/dtheta (exact for theta = 0).
    double j1[3], j2[3];
    director::theta_jacobian(model, state, i, j1, j2);
    const double a11 = vec3::dot(j1, j1), a12 = vec3::dot(j1, j2), a22 = vec3::dot(j2, j2);
    const double b1 = vec3::dot(j1, rate), b2 = vec3::dot(j2, rate);
    const double det = a11 * a22 - a12 * a12;
    state.theta_rate[2 * i] = (a22 * b1 - a12 * b2) / det;
    state.theta_rate[2 * i + 1] = (a11 * b2 - a12 * b1) / det;
}

// splitmix64: a portable, seedable generator, so a seed gives the same state everywhere.
struct SplitMix64 {
    std::uint64_t x;
    double symmetric() { // uniform in [-1, 1)
        std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        z ^= z >> 31;
        return 2.0 * static_cast<double>(z >> 11) * 0x1.0p-53 - 1.0;
    }
};

// Tangent basis perpendicular to the current director of master i.
void director_tangents(const Model& model, const State& state, int i, double e1[3], double e2[3]) {
    const double* d = &state.director[3 * i];
    const double* t1 = &model.tangent1[3 * i];
    const double along = vec3::dot(t1, d);
    for (int k = 0; k < 3; ++k)
        e1[k] = t1[k] - along * d[k];
    const double length = vec3::norm(e1);
    for (int k = 0; k < 3; ++k)
        e1[k] /= length;
    vec3::cross(d, e1, e2);
}

} // namespace

void set_uniform_velocity(const Model& model, State& state, const double velocity[3]) {
    for (int i = 0; i < model.masters; ++i)
        for (int k = 0; k < 3; ++k)
            state.velocity[3 * i + k] = velocity[k];
    finish_state_edit(model, state);
}

void set_rigid_spin(const Model& model, State& state, const double omega[3],
                    const double center[3]) {
    for (int i = 0; i < model.masters; ++i) {
        const double* r = &state.position[3 * i];
        const double arm[3] = {r[0] - center[0], r[1] - center[1], r[2] - center[2]};
        vec3::cross(omega, arm, &state.velocity[3 * i]);
        set_director_rate(model, state, i, omega);
    }
    finish_state_edit(model, state);
}

double cantilever_mode_shape(double x, double length) {
    const double kl = 1.875104; // first root of cos(kL) cosh(kL) = -1
    const double sigma = (std::cosh(kl) + std::cos(kl)) / (std::sinh(kl) + std::sin(kl));
    const auto mode = [&](double at) {
        const double k = kl / length * at;
        return std::cosh(k) - std::cos(k) - sigma * (std::sinh(k) - std::sin(k));
    };
    return mode(x) / mode(length);
}

void set_cantilever_mode(const Model& model, State& state, double clamp_x, double length,
                         double tip_velocity) {
    for (int i = 0; i < model.masters; ++i) {
        const double x = model.reference_position[3 * i] - clamp_x;
        state.velocity[3 * i + 2] = tip_velocity * cantilever_mode_shape(x, length);
    }
    finish_state_edit(model, state);
}

void set_rigid_rotation(const Model& model, State& state, const double axis[3], double angle,
                        const double center[3]) {
    const double length = vec3::norm(axis);
    const double unit[3] = {axis[0] / length, axis[1] / length, axis[2] / length};
    for (int i = 0; i < model.masters; ++i) {
        double* r = &state.position[3 * i];
        double arm[3] = {r[0] - center[0], r[1] - center[1], r[2] - center[2]};
        vec3::rotate(arm, unit, angle);
        for (int k = 0; k < 3; ++k)
            r[k] = center[k] + arm[k];
        vec3::rotate(&state.velocity[3 * i], unit, angle);
        double* d = &state.director[3 * i];
        vec3::rotate(d, unit, angle);
        if (model.rotations == Rotations::small) {
            state.theta[2 * i] = vec3::dot(&model.tangent1[3 * i], d);
            state.theta[2 * i + 1] = vec3::dot(&model.tangent2[3 * i], d);
        } else {
            vec3::rotate(&state.angular_velocity[3 * i], unit, angle);
        }
    }
    finish_state_edit(model, state);
}

void add_random_perturbation(const Model& model, State& state, const RandomPerturbation& p) {
    SplitMix64 random{p.seed};
    for (int i = 0; i < model.masters; ++i) {
        for (int k = 0; k < 3; ++k)
            state.position[3 * i + k] += p.displacement * random.symmetric();
        for (int k = 0; k < 3; ++k)
            state.velocity[3 * i + k] += p.velocity * random.symmetric();
        const double tilt[2] = {p.rotation * random.symmetric(), p.rotation * random.symmetric()};
        const double spin[2] = {p.angular_velocity * random.symmetric(),
                                p.angular_velocity * random.symmetric()};
        if (model.rotations == Rotations::small) {
            for (int k = 0; k < 2; ++k) {
                state.theta[2 * i + k] += tilt[k];
                state.theta_rate[2 * i + k] += spin[k];
            }
            continue;
        }
        double e1[3], e2[3];
        director_tangents(model, state, i, e1, e2);
        double* d = &state.director[3 * i];
        double* w = &state.angular_velocity[3 * i];
        // Tilt: rotate d about the tangent axis (-tilt[1] e1 + tilt[0] e2) by its length,
        // so d moves by about tilt[0] e1 + tilt[1] e2.
        double axis[3];
        for (int k = 0; k < 3; ++k)
            axis[k] = -tilt[1] * e1[k] + tilt[0] * e2[k];
        const double angle = vec3::norm(axis);
        for (int k = 0; k < 3; ++k)
            w[k] += spin[0] * e1[k] + spin[1] * e2[k];
        if (angle > 0.0) {
            for (int k = 0; k < 3; ++k)
                axis[k] /= angle;
            vec3::rotate(d, axis, angle);
            vec3::rotate(w, axis, angle);
        }
    }
    finish_state_edit(model, state);
}

std::vector<int> checkerboard_signs(const ShellGeometry& geometry) {
    const int n = geometry.masters();
    // Neighbours along face edges: a breadth-first walk colours each from the one before.
    std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
    for (int f = 0; f < geometry.faces(); ++f) {
        const int begin = geometry.face_offset[f], end = geometry.face_offset[f + 1];
        for (int c = begin; c < end; ++c) {
            const int a = geometry.face_vertex[c];
            const int b = geometry.face_vertex[c + 1 < end ? c + 1 : begin];
            neighbours[a].push_back(b);
            neighbours[b].push_back(a);
        }
    }
    std::vector<int> sign(static_cast<std::size_t>(n), 0), queue;
    queue.reserve(static_cast<std::size_t>(n));
    for (int start = 0; start < n; ++start) {
        if (sign[start] != 0) continue;
        sign[start] = 1;
        queue.assign(1, start);
        for (std::size_t next = 0; next < queue.size(); ++next) {
            const int i = queue[next];
            for (int j : neighbours[i]) {
                if (sign[j] == sign[i])
                    throw std::invalid_argument(
                        "checkerboard: the faces admit none "
                        "(masters " +
                        std::to_string(i) + " and " + std::to_string(j) +
                        " share an edge and a colour); it needs a quadrilateral lattice with an "
                        "even number of cells around any closed ring");
                if (sign[j] == 0) {
                    sign[j] = -sign[i];
                    queue.push_back(j);
                }
            }
        }
    }
    return sign;
}

void set_checkerboard_velocity(const Model& model, State& state, const std::vector<int>& signs,
                               const double velocity[3]) {
    if (static_cast<int>(signs.size()) != model.masters)
        throw std::invalid_argument("checkerboard: one sign per master needed");
    for (int i = 0; i < model.masters; ++i)
        for (int k = 0; k < 3; ++k)
            state.velocity[3 * i + k] = signs[i] * velocity[k];
    finish_state_edit(model, state);
}

} // namespace hmps
