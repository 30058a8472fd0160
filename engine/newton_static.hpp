// Static equilibrium by Newton's method on the exact forces, and the linear response
// K0 u = f. Each master has up to five degrees of freedom: the translations its supports
// allow and two tilts of its director (rotations perpendicular to it, or the small model's
// theta). The tangent stiffness is the central difference of the exact forces, one group of
// masters at a time: masters that share no neighbour (a master's forces depend only on the
// masters in its slaves' stencils) are perturbed together, so a few hundred force evaluations
// give every column. Thin shells, whose relaxation crawls at the pace of the softest bending
// mode, converge in a handful of iterations.
#pragma once

#include "static_solve.hpp"

namespace hmps {

// Newton iterations with a backtracking line search on the residual; an increment whose
// iterations stall is halved (up to 12 times) before the solve counts as not converged.
// settings.max_steps bounds the Newton iterations over all increments.
// Throws std::invalid_argument as relax_to_static does, or for a model with self-contact
// (its pairs are not stencil neighbours, so the grouped differences would mix them).
StaticResult newton_to_static(const Model& model, State& state, const StaticSettings& settings);

// The linear (small-displacement) response, the quantity linear shell references quote: one
// solve of K0 u = f with the tangent at the state (normally the reference) and the loads at
// their final value times settings.load_scale; positions move by u and directors turn by the
// solved tilts. residual is |K0 u - f| / |f|; steps is 1. Supports that hold every degree of
// freedom leave nothing to solve: the state is the response (converged, residual 0).
// Throws std::invalid_argument as newton_to_static does.
StaticResult linear_static_response(const Model& model, State& state,
                                    const StaticSettings& settings);

} // namespace hmps
