// A debug pass over a Model and its State, the Box2D way: every array the size its count
// implies, every index into another array in range, every value finite, every director of
// the finite-rotation model a unit vector. For tests and debugging, not the hot loop: it
// reads everything once.
#pragma once

#include "model.hpp"
#include "state.hpp"

#include <string>

namespace hmps {

// A description of the first problem found ("state.position has 30 values; expected 33 (3 per
// master)"), or "" when there is none.
std::string validate(const Model& model, const State& state);

// The Model's part of validate() alone.
std::string validate_model(const Model& model);

} // namespace hmps
