// The largest eigenvalue of a symmetric operator given only as a product, by Lanczos
// iteration: what the shell's and the solid's stable time steps need (omega_max^2 of
// M^-1/2 K M^-1/2, with K applied matrix-free).
#pragma once

#include <functional>
#include <vector>

namespace hmps {

// apply(v, w) sets w = A v. The start vector is a fixed pseudo-random one (deterministic)
// with an entry for every coordinate whose present flag is nonzero and 0 elsewhere; the
// iteration stops after `iterations` steps or on an invariant subspace. Ritz values approach
// the largest eigenvalue from below. Returns 0 when no coordinate is present.
double lanczos_largest_eigenvalue(
    const std::vector<double>& present, int iterations,
    const std::function<void(const std::vector<double>& v, std::vector<double>& w)>& apply);

} // namespace hmps
