// Kick-drift-kick leapfrog for positions and directors (docs/formulation.md §5-6).
#pragma once

#include "pointer_spring.hpp"
#include "stability.hpp"
#include "state.hpp"

#include <span>

namespace hmps {

// One step of length dt. Expects forces valid for the current state; leaves them valid.
// A held pointer spring adds its force after the others at t + dt (pointer_spring.hpp); the
// step is then never the bare kernel's.
void step(const Model& model, State& state, double dt, HeldPointerSpring* spring = nullptr);

// `count` steps, bit for bit as `count` calls of step(). After step k (1-based) the position
// of watched[w] is in watched_positions[3 * (watched.size() * (k - 1) + w) ..], which must
// hold 3 * watched.size() * count values (none when nothing is watched). On a bare model the
// steps share one parallel region and a step has two barriers instead of three forks: the
// second half kick of a step, the first of the next and the drift are one loop over masters.
// With a held pointer spring every step is step()'s with it.
void advance(const Model& model, State& state, double dt, long long count,
             std::span<const int> watched = {}, std::span<double> watched_positions = {},
             HeldPointerSpring* spring = nullptr);

} // namespace hmps
