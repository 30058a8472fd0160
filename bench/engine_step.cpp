// Per-step time of the bare engine on the seed's cantilever (dx = 0.125 m, 6561 masters), one
// thread: the number bench/feature_cost compares between this engine and an older one. It uses
// only the engine API both have, so the same source builds against either.
#include "seed_cantilever.hpp"

#include "engine/geometry.hpp"
#include "engine/initial.hpp"
#include "engine/integrator.hpp"
#include "engine/stability.hpp"

#include <chrono>
#include <cstdio>

int main() {
    using namespace hmps;
    const Model model = bench::seed_cantilever(0.125);
    State state = make_rest_state(model);
    set_cantilever_mode(model, state, 0.0, 10.0, 0.01);
    const double dt = 0.9 * stable_time_step(model);
    for (int n = 0; n < 200; ++n) // warm the caches
        step(model, state, dt);
    const int steps = 3000;
    const auto start = std::chrono::steady_clock::now();
    for (int n = 0; n < steps; ++n)
        step(model, state, dt);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%.6e\n", seconds / steps);
}
