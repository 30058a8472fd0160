#include "loads.hpp"

#include "director.hpp"
#include "model.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace hmps {

namespace {

// Orders line masters along the direction of their largest reference extent.
std::vector<int> ordered_along_line(const Model& model, std::vector<int> masters) {
    int axis = 0;
    double widest = -1;
    for (int k = 0; k < 3; ++k) {
        double lo = INFINITY, hi = -INFINITY;
        for (int i : masters) {
            lo = std::min(lo, model.reference_position[3 * i + k]);
            hi = std::max(hi, model.reference_position[3 * i + k]);
        }
        if (hi - lo > widest) widest = hi - lo, axis = k;
    }
    std::stable_sort(masters.begin(), masters.end(), [&](int a, int b) {
        return model.reference_position[3 * a + axis] < model.reference_position[3 * b + axis];
    });
    return masters;
}

double distance(const Model& model, int a, int b) {
    const double* x = &model.reference_position[3 * a];
    const double* y = &model.reference_position[3 * b];
    return std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]);
}

void add_pressure(const Model& model, double pressure, std::vector<double>& force,
                  const std::vector<double>& position) {
    // p n dA over each triangle at the current positions, a third to each corner.
    for (std::size_t t = 0; t < model.surface_triangles.size(); t += 3) {
        const int a = model.surface_triangles[t], b = model.surface_triangles[t + 1],
                  c = model.surface_triangles[t + 2];
        const double* ra = &position[3 * a];
        const double* rb = &position[3 * b];
        const double* rc = &position[3 * c];
        const double ab[3] = {rb[0] - ra[0], rb[1] - ra[1], rb[2] - ra[2]};
        const double ac[3] = {rc[0] - ra[0], rc[1] - ra[1], rc[2] - ra[2]};
        double area_vector[3];
        vec3::cross(ab, ac, area_vector); // twice the area, along the face normal
        for (int k = 0; k < 3; ++k) {
            const double share = pressure * area_vector[k] / 6.0;
            force[3 * a + k] += share;
            force[3 * b + k] += share;
            force[3 * c + k] += share;
        }
    }
}

double power(const std::vector<double>& force, const std::vector<double>& velocity) {
    double sum = 0;
    for (std::size_t k = 0; k < force.size(); ++k)
        sum += force[k] * velocity[k];
    return sum;
}

bool has_moment(const Model& model) {
    return std::any_of(model.loads.begin(), model.loads.end(),
                       [](const Load& load) { return load.kind == LoadKind::moment; });
}

// Director rate of master i at the start of a step of length dt that has just ended, from
// the half-step rates, which the drift kept constant: the start director is the end one
// turned back (finite), or comes from theta - dt theta_rate (small).
void start_director_rate(const Model& model, const State& state, int i, double dt, double out[3]) {
    if (model.rotations == Rotations::finite) {
        const double* w = &state.angular_velocity[3 * i];
        double d[3] = {state.director[3 * i], state.director[3 * i + 1], state.director[3 * i + 2]};
        const double rate = vec3::norm(w);
        if (rate > 0.0) {
            const double axis[3] = {w[0] / rate, w[1] / rate, w[2] / rate};
            vec3::rotate(d, axis, -rate * dt);
        }
        vec3::cross(w, d, out);
        return;
    }
    const double r1 = state.theta_rate[2 * i], r2 = state.theta_rate[2 * i + 1];
    const double tx = state.theta[2 * i] - dt * r1, ty = state.theta[2 * i + 1] - dt * r2;
    // dd/dtheta at the start theta, as director::theta_jacobian.
    const double c = std::max(std::sqrt(std::max(0.0, 1.0 - tx * tx - ty * ty)), 1e-12);
    const double* t1 = &model.tangent1[3 * i];
    const double* t2 = &model.tangent2[3 * i];
    const double* D = &model.reference_director[3 * i];
    for (int k = 0; k < 3; ++k)
        out[k] = (t1[k] - tx / c * D[k]) * r1 + (t2[k] - ty / c * D[k]) * r2;
}

// Power of the external director forces with the director rates at the start (dt > 0) or
// the end (dt = 0) of a step.
double director_power(const Model& model, const State& state, double dt) {
    double sum = 0;
    for (int i = 0; i < model.masters; ++i) {
        const double* f = &state.external_director_force[3 * i];
        if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0) continue;
        double rate[3];
        if (dt > 0.0)
            start_director_rate(model, state, i, dt, rate);
        else
            director::director_rate(model, state, i, rate);
        sum += vec3::dot(f, rate);
    }
    return sum;
}

} // namespace

Load make_load(const Model& model, const LoadSpec& spec) {
    Load load;
    load.kind = spec.kind;
    std::copy_n(spec.vector, 3, load.vector);
    load.pressure = spec.pressure;
    load.ramp = spec.ramp;
    if (!(spec.ramp.start >= 0.0) || !(spec.ramp.duration >= 0.0))
        throw std::invalid_argument("load ramp: start and duration must be >= 0");
    if (!(spec.ramp.end > spec.ramp.start + spec.ramp.duration))
        throw std::invalid_argument("load ramp: end must come after start + duration");
    for (int i : spec.masters)
        if (i < 0 || i >= model.masters)
            throw std::invalid_argument("load: master index out of range");
    switch (spec.kind) {
    case LoadKind::gravity:
    case LoadKind::pressure:
        return load;
    case LoadKind::surface:
        load.masters.resize(model.masters);
        std::iota(load.masters.begin(), load.masters.end(), 0);
        for (int i = 0; i < model.masters; ++i) // tributary area = m / (rho h)
            load.weights.push_back(model.mass[i] / (model.material.density * model.thickness));
        return load;
    case LoadKind::point:
        if (spec.masters.empty()) throw std::invalid_argument("point load: selects no master");
        load.masters = spec.masters;
        load.weights.assign(spec.masters.size(), 1.0 / static_cast<double>(spec.masters.size()));
        return load;
    case LoadKind::moment: {
        // Shared by tributary area, so an end moment on an edge is uniform per unit length: an
        // equal share would overload the corner masters and twist the edge.
        if (spec.masters.empty()) throw std::invalid_argument("moment load: selects no master");
        load.masters = spec.masters;
        double area = 0.0;
        for (int i : spec.masters)
            area += model.mass[i];
        for (int i : spec.masters)
            load.weights.push_back(model.mass[i] / area);
        return load;
    }
    case LoadKind::line: {
        if (spec.masters.size() < 2)
            throw std::invalid_argument("line load: needs at least 2 masters");
        load.masters = ordered_along_line(model, spec.masters);
        const std::size_t n = load.masters.size();
        load.weights.assign(n, 0.0);
        for (std::size_t k = 0; k + 1 < n; ++k) { // half of each segment to either end
            const double half = 0.5 * distance(model, load.masters[k], load.masters[k + 1]);
            load.weights[k] += half;
            load.weights[k + 1] += half;
        }
        return load;
    }
    }
    return load;
}

void apply_loads(const Model& model, State& state, double work_dt) {
    std::vector<double>& external = state.external_force;
    std::vector<double>& external_director = state.external_director_force;
    const bool moments = has_moment(model);
    if (work_dt > 0.0) {
        state.external_work += 0.5 * work_dt * power(external, state.velocity);
        if (moments) state.external_work += 0.5 * work_dt * director_power(model, state, work_dt);
    }
    std::fill(external.begin(), external.end(), 0.0);
    if (moments) std::fill(external_director.begin(), external_director.end(), 0.0);
    for (const Load& load : model.loads) {
        const double factor = load.ramp.factor(state.time);
        if (factor == 0.0) continue;
        switch (load.kind) {
        case LoadKind::gravity:
            for (int i = 0; i < model.masters; ++i)
                for (int k = 0; k < 3; ++k)
                    external[3 * i + k] += factor * model.mass[i] * load.vector[k];
            break;
        case LoadKind::pressure:
            add_pressure(model, factor * load.pressure, external, state.position);
            break;
        case LoadKind::surface:
        case LoadKind::point:
        case LoadKind::line:
            for (std::size_t m = 0; m < load.masters.size(); ++m)
                for (int k = 0; k < 3; ++k)
                    external[3 * load.masters[m] + k] += factor * load.weights[m] * load.vector[k];
            break;
        case LoadKind::moment:
            for (std::size_t m = 0; m < load.masters.size(); ++m) {
                const int i = load.masters[m];
                const double scale = factor * load.weights[m];
                const double torque[3] = {scale * load.vector[0], scale * load.vector[1],
                                          scale * load.vector[2]};
                double f[3];
                vec3::cross(torque, &state.director[3 * i], f);
                for (int k = 0; k < 3; ++k)
                    external_director[3 * i + k] += f[k];
            }
            break;
        }
    }
    if (work_dt > 0.0) {
        state.external_work += 0.5 * work_dt * power(external, state.velocity);
        if (moments) state.external_work += 0.5 * work_dt * director_power(model, state, 0.0);
    }
    for (std::size_t k = 0; k < external.size(); ++k)
        state.force[k] += external[k];
    if (moments)
        for (std::size_t k = 0; k < external_director.size(); ++k)
            state.director_force[k] += external_director[k];
}

} // namespace hmps
