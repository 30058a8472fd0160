// Shell against 3-D solid on the seed's cantilever plate (docs/formulation.md §8, issue 5):
// wall time to reach 1 % and 0.1 % error in the first half period. Each model is swept over its
// spacing, its own converged half period is Richardson-extrapolated from its three finest runs, and
// the time to an error is interpolated in log-log between the runs that bracket it (or extrapolated
// along the line through the nearest two, and then marked so). One thread.
//
// Usage: nice ./build/hmps_shell_vs_solid [--quick] [csv path]
//        (default csv: bench/results/shell_vs_solid.csv, with --quick out/shell_vs_solid_quick.csv,
//        relative to the working directory, so a quick run never replaces the committed results)
#include "seed_cantilever.hpp"

#include "engine/diagnostics.hpp"
#include "engine/geometry.hpp"
#include "engine/initial.hpp"
#include "engine/integrator.hpp"
#include "engine/solid_model.hpp"
#include "engine/solid_stability.hpp"
#include "engine/solid_step.hpp"
#include "engine/stability.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace {

using namespace hmps;

constexpr double length = bench::seed_length, width = bench::seed_width,
                 thickness = bench::seed_thickness, tip_velocity = bench::seed_tip_velocity;
// s: four zero crossings of the tip, about 4.8 s apart, as the scene scenes/cantilever.toml
// runs (averaging three half periods damps the beat of the higher modes the start excites).
constexpr double duration = 20.0;
const Material material{1.0e6, 0.4, 1000.0}; // the solid's; the shell's is seed_cantilever's

struct Run {
    std::string model, resolution;
    // half_period from the modal signal, tip_half_period from the tip's u_z (see below).
    double spacing = 0, dt = 0, half_period = 0, tip_half_period = 0, wall = 0, error = 0;
    int masters = 0;
    long long steps = 0;
};

// Half period from the zero crossings of u(t) after t = 0 (as app/probe_analysis.cpp does).
// Two signals: the tip's u_z (the seed's probe), and the modal signal q = sum_i m_i v0_i u_z,i,
// the displacement projected on the starting velocity. The start excites higher modes a
// little, and they shift the tip's crossings by up to 0.05 %, irregularly with dx; in q their
// share is squared, so q's crossings give the smooth convergence Richardson needs at 0.1 %.
struct Crossings {
    double previous = 0.0, previous_time = 0.0, first = 0.0, last = 0.0;
    int count = 0;
    void add(double t, double u) {
        if (u == 0.0) return;
        if (previous != 0.0 && (previous > 0.0) != (u > 0.0)) {
            const double crossing = previous_time + (t - previous_time) * previous / (previous - u);
            if (count++ == 0) first = crossing;
            last = crossing;
        }
        previous = u, previous_time = t;
    }
    double half_period() const { return count >= 2 ? (last - first) / (count - 1) : NAN; }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The wall time covers everything the answer needs: model, stable step, the run.
Run shell_run(double spacing) {
    const auto start = std::chrono::steady_clock::now();
    const Model model = bench::seed_cantilever(spacing);
    State state = make_rest_state(model);
    set_cantilever_mode(model, state, 0.0, length, tip_velocity);
    const double dt = 0.9 * stable_time_step(model);
    const double tip_point[3] = {length, 0.5 * width, 0.0};
    const int tip = nearest_master(model, tip_point);
    std::vector<double> weight(model.masters); // m_i v0_i
    for (int i = 0; i < model.masters; ++i)
        weight[i] = model.mass[i] * state.velocity[3 * i + 2];
    Crossings crossings, modal;
    while (state.time < duration) {
        step(model, state, dt);
        crossings.add(state.time,
                      state.position[3 * tip + 2] - model.reference_position[3 * tip + 2]);
        double q = 0.0;
        for (int i = 0; i < model.masters; ++i)
            q += weight[i] * (state.position[3 * i + 2] - model.reference_position[3 * i + 2]);
        modal.add(state.time, q);
    }
    Run run;
    run.wall = seconds_since(start);
    run.model = "shell";
    char label[32];
    std::snprintf(label, sizeof label, "dx=%.4g", model.spacing);
    run.resolution = label;
    run.spacing = model.spacing;
    run.masters = model.masters;
    run.dt = dt;
    run.steps = state.step;
    run.half_period = modal.half_period();
    run.tip_half_period = crossings.half_period();
    return run;
}

Run solid_run(int layers) {
    const auto start = std::chrono::steady_clock::now();
    SolidSpec spec;
    spec.size[0] = length;
    spec.size[1] = width;
    spec.size[2] = thickness;
    spec.spacing = thickness / (layers - 1);
    spec.material = material;
    spec.clamped = {BlockFace::x_min};
    const SolidModel model = build_solid_model(spec);
    SolidState state = make_solid_rest_state(model);
    for (int i = 0; i < model.masters; ++i)
        state.velocity[3 * i + 2] =
            tip_velocity * cantilever_mode_shape(model.reference_position[3 * i], length);
    finish_solid_edit(model, state);
    const double dt = 0.9 * solid_stable_time_step(model);
    // Tip: the x = L masters on the lattice line(s) nearest y = W/2, all through the thickness
    // (their mean is the mid-surface deflection the shell reports).
    double nearest = width;
    for (int i = 0; i < model.masters; ++i)
        nearest = std::min(nearest, std::fabs(model.reference_position[3 * i + 1] - 0.5 * width));
    std::vector<int> tip;
    for (int i = 0; i < model.masters; ++i) {
        const double* X = &model.reference_position[3 * i];
        if (std::fabs(X[0] - length) < 1e-9 &&
            std::fabs(std::fabs(X[1] - 0.5 * width) - nearest) < 1e-9)
            tip.push_back(i);
    }
    std::vector<double> weight(model.masters); // m_i v0_i
    for (int i = 0; i < model.masters; ++i)
        weight[i] = model.mass[i] * state.velocity[3 * i + 2];
    Crossings crossings, modal;
    while (state.time < duration) {
        solid_step(model, state, dt);
        double u = 0.0;
        for (int i : tip)
            u += state.position[3 * i + 2] - model.reference_position[3 * i + 2];
        crossings.add(state.time, u / static_cast<double>(tip.size()));
        double q = 0.0;
        for (int i = 0; i < model.masters; ++i)
            q += weight[i] * (state.position[3 * i + 2] - model.reference_position[3 * i + 2]);
        modal.add(state.time, q);
    }
    Run run;
    run.wall = seconds_since(start);
    run.model = "solid";
    run.resolution = std::to_string(layers) + " layers";
    run.spacing = model.spacing[2];
    run.masters = model.masters;
    run.dt = dt;
    run.steps = state.step;
    run.half_period = modal.half_period();
    run.tip_half_period = crossings.half_period();
    return run;
}

// T(h) = T_inf + C h^p through the three finest runs (order p solved by bisection).
struct Richardson {
    double converged = 0, order = 0;
};

Richardson richardson(const std::vector<Run>& runs) {
    const Run &a = runs[runs.size() - 3], &b = runs[runs.size() - 2], &c = runs.back();
    const double ratio = (a.half_period - b.half_period) / (b.half_period - c.half_period);
    const auto f = [&](double p) {
        return (std::pow(a.spacing, p) - std::pow(b.spacing, p)) /
                   (std::pow(b.spacing, p) - std::pow(c.spacing, p)) -
               ratio;
    };
    double low = 0.2, high = 8.0;
    for (int k = 0; k < 200; ++k)
        (f(0.5 * (low + high)) > 0) == (f(high) > 0) ? high = 0.5 * (low + high)
                                                     : low = 0.5 * (low + high);
    Richardson r;
    r.order = 0.5 * (low + high);
    const double C = (b.half_period - c.half_period) /
                     (std::pow(b.spacing, r.order) - std::pow(c.spacing, r.order));
    r.converged = c.half_period - C * std::pow(c.spacing, r.order);
    return r;
}

// Wall time at which the error reaches target, along the log-log line through two runs:
// the bracketing pair if the sweep brackets target, otherwise the two runs nearest to it.
struct TimeToError {
    double wall = 0;
    bool extrapolated = false;
};

TimeToError time_to_error(const std::vector<Run>& runs, double target) {
    std::size_t i = 0; // the pair (i, i + 1)
    while (i + 2 < runs.size() && runs[i + 1].error > target)
        ++i;
    const Run &a = runs[i], &b = runs[i + 1];
    const double slope = std::log(b.wall / a.wall) / std::log(b.error / a.error);
    TimeToError t;
    t.wall = a.wall * std::exp(slope * std::log(target / a.error));
    t.extrapolated = !(a.error >= target && target >= b.error);
    return t;
}

// Least-squares slope of log(y) against log(x) over the finest three runs.
double log_slope(const std::vector<Run>& runs, const std::function<double(const Run&)>& x,
                 const std::function<double(const Run&)>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const int n = 3;
    for (std::size_t k = runs.size() - n; k < runs.size(); ++k) {
        const double u = std::log(x(runs[k])), v = std::log(y(runs[k]));
        sx += u, sy += v, sxx += u * u, sxy += u * v;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

} // namespace

int main(int argc, char** argv) {
    bool quick = false;
    std::string csv_path;
    for (int k = 1; k < argc; ++k) {
        if (std::strcmp(argv[k], "--quick") == 0)
            quick = true;
        else
            csv_path = argv[k];
    }
    if (csv_path.empty()) {
        csv_path = quick ? "out/shell_vs_solid_quick.csv" : "bench/results/shell_vs_solid.csv";
        if (quick) std::filesystem::create_directories("out");
    }
    omp_set_num_threads(1);
    std::vector<double> shell_spacings = {2.5, 2.0, 1.25, 1.0, 0.5, 1.0 / 3.0, 0.25, 0.125};
    std::vector<int> solid_layers = {2, 3, 4, 5, 6, 8, 10};
    if (quick) {
        shell_spacings = {2.0, 1.0, 0.5, 0.25};
        solid_layers = {2, 3, 4, 5};
    }
    std::printf(
        "shell vs solid, seed cantilever 10 x 10 x 2 m, E 1e6, nu 0.4, rho 1000, V0 0.01 m/s,\n"
        "dt = 0.9 x stable step, %.1f s simulated per run, 1 thread; wall = build + "
        "step estimate + run, fastest of repeats adding up to 0.5 s\n\n",
        duration);
    // Short runs are repeated until they add up to half a second and the fastest one is kept:
    // the machine is shared, and a millisecond run is otherwise mostly noise.
    const auto fastest = [](const std::function<Run()>& run) {
        Run best = run();
        double total = best.wall;
        while (total < 0.5) {
            const Run again = run();
            total += again.wall;
            if (again.wall < best.wall) best = again;
        }
        return best;
    };
    std::vector<Run> shell, solid;
    for (double dx : shell_spacings)
        shell.push_back(fastest([dx] { return shell_run(dx); }));
    for (int layers : solid_layers)
        solid.push_back(fastest([layers] { return solid_run(layers); }));

    std::FILE* csv = std::fopen(csv_path.c_str(), "w");
    if (!csv) {
        std::fprintf(stderr, "cannot write %s\n", csv_path.c_str());
        return 1;
    }
    std::fprintf(csv, "model,resolution,spacing_m,masters,dt_s,steps,half_period_s,"
                      "tip_half_period_s,converged_s,"
                      "error_pct,wall_s,master_steps_per_s\n");
    struct Summary {
        Richardson r;
        TimeToError one, tenth;
        double cost_vs_masters, cost_vs_spacing, error_vs_spacing;
    };
    const auto report = [&](std::vector<Run>& runs) {
        Summary s;
        s.r = richardson(runs);
        for (Run& run : runs)
            run.error = std::fabs(run.half_period / s.r.converged - 1.0);
        std::printf("%-6s %-10s %8s %8s %10s %7s %10s %10s %9s %8s %12s\n", "model", "resolution",
                    "dx (m)", "masters", "dt (s)", "steps", "T/2 (s)", "tip T/2", "error %",
                    "wall (s)", "master-st/s");
        for (const Run& run : runs) {
            const double rate = static_cast<double>(run.masters) * run.steps / run.wall;
            std::printf("%-6s %-10s %8.4f %8d %10.3e %7lld %10.5f %10.5f %9.4f %8.3f %12.3e\n",
                        run.model.c_str(), run.resolution.c_str(), run.spacing, run.masters, run.dt,
                        run.steps, run.half_period, run.tip_half_period, 100 * run.error, run.wall,
                        rate);
            std::fprintf(csv, "%s,%s,%.6g,%d,%.6e,%lld,%.6f,%.6f,%.6f,%.4f,%.4f,%.4e\n",
                         run.model.c_str(), run.resolution.c_str(), run.spacing, run.masters,
                         run.dt, run.steps, run.half_period, run.tip_half_period, s.r.converged,
                         100 * run.error, run.wall, rate);
        }
        s.one = time_to_error(runs, 0.01);
        s.tenth = time_to_error(runs, 0.001);
        s.cost_vs_masters = log_slope(
            runs, [](const Run& r) { return double(r.masters); },
            [](const Run& r) { return r.wall; });
        s.cost_vs_spacing = -log_slope(
            runs, [](const Run& r) { return r.spacing; }, [](const Run& r) { return r.wall; });
        s.error_vs_spacing = log_slope(
            runs, [](const Run& r) { return r.spacing; }, [](const Run& r) { return r.error; });
        std::printf("  converged T/2 (Richardson, 3 finest) %.5f s, observed order %.2f; "
                    "wall ~ N^%.2f ~ dx^-%.2f; error ~ dx^%.2f (3 finest)\n\n",
                    s.r.converged, s.r.order, s.cost_vs_masters, s.cost_vs_spacing,
                    s.error_vs_spacing);
        return s;
    };
    const Summary a = report(shell), b = report(solid);
    std::fclose(csv);
    const auto mark = [](const TimeToError& t) { return t.extrapolated ? " (extrapolated)" : ""; };
    std::printf("reference values: shell (Reissner-Mindlin) 4.822 s, Kirchhoff strip 4.485 s\n");
    std::printf("wall time to reach an error in T/2 (each against its own converged value):\n");
    std::printf("  1 %%:   shell %10.4g s%s   solid %10.4g s%s   solid/shell %8.3g\n", a.one.wall,
                mark(a.one), b.one.wall, mark(b.one), b.one.wall / a.one.wall);
    std::printf("  0.1 %%: shell %10.4g s%s   solid %10.4g s%s   solid/shell %8.3g\n", a.tenth.wall,
                mark(a.tenth), b.tenth.wall, mark(b.tenth), b.tenth.wall / a.tenth.wall);
    std::printf("solid converged T/2 vs shell converged: %+.2f %%\n",
                100 * (b.r.converged / a.r.converged - 1));
    std::printf("wrote %s\n", csv_path.c_str());
}
