"""Tables and figures of bench/accuracy from its runs' summary.json and timeseries.csv.

    /usr/bin/python3 bench/accuracy_report.py OUT RUNS LONG

RUNS and LONG list one run a line: model safety spacing directory. Writes OUT/accuracy.csv
(one row per run), OUT/accuracy_fit.csv (Richardson fit per model and safety),
OUT/energy_long.csv and OUT/figures/accuracy_*.png, and prints the tables.
"""
import csv
import json
import math
import sys

import matplotlib
import numpy

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

KIRCHHOFF_HALF_PERIOD = 4.485  # s, docs/formulation.md §8: Kirchhoff plate strip
RM_HALF_PERIOD = 4.822  # s, docs/formulation.md §8: converged Reissner-Mindlin value of this model
SEED_FIRST_PEAK = 0.0151  # m, docs/formulation.md §8
MARKERS = {"0.9": "o", "0.5": "s", "0.25": "^"}
COLOURS = {"small": "tab:blue", "finite": "tab:red"}
# small and finite coincide at this amplitude: finite is drawn dashed with open markers on top.
LINE = {"small": dict(ls="-", lw=1.6), "finite": dict(ls="--", lw=1.0, markerfacecolor="none")}
QUANTITIES = (("half_period_fit_s", "half period (sine fit)"), ("half_period_s", "half period (zero crossings)"),
              ("first_peak_m", "first tip peak"))


def read_list(path):
    with open(path) as f:
        return [line.split() for line in f if line.strip()]


def first_swing_peak(directory):
    """Largest tip u_z before its first zero crossing: the vertex of the parabola through the
    largest timeseries sample and its neighbours. (The summary's first_peak is the first
    extremum, which a small high-frequency ripple on the rising flank can make an early,
    lower local maximum.)"""
    with open(f"{directory}/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time"]) for r in rows]
    u = [float(r["tip_uz"]) for r in rows]
    end = next((i for i in range(1, len(u)) if u[i] < 0.0), None)
    if end is None:
        sys.exit(f"bench/accuracy: {directory}: the tip never crosses zero (too short a run?)")
    i = max(range(1, end), key=lambda k: u[k])
    (t0, t1, t2), (u0, u1, u2) = t[i - 1:i + 2], u[i - 1:i + 2]
    s01, s12 = (u1 - u0) / (t1 - t0), (u2 - u1) / (t2 - t1)
    curvature = (s12 - s01) / (t2 - t0)
    vertex = 0.5 * (t0 + t1) - s01 / (2.0 * curvature)
    return u1 + s01 * (vertex - t1) + curvature * (vertex - t0) * (vertex - t1), vertex


def fitted_half_period(directory):
    """pi / omega of the sinusoid u_z = a sin(omega t) + b cos(omega t) + c fitted to the whole
    tip timeseries by least squares. The zero crossings of the summary's half period move with
    the higher modes and the small high-frequency ripple on the tip (about 3e-5 of the half
    period); the fit averages them out and sees the fundamental mode alone."""
    with open(f"{directory}/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t = numpy.array([float(r["time"]) for r in rows])
    u = numpy.array([float(r["tip_uz"]) for r in rows])

    def residual(omega):
        basis = numpy.column_stack([numpy.sin(omega * t), numpy.cos(omega * t), numpy.ones_like(t)])
        coefficients = numpy.linalg.lstsq(basis, u, rcond=None)[0]
        r = u - basis @ coefficients
        return r @ r

    # A coarse scan around the cantilever's omega ~ 0.65 rad/s, then a golden-section search.
    grid = numpy.linspace(0.4, 0.9, 501)
    k = int(numpy.argmin([residual(w) for w in grid]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    ratio = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        a, b = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        lo, hi = (lo, b) if residual(a) < residual(b) else (a, hi)
    return math.pi / (0.5 * (lo + hi))


def load_run(model, safety, spacing, directory):
    s = json.load(open(f"{directory}/summary.json"))
    tip = s["probes"]["tip"]
    if tip["half_period_s"] is None or tip["first_peak"] is None:
        sys.exit(f"bench/accuracy: {directory}: no half period or first peak (too short a run?)")
    peak, peak_time = first_swing_peak(directory)
    return {
        "model": model,
        "safety": safety,
        "spacing_m": float(spacing),
        "spacing_actual_m": s["spacing"],
        "masters": s["masters"],
        "steps": s["steps"],
        "dt_s": s["dt"],
        "wall_s": s["wall_s"],
        "master_steps_per_s": s["master_steps_per_s"],
        "half_period_s": tip["half_period_s"],
        "half_period_fit_s": fitted_half_period(directory),
        "first_peak_m": peak,
        "first_peak_time_s": peak_time,
        "summary_first_extremum_m": tip["first_peak"]["value"],
        "summary_first_extremum_time_s": tip["first_peak"]["time"],
        "energy_rel_error_max": s["energy_rel_error_max"],
    }


def richardson(h, q):
    """q(h) = q0 + C h^p through three points h[0] > h[1] > h[2]: (q0, C, p), or None.

    p solves (q0 - q1) / (q1 - q2) = (h0^p - h1^p) / (h1^p - h2^p) (bisection: the right side
    grows with p); None when the differences change sign (non-monotone convergence) or the
    ratio needs p outside (0.05, 12)."""
    d01, d12 = q[0] - q[1], q[1] - q[2]
    if d12 == 0.0 or d01 / d12 <= 0.0:
        return None
    ratio = d01 / d12

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p)

    lo, hi = 0.05, 12.0
    if not g(lo) < ratio < g(hi):
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g(mid) < ratio else (lo, mid)
    p = 0.5 * (lo + hi)
    c = d12 / (h[1] ** p - h[2] ** p)
    return q[2] - c * h[2] ** p, c, p


def least_squares(h, q):
    """q(h) = q0 + C h^p fitted to all points by least squares: (q0, C, p), p on a 0.01 grid in
    [0.5, 8] (for each p, q0 and C are linear)."""
    best = None
    for k in range(50, 801):
        p = k / 100
        x = [v ** p for v in h]
        n, sx, sq = len(x), sum(x), sum(q)
        sxx, sxq = sum(v * v for v in x), sum(a * b for a, b in zip(x, q))
        c = (n * sxq - sx * sq) / (n * sxx - sx * sx)
        q0 = (sq - c * sx) / n
        residual = sum((q0 + c * a - b) ** 2 for a, b in zip(x, q))
        if best is None or residual < best[0]:
            best = (residual, q0, c, p)
    return best[1:]


def main():
    out, runs_path, long_path = sys.argv[1:]
    runs = [load_run(*entry) for entry in read_list(runs_path)]
    series = {}
    for r in runs:
        series.setdefault((r["model"], r["safety"]), []).append(r)
    for rs in series.values():
        rs.sort(key=lambda r: -r["spacing_actual_m"])
    # small first, so finite (dashed, open markers) is drawn on top; then by falling safety.
    order = {"small": 0, "finite": 1}
    series = dict(sorted(series.items(), key=lambda kv: (order[kv[0][0]], -float(kv[0][1]))))

    # Richardson on the three finest spacings of each series; where those do not converge
    # monotonically (or need p outside [0.5, 8]), a least-squares fit to the four finest. The
    # errors of the series' runs are relative to the q0 so found.
    fits = []
    for (model, safety), rs in series.items():
        fit = {"model": model, "safety": safety, "points": len(rs)}
        fit["spacings_m"] = " ".join(f"{r['spacing_actual_m']:.4g}" for r in rs[-3:])
        for key, _ in QUANTITIES:
            result, method = None, "richardson3"
            if len(rs) >= 3:
                result = richardson([r["spacing_actual_m"] for r in rs[-3:]], [r[key] for r in rs[-3:]])
            if result is None or not 0.5 <= result[2] <= 8.0:
                result, method = None, "lsq4"
                if len(rs) >= 4:
                    result = least_squares([r["spacing_actual_m"] for r in rs[-4:]], [r[key] for r in rs[-4:]])
            if result:
                fit[key + "_q0"], fit[key + "_C"], fit[key + "_p"] = result
            else:
                method = "finest"
                fit[key + "_q0"], fit[key + "_C"], fit[key + "_p"] = rs[-1][key], math.nan, math.nan
            fit[key + "_method"] = method
            for r in rs:
                r[key + "_error_rel"] = (r[key] - fit[key + "_q0"]) / fit[key + "_q0"]
        # Energy error -> 0: its order from the two finest spacings.
        if len(rs) >= 2:
            a, b = rs[-2], rs[-1]
            fit["energy_p"] = math.log(a["energy_rel_error_max"] / b["energy_rel_error_max"]) / math.log(
                a["spacing_actual_m"] / b["spacing_actual_m"])
        else:
            fit["energy_p"] = math.nan
        fits.append(fit)

    runs = [r for rs in series.values() for r in rs]  # by model, safety, falling spacing
    run_columns = ["model", "safety", "spacing_m", "spacing_actual_m", "masters", "steps", "dt_s", "wall_s",
                   "master_steps_per_s", "half_period_fit_s", "half_period_fit_s_error_rel", "half_period_s",
                   "half_period_s_error_rel", "first_peak_m",
                   "first_peak_m_error_rel", "first_peak_time_s", "summary_first_extremum_m",
                   "summary_first_extremum_time_s", "energy_rel_error_max"]
    with open(f"{out}/accuracy.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(run_columns)
        for r in runs:
            w.writerow([r[c] if isinstance(r[c], str) else f"{r[c]:.7g}" for c in run_columns])
    fit_columns = ["model", "safety", "points", "spacings_m", "half_period_fit_s_method", "half_period_fit_s_q0",
                   "half_period_fit_s_p", "half_period_fit_s_C", "half_period_s_method", "half_period_s_q0",
                   "half_period_s_p", "half_period_s_C", "first_peak_m_method", "first_peak_m_q0", "first_peak_m_p",
                   "first_peak_m_C", "energy_p"]
    with open(f"{out}/accuracy_fit.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fit_columns)
        for fit in fits:
            w.writerow([fit[c] if isinstance(fit[c], (str, int)) else f"{fit[c]:.7g}" for c in fit_columns])

    print("\nRuns (one thread each, 10 s simulated; err% relative to the series' q0 below). half_fit:"
          " pi/omega of a sine fitted to the tip; half_zc: the summary's half period (zero crossings);"
          " peak: largest tip u_z before the first zero crossing; energy: largest relative energy error")
    print(f"{'model':6} {'safety':>6} {'dx':>7} {'masters':>7} {'steps':>6} {'dt_s':>9} {'wall_s':>8} "
          f"{'Mmst/s':>6} {'half_fit_s':>10} {'err%':>8} {'half_zc_s':>10} {'err%':>8} {'peak_m':>9} {'err%':>8} "
          f"{'energy':>9}")
    for r in runs:
        print(f"{r['model']:6} {r['safety']:>6} {r['spacing_actual_m']:7.4f} {r['masters']:7d} {r['steps']:6d} "
              f"{r['dt_s']:9.3e} {r['wall_s']:8.2f} {r['master_steps_per_s'] / 1e6:6.2f} "
              f"{r['half_period_fit_s']:10.6f} {100 * r['half_period_fit_s_error_rel']:+8.4f} "
              f"{r['half_period_s']:10.6f} {100 * r['half_period_s_error_rel']:+8.4f} "
              f"{r['first_peak_m']:9.6f} {100 * r['first_peak_m_error_rel']:+8.4f} {r['energy_rel_error_max']:9.2e}")
    print("\nConverged values q0 and observed orders p of q(dx) = q0 + C dx^p per series. method: R3 = Richardson"
          " through the three finest spacings; L4 = least squares on the four finest, where the three finest are"
          " not monotone (its p is then a fit parameter, not an observed order); F = no fit (q0 = the finest run); energy p: order of the largest"
          " energy error from the two finest spacings")
    print(f"{'model':6} {'safety':>6} {'three finest dx':>18} {'half_fit_q0_s':>13} {'p':>5} {'':2} "
          f"{'half_zc_q0_s':>12} {'p':>5} {'':2} {'peak_q0_m':>9} {'p':>5} {'':2} {'energy p':>8}")
    short = {"richardson3": "R3", "lsq4": "L4", "finest": "F"}
    for fit in fits:
        print(f"{fit['model']:6} {fit['safety']:>6} {fit['spacings_m']:>18} "
              f"{fit['half_period_fit_s_q0']:13.6f} {fit['half_period_fit_s_p']:5.2f} "
              f"{short[fit['half_period_fit_s_method']]:2} "
              f"{fit['half_period_s_q0']:12.6f} {fit['half_period_s_p']:5.2f} {short[fit['half_period_s_method']]:2} "
              f"{fit['first_peak_m_q0']:9.6f} {fit['first_peak_m_p']:5.2f} {short[fit['first_peak_m_method']]:2} "
              f"{fit['energy_p']:8.2f}")
    print(f"\nFor comparison: Kirchhoff plate strip {KIRCHHOFF_HALF_PERIOD} s, docs/formulation.md's converged "
          f"Reissner-Mindlin {RM_HALF_PERIOD} s, seed first peak {SEED_FIRST_PEAK} m")
    missing = [f"{m} {s}" for (m, s), rs in series.items() if len(rs) < max(len(x) for x in series.values())]
    if missing:
        print("Series with fewer spacings than the others (their fit uses their own three finest): "
              + ", ".join(missing))

    fig_dir = f"{out}/figures"
    label = {k: f"{k[0]}, safety {k[1]}" for k in series}

    # Fig. 6: first tip peak against spacing.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, rs in series.items():
        ax.plot([r["spacing_actual_m"] for r in rs], [1e3 * r["first_peak_m"] for r in rs],
                marker=MARKERS.get(key[1], "x"), color=COLOURS[key[0]], label=label[key], **LINE[key[0]])
    ax.axhline(1e3 * SEED_FIRST_PEAK, color="grey", ls=":", label=f"seed's value {1e3 * SEED_FIRST_PEAK:.1f} mm")
    for fit in fits:
        ax.axhline(1e3 * fit["first_peak_m_q0"], color=COLOURS[fit["model"]], ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("master spacing dx (m)")
    ax.set_ylabel("first tip peak u_z (mm)")
    ax.set_title("Cantilever: amplitude against spacing (seed's Fig. 6); dotted: fitted q0")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{fig_dir}/accuracy_amplitude.png", dpi=120)
    plt.close(fig)

    # Fig. 7: half period against spacing, with the Kirchhoff and Reissner-Mindlin values; the
    # other panels zoom on the convergence of the two estimates.
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    panels = (("half_period_fit_s", "Half period (sine fit) against spacing (seed's Fig. 7)"),
              ("half_period_fit_s", "zoom: pi/omega of a sine fitted to the tip"),
              ("half_period_s", "zoom: interval between the zero crossings"))
    for ax, (key, title) in zip(axes, panels):
        for k, rs in series.items():
            ax.plot([r["spacing_actual_m"] for r in rs], [r[key] for r in rs],
                    marker=MARKERS.get(k[1], "x"), color=COLOURS[k[0]], label=label[k], **LINE[k[0]])
        ax.axhline(RM_HALF_PERIOD, color="black", ls="--", label=f"Reissner-Mindlin, converged {RM_HALF_PERIOD} s")
        ax.set_xscale("log")
        ax.set_xlabel("master spacing dx (m)")
        ax.set_ylabel("half period of the tip (s)")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    for ax, key in zip(axes[1:], ("half_period_fit_s", "half_period_s")):
        for fit in fits:
            ax.axhline(fit[key + "_q0"], color=COLOURS[fit["model"]], ls=":", lw=0.8)
        ax.text(0.02, 0.97, "dotted: fitted q0 of each series", transform=ax.transAxes, va="top", fontsize=8)
    axes[0].axhline(KIRCHHOFF_HALF_PERIOD, color="grey", ls=":", label=f"Kirchhoff plate strip {KIRCHHOFF_HALF_PERIOD} s")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{fig_dir}/accuracy_half_period.png", dpi=120)
    plt.close(fig)

    # Fig. 8: total energy over the long runs: top the energies of the first model's run in
    # joules (kinetic and strain exchange, the total stays), bottom the total's relative change.
    long_rows = []
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    styles = {"small": dict(lw=1.4, ls="-"), "finite": dict(lw=0.7, ls="--")}
    for k, (model, safety, spacing, directory) in enumerate(read_list(long_path)):
        with open(f"{directory}/timeseries.csv") as f:
            rows = list(csv.DictReader(f))
        s = json.load(open(f"{directory}/summary.json"))
        t = [float(r["time"]) for r in rows]
        total = [float(r["total"]) for r in rows]
        kinetic = [float(r["kinetic_translational"]) + float(r["kinetic_rotational"]) for r in rows]
        strain = [float(r["membrane"]) + float(r["shear"]) + float(r["bending"]) for r in rows]
        rel = [(e - total[0]) / total[0] for e in total]
        periods = t[-1] / (2 * s["probes"]["tip"]["half_period_s"])
        name = f"{model}, dx {s['spacing']:.3g} m, safety {safety}"
        if k == 0:
            top.plot(t, kinetic, color="tab:green", lw=0.4, label=f"kinetic ({name})")
            top.plot(t, strain, color="tab:orange", lw=0.4, label=f"strain ({name})")
        top.plot(t, total, color=COLOURS[model], label=f"total ({name})", **styles.get(model, {}))
        bottom.plot(t, rel, color=COLOURS[model], label=f"{name} ({periods:.0f} periods)",
                    **styles.get(model, {}))
        long_rows += [(model, safety, s["spacing"], r["time"], r["total"], f"{ke:.9g}", f"{se:.9g}", f"{x:.6e}")
                      for r, ke, se, x in zip(rows, kinetic, strain, rel)]
        # Trend: least-squares slope of the relative change over the run, per 100 s.
        mt, me = sum(t) / len(t), sum(rel) / len(rel)
        slope = sum((a - mt) * (b - me) for a, b in zip(t, rel)) / sum((a - mt) ** 2 for a in t)
        half = len(rel) // 2
        print(f"long run {model} dx {s['spacing']:.4g} safety {safety}: {t[-1]:.0f} s = {periods:.1f} periods, "
              f"max |E - E0|/E0 {max(abs(x) for x in rel):.3e} (first half {max(abs(x) for x in rel[:half]):.3e}, "
              f"second half {max(abs(x) for x in rel[half:]):.3e}), trend {slope * 100:+.2e} per 100 s, "
              f"wall {s['wall_s']:.1f} s")
    top.set_ylabel("energy (J)")
    top.set_title("Energy over a long run (seed's Fig. 8)")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=7, loc="center right")
    bottom.set_xlabel("time (s)")
    bottom.set_ylabel("(E_total - E_0) / E_0")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(f"{fig_dir}/accuracy_energy_long.png", dpi=120)
    plt.close(fig)
    with open(f"{out}/energy_long.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "safety", "spacing_actual_m", "time", "total", "kinetic", "strain", "rel_error"])
        w.writerows(long_rows)

    # Pareto: error against wall time, one marker per run.
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for ax, (key, name) in zip(axes, QUANTITIES):
        for (model, safety), rs in series.items():
            ax.scatter([r["wall_s"] for r in rs], [max(abs(r[key + "_error_rel"]), 1e-9) for r in rs],
                       marker=MARKERS.get(safety, "x"), label=f"{model}, safety {safety}",
                       **({"facecolors": "none", "edgecolors": COLOURS[model]} if model == "finite"
                          else {"color": COLOURS[model]}))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time, one thread (s)")
        ax.set_ylabel(f"|relative error| of the {name}")
        ax.set_title(f"{name}: error against cost")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Error relative to each series' converged value q0 (Richardson or fit), one marker per run "
                 "(cantilever, 10 s simulated, one thread)", fontsize=10)
    fig.tight_layout()
    fig.savefig(f"{fig_dir}/accuracy_pareto.png", dpi=120)
    plt.close(fig)
    print(f"wrote {out}/accuracy.csv, {out}/accuracy_fit.csv, {out}/energy_long.csv, {fig_dir}/accuracy_*.png")


if __name__ == "__main__":
    main()
