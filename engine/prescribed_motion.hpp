// Prescribed motion of selected masters (a moving pin or clamp): their positions follow a
// given path; the reaction forces' work enters the energy balance as external work. A model
// without prescribed masters never calls into this file.
#pragma once

#include "loads.hpp"

#include <vector>

namespace hmps {

struct Model;
struct State;

struct PrescribedMotionSpec {
    std::vector<int> masters;
    double velocity[3] = {0, 0, 0}; // m/s, reached through the ramp
    Ramp ramp;                      // velocity factor over time (starts at 0)
    double stop = -1.0;             // s: motion stops here (negative: never)
    bool hold_director = false;     // true: the director is held at its reference (clamp)
};

} // namespace hmps
