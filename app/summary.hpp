// What a run produced, as plain values: the content of summary.json and of the text the
// command line prints at the end.
#pragma once

#include "changes_log.hpp"

#include "probe_analysis.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "solid_run.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hmps {

struct ProbeSummary {
    std::string name;
    int master = -1;
    double reference[3] = {0, 0, 0};    // m
    double displacement[3] = {0, 0, 0}; // final, m
    std::optional<Peak> first_peak;
    std::optional<double> half_period; // s
    int zero_crossings = 0;
};

struct StaticSummary {
    std::string method; // "newton", "relaxation", "arc_length" or "linear"
    bool converged = false;
    long long iterations = 0, resets = 0, load_cuts = 0;
    double residual = 0.0, tolerance = 0.0;
    bool linear = false; // the linear response (static.linear) rather than the nonlinear one
    // Newton: the iterations of each load increment and the relative residual after every
    // iteration (StaticResult), the iteration log that shows quadratic convergence.
    std::vector<double> increment_iterations, iteration_residuals;
};

struct RunSummary {
    std::string scene;
    bool ok = true;
    std::string message;      // the failure, empty when ok
    bool interrupted = false; // a signal stopped it at time_reached (status "interrupted")
    int masters = 0, slaves = 0;
    double spacing = 0.0;           // actual: the smaller lattice step (m)
    double spacing_requested = 0.0; // m
    std::string geometry;           // shell.geometry, or solid.geometry ("block")
    int cells[3] = {0, 0, 0};       // rectangles: lattice cells along x and y; blocks x, y, z
    long long steps = 0;
    double dt = 0.0, dt_stable = 0.0, safety = 0.0;
    std::string rotations;
    bool rotary_inertia_scaling = false;
    std::string rotary_inertia_reason; // "auto: h < spacing", "set in the scene", ...
    bool director_hourglass = false;
    int threads = 1;
    std::string barrier_wait;  // the OpenMP barrier policy (openmp_environment.hpp)
    double duration = 0.0;     // requested end time (s)
    double time_reached = 0.0; // s
    double wall_s = 0.0;
    double master_steps_per_s = 0.0;
    double energy_rel_error_max = 0.0, energy_initial = 0.0;
    double external_work = 0.0, dissipated = 0.0; // J, at the end
    std::optional<StaticSummary> static_solve;    // a static solve instead of a run
    std::vector<ProbeSummary> probes;
    // The parameter changes and resets made while it ran, as in changes.jsonl.
    std::vector<ParameterChange> changes;
};

struct RunFacts {
    RectangleLattice lattice;
    double dt_stable = 0.0; // s
    double end_time = 0.0;  // s
    double wall_s = 0.0;    // s spent stepping
    // The steps wall_s paid for (a resumed or restored run took fewer than it reached); -1:
    // all of them.
    long long steps_taken = -1;
    int threads = 1;
    std::string failure;                    // empty when the run finished
    bool interrupted = false;               // SIGINT or SIGTERM stopped it (interrupt.hpp)
    std::optional<StaticResult> relaxation; // a static solve
    double static_tolerance = 0.0;
    bool static_linear = false;
    StaticMethod static_method = StaticMethod::newton;
};

RunSummary summarize_run(const Scene& scene, const Run& run, const RunFacts& facts);
// A [solid] run: rotations "none" (no directors); facts.lattice and the static fields unused.
RunSummary summarize_run(const Scene& scene, const SolidRun& run, const RunFacts& facts);

// A few lines for people: size, cost, energy error, each probe's peak and half period.
std::string summary_text(const RunSummary& summary);

} // namespace hmps
