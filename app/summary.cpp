#include "summary.hpp"

#include "number_format.hpp"
#include "openmp_environment.hpp"
#include "scene_setup.hpp"

#include "engine/diagnostics.hpp"

#include <algorithm>
#include <limits>

namespace hmps {

namespace {

// What every run reports, from its record: the cost, the energy bookkeeping, and each probe's
// peak and half period from the per-step history. displacement(master, u) gives a master's
// final displacement.
template <class Displacement>
void fill_common(RunSummary& summary, const Scene& scene, const RunRecord& record, long long steps,
                 double time, int masters, const RunFacts& facts, Displacement displacement) {
    summary.scene = scene.name;
    summary.ok = facts.failure.empty();
    summary.message = facts.failure;
    summary.interrupted = facts.interrupted;
    summary.steps = steps;
    summary.dt = record.settings().dt;
    summary.dt_stable = facts.dt_stable;
    summary.safety = scene.safety;
    summary.threads = facts.threads;
    summary.barrier_wait = barrier_wait();
    summary.duration = facts.end_time;
    summary.time_reached = time;
    summary.wall_s = facts.wall_s;
    summary.master_steps_per_s =
        facts.wall_s > 0.0
            ? static_cast<double>(masters) *
                  static_cast<double>(facts.steps_taken >= 0 ? facts.steps_taken : steps) /
                  facts.wall_s
            : 0.0;
    summary.energy_rel_error_max = record.max_energy_error();
    summary.energy_initial = record.initial_energy();
    for (std::size_t p = 0; p < record.probes().size(); ++p) {
        const Probe& probe = record.probes()[p];
        const ProbeHistory& history = record.probe_history(p);
        ProbeSummary entry;
        entry.name = probe.name;
        entry.master = probe.master;
        std::copy(probe.reference, probe.reference + 3, entry.reference);
        displacement(probe.master, entry.displacement);
        entry.first_peak = first_peak(record.step_times(), history.displacement_z);
        const ZeroCrossings crossings = zero_crossings(record.step_times(), history.displacement_z);
        entry.half_period = crossings.half_period;
        entry.zero_crossings = crossings.count;
        summary.probes.push_back(entry);
    }
}

} // namespace

RunSummary summarize_run(const Scene& scene, const Run& run, const RunFacts& facts) {
    const Model& model = run.model();
    RunSummary summary;
    fill_common(summary, scene, run.record(), run.state().step, run.state().time, model.masters,
                facts,
                [&](int master, double u[3]) { displacement(model, run.state(), master, u); });
    summary.masters = model.masters;
    summary.slaves = model.slaves;
    summary.spacing = model.spacing;
    summary.spacing_requested = scene.spacing;
    constexpr const char* geometries[] = {"rectangle", "cylinder", "sphere_cap", "hemisphere",
                                          "mesh",      "annulus",  "disc"};
    summary.geometry = geometries[static_cast<int>(scene.shell.kind)];
    summary.cells[0] = facts.lattice.cells_x;
    summary.cells[1] = facts.lattice.cells_y;
    summary.rotations = model.rotations == Rotations::small ? "small" : "finite";
    summary.rotary_inertia_scaling = model.rotary_inertia_scaled;
    summary.rotary_inertia_reason = rotary_inertia_reason(scene, model);
    summary.director_hourglass = model.director_hourglass;
    summary.external_work = run.state().external_work;
    summary.dissipated = run.state().dissipated;
    if (facts.relaxation) {
        // Relaxation removes kinetic energy on purpose: no balance to report.
        summary.energy_rel_error_max = std::numeric_limits<double>::quiet_NaN();
        summary.static_solve =
            StaticSummary{facts.static_linear                               ? "linear"
                          : facts.static_method == StaticMethod::newton     ? "newton"
                          : facts.static_method == StaticMethod::arc_length ? "arc_length"
                                                                            : "relaxation",
                          facts.relaxation->converged,
                          facts.relaxation->steps,
                          facts.relaxation->resets,
                          facts.relaxation->load_cuts,
                          facts.relaxation->residual,
                          facts.static_tolerance,
                          facts.static_linear,
                          {facts.relaxation->increment_iterations.begin(),
                           facts.relaxation->increment_iterations.end()},
                          facts.relaxation->iteration_residuals};
    }
    return summary;
}

RunSummary summarize_run(const Scene& scene, const SolidRun& run, const RunFacts& facts) {
    const SolidModel& model = run.model();
    RunSummary summary;
    fill_common(summary, scene, run.record(), run.state().step, run.state().time, model.masters,
                facts, [&](int master, double u[3]) {
                    for (int a = 0; a < 3; ++a) {
                        const std::size_t k = 3 * static_cast<std::size_t>(master) + a;
                        u[a] = run.state().position[k] - model.reference_position[k];
                    }
                });
    summary.masters = model.masters;
    summary.slaves = model.slaves;
    summary.spacing = std::min({model.spacing[0], model.spacing[1], model.spacing[2]});
    summary.spacing_requested = scene.solid->spacing;
    summary.geometry = "block";
    for (int k = 0; k < 3; ++k)
        summary.cells[k] = model.counts[k] - 1;
    summary.rotations = "none";
    summary.rotary_inertia_reason = "no directors";
    return summary;
}

std::string summary_text(const RunSummary& s) {
    std::string text = s.scene + ": " +
                       (s.interrupted ? "interrupted"
                        : s.ok        ? "ok"
                                      : "FAILED: " + s.message) +
                       "\n";
    const std::string cells =
        s.geometry == "rectangle"
            ? ", " + std::to_string(s.cells[0]) + " x " + std::to_string(s.cells[1]) + " cells"
            : "";
    const std::string requested =
        s.spacing_requested > 0.0 ? " (requested " + format_number(s.spacing_requested) + ")" : "";
    if (s.geometry == "block")
        text += "  block (3-D solid), masters " + std::to_string(s.masters) + ", slaves " +
                std::to_string(s.slaves) + ", " + std::to_string(s.cells[0]) + " x " +
                std::to_string(s.cells[1]) + " x " + std::to_string(s.cells[2]) +
                " cells, spacing " + format_number(s.spacing) + " m" + requested + "\n";
    else
        text += "  " + s.geometry + ", masters " + std::to_string(s.masters) + ", slaves " +
                std::to_string(s.slaves) + cells + ", spacing " + format_number(s.spacing) + " m" +
                requested + ", " + s.rotations + " rotations, rotary inertia " +
                (s.rotary_inertia_scaling ? "scaled" : "not scaled") + " (" +
                s.rotary_inertia_reason + ")" +
                (s.director_hourglass ? ", director hourglass control" : "") + "\n";
    text += "  steps " + std::to_string(s.steps) + ", dt " + format_number(s.dt) + " s (" +
            format_number(s.safety) + " x stable " + format_number(s.dt_stable) + " s), t " +
            format_number(s.time_reached) +
            (s.static_solve ? " s\n" : " of " + format_number(s.duration) + " s\n");
    if (const auto& r = s.static_solve)
        text += "  static solve (" + r->method + ") " +
                (r->converged ? "converged" : "did not converge") + " in " +
                std::to_string(r->iterations) + " iterations (" +
                (r->method == "relaxation" ? std::to_string(r->resets) + " resets"
                                           : std::to_string(r->load_cuts) + " load cuts") +
                "), residual " + format_number(r->residual, "%.3g") + " (tolerance " +
                format_number(r->tolerance, "%.3g") + ")\n";
    text += "  wall " + format_number(s.wall_s, "%.3g") + " s, " +
            format_number(s.master_steps_per_s, "%.3g") + " master-steps/s on " +
            std::to_string(s.threads) + " thread(s)\n";
    if (!s.static_solve)
        text += "  energy error max " + format_number(s.energy_rel_error_max, "%.3g") +
                " of the initial " + format_number(s.energy_initial) + " J\n";
    for (const ProbeSummary& p : s.probes) {
        text += "  probe " + p.name + " (master " + std::to_string(p.master) + " at " +
                format_number(p.reference[0]) + ", " + format_number(p.reference[1]) + ", " +
                format_number(p.reference[2]) + " m): ";
        if (s.static_solve) {
            text += "displacement " + format_number(p.displacement[0], "%.6g") + ", " +
                    format_number(p.displacement[1], "%.6g") + ", " +
                    format_number(p.displacement[2], "%.6g") + " m\n";
            continue;
        }
        text += p.first_peak ? "first peak " + format_number(p.first_peak->value, "%.4g") +
                                   " m at " + format_number(p.first_peak->time, "%.4g") + " s"
                             : std::string("no peak");
        text += p.half_period ? ", half period " + format_number(*p.half_period, "%.5g") + " s"
                              : std::string(", no half period");
        text += " (" + std::to_string(p.zero_crossings) + " zero crossings)\n";
    }
    return text;
}

} // namespace hmps
