#include "prescribed_motion.hpp"

#include "model.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hmps {

double PrescribedMotionSpec::travel(double time) const {
    const double t = stop >= 0.0 ? std::min(time, stop) : time;
    if (t <= ramp.start) return 0.0;
    const double since = t - ramp.start;
    if (ramp.duration <= 0.0) return since;
    if (since < ramp.duration) return 0.5 * since * since / ramp.duration;
    return since - 0.5 * ramp.duration;
}

double PrescribedMotionSpec::speed(double time) const {
    if (stop >= 0.0 && time >= stop) return 0.0;
    return ramp.factor(time);
}

void add_prescribed_motion(Model& model, const std::vector<PrescribedMotionSpec>& specs) {
    const auto fail = [](const char* what) {
        throw std::invalid_argument(std::string("prescribed motion: ") + what);
    };
    std::vector<bool> taken(model.masters, false);
    for (const Projection& p : model.projections)
        taken[p.master] = true;
    for (const PrescribedMotionSpec& spec : specs) {
        if (spec.masters.empty()) fail("selects no master");
        if (!(spec.ramp.start >= 0.0) || !(spec.ramp.duration >= 0.0))
            fail("ramp start and duration must be >= 0");
        if (spec.stop >= 0.0 && spec.stop < spec.ramp.start)
            fail("stop must not come before the ramp starts (negative stop: never)");
        for (double v : spec.velocity)
            if (!std::isfinite(v)) fail("velocity must be finite");
        for (int i : spec.masters) {
            if (i < 0 || i >= model.masters) fail("master index out of range");
            if (model.support[i] != Support::free) fail("a master is also pinned or clamped");
            if (taken[i]) fail("a master is also prescribed or partially supported elsewhere");
            taken[i] = true;
            model.inverse_mass[i] = 0.0;
            if (spec.hold_director) model.inverse_rotary_inertia[i] = 0.0;
        }
        model.prescribed.push_back(spec);
    }
}

void begin_prescribed_step(const Model& model, State& state, double dt) {
    const double t = state.time;
    for (const PrescribedMotionSpec& spec : model.prescribed) {
        const double advance = spec.travel(t + dt) - spec.travel(t);
        for (int i : spec.masters) {
            double* v = &state.velocity[3 * i];
            double work = -0.5 * model.mass[i] * vec3::dot(v, v); // leaves with the old velocity
            for (int k = 0; k < 3; ++k) {
                const double step = advance * spec.velocity[k];
                work -= 0.5 * state.force[3 * i + k] * step; // reaction at t, first half
                v[k] = step / dt;
            }
            state.external_work += work;
            if (!spec.hold_director) continue;
            std::copy_n(&model.reference_director[3 * i], 3, &state.director[3 * i]);
            if (model.rotations == Rotations::small) {
                std::fill_n(&state.theta[2 * i], 2, 0.0);
                std::fill_n(&state.theta_rate[2 * i], 2, 0.0);
            } else {
                std::fill_n(&state.angular_velocity[3 * i], 3, 0.0);
            }
        }
    }
}

void place_prescribed(const Model& model, State& state, double dt) {
    for (const PrescribedMotionSpec& spec : model.prescribed) {
        const double travel = spec.travel(state.time + dt);
        for (int i : spec.masters)
            for (int k = 0; k < 3; ++k)
                state.position[3 * i + k] =
                    model.reference_position[3 * i + k] + travel * spec.velocity[k];
    }
}

void finish_prescribed_step(const Model& model, State& state, double dt) {
    const double t = state.time;
    for (const PrescribedMotionSpec& spec : model.prescribed) {
        const double advance = spec.travel(t) - spec.travel(t - dt);
        const double speed = spec.speed(t);
        for (int i : spec.masters) {
            double* v = &state.velocity[3 * i];
            double work = 0.0;
            for (int k = 0; k < 3; ++k) {
                work -= 0.5 * state.force[3 * i + k] * advance * spec.velocity[k]; // second half
                v[k] = speed * spec.velocity[k];
            }
            work += 0.5 * model.mass[i] * vec3::dot(v, v); // arrives with the new velocity
            state.external_work += work;
        }
    }
}

void prescribed_reaction(const Model& model, const State& state, int index, double out[3]) {
    out[0] = out[1] = out[2] = 0.0;
    for (int i : model.prescribed.at(index).masters)
        for (int k = 0; k < 3; ++k)
            out[k] -= state.force[3 * i + k];
}

} // namespace hmps
