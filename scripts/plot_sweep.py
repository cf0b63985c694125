#!/usr/bin/python3
"""A sweep's metric against its first swept key, one line per combination of
the other keys, with the fill-ratio law delta = (v_c / v)^n fitted above the
critical speed v_c (delta = 1 below it) when the key is a speed and the metric
a fill ratio, and Beverloo's law W = C rho_b sqrt(g) (D - k d)^(3/2) against
the outlet width when the metric is a discharge rate (beverloo_fit.py), the
runs of each width (several seeds: a sweep over dem.seed) pooled into one point.
plot_sweep.py out/sweeps/STUDY/sweep.csv -o DIR [--metric M] [--x KEY]
[--fit auto|yes|no] [--fit-json FILE]

sweep.csv is what `diefill sweep` writes: a column `point`, one column per
swept key, `status`, then the metrics. The fit is least squares on delta
itself, with numpy alone: for each candidate v_c on a fine logarithmic grid
the best n by golden-section search, the grid refined around the best v_c."""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

from beverloo_fit import beverloo, fit_runs
from plotlib import np, plt, save

RATE, WIDTH = "dem.discharge.rate", "dem.discharge.width"
DEFAULT_METRICS = ("fill_ratio", RATE, "dem.solid_fraction_mean")
# Swept keys whose values are replicates of one point (other seeds): a discharge
# fit pools them rather than drawing a line for each.
REPLICATE_KEYS = ("dem.seed",)


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def law(v, v_c, n):
    """delta(v) = 1 for v <= v_c, (v_c / v)^n above."""
    v = np.asarray(v, dtype=float)
    return np.where(v > v_c, (v_c / np.maximum(v, 1e-300)) ** n, 1.0)


def _sse(v, delta, v_c, n):
    """Squared residuals summed over the points, for arrays of (v_c, n) pairs."""
    v_c, n = np.asarray(v_c)[:, None], np.asarray(n)[:, None]
    model = np.where(v[None, :] > v_c, (v_c / v[None, :]) ** n, 1.0)
    return ((model - delta[None, :]) ** 2).sum(axis=1)


def _best_n(v, delta, v_c, n_max=20.0, iterations=90):
    """For each candidate v_c, the n in (0, n_max] that minimises the residual (golden section)."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = np.zeros_like(v_c), np.full_like(v_c, n_max)
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = _sse(v, delta, v_c, c), _sse(v, delta, v_c, d)
    for _ in range(iterations):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        c_new, d_new = b - g * (b - a), a + g * (b - a)
        c, d = c_new, d_new
        fc, fd = _sse(v, delta, v_c, c), _sse(v, delta, v_c, d)
    n = (a + b) / 2.0
    return n, _sse(v, delta, v_c, n)


def fit_fill_ratio(speeds, ratios):
    """Least-squares fit of delta = (v_c / v)^n for v > v_c, delta = 1 below.
    Returns a dict with v_c, n, rms and the number of points above v_c, or
    with `reason` (and no v_c) when the data cannot determine both."""
    v, delta = np.asarray(speeds, dtype=float), np.asarray(ratios, dtype=float)
    keep = np.isfinite(v) & np.isfinite(delta) & (v > 0)
    v, delta = v[keep], delta[keep]
    if len(np.unique(v)) < 3:
        return {"reason": f"{len(np.unique(v))} distinct positive speeds; the fit needs 3 or more", "points": int(len(v))}
    if np.all(np.abs(delta - 1.0) < 1e-9):
        return {"reason": "every point has delta = 1: none is above the critical speed", "points": int(len(v))}
    lo, hi = v.min(), v.max()
    # v_c from well below the slowest point (all points above it) to the fastest.
    candidates = np.geomspace(lo / 20.0, hi, 600)
    for _ in range(4):
        n, sse = _best_n(v, delta, candidates)
        k = int(np.argmin(sse))
        step_lo = candidates[max(k - 1, 0)]
        step_hi = candidates[min(k + 1, len(candidates) - 1)]
        candidates = np.geomspace(step_lo, step_hi, 200)
    n, sse = _best_n(v, delta, candidates)
    k = int(np.argmin(sse))
    v_c, n_best, best = float(candidates[k]), float(n[k]), float(sse[k])
    above = int((v > v_c).sum())
    result = {"v_c": v_c, "n": n_best, "rms": math.sqrt(best / len(v)), "points": int(len(v)), "points_above": above}
    if n_best < 1e-6:
        return {"reason": "delta does not fall with the speed (n = 0)", "points": int(len(v))}
    if above < 2:
        return {"reason": f"only {above} point(s) above the critical speed; the fit needs 2 or more",
                "points": int(len(v))}
    return result


def is_speed(key):
    k = key.lower()
    return "speed" in k or "velocity" in k


def read_rows(path):
    if not Path(path).is_file():
        sys.exit(f"{path}: no such file; give the sweep.csv that diefill sweep writes.")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames or [], list(reader)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv", help="sweep.csv written by diefill sweep")
    parser.add_argument("-o", "--output", required=True, help="folder for the figure (PNG and SVG)")
    parser.add_argument("--metric", help="column to plot (default: fill_ratio, else dem.solid_fraction_mean)")
    parser.add_argument("--x", help="swept key on the x axis (default: the first one with several values)")
    parser.add_argument("--fit", choices=("auto", "yes", "no"), default="auto",
                        help="fit delta = (v_c/v)^n: auto when the key is a speed and the metric a fill ratio")
    parser.add_argument("--fit-json", help="write the metric, the key and the fit(s) to this JSON file")
    parser.add_argument("--title", default="", help="the study's name for the title")
    args = parser.parse_args()

    columns, rows = read_rows(args.csv)
    if "status" not in columns:
        sys.exit(f"{args.csv}: no `status` column; give the sweep.csv that diefill sweep writes.")
    keys = columns[1:columns.index("status")]
    done = [r for r in rows if r["status"] == "done"]
    if not done:
        sys.exit(f"{args.csv}: no finished point to plot.")
    swept = [k for k in keys if len({r[k] for r in rows}) > 1]
    x_key = args.x or (swept[0] if swept else keys[0])
    if x_key not in keys:
        sys.exit(f"--x {x_key}: not a swept key of {args.csv}; its keys are {', '.join(keys)}.")
    metrics = [c for c in columns[columns.index("status") + 1:] if any(number(r.get(c)) is not None for r in done)]
    if args.metric:
        metric = args.metric
        if metric not in metrics:
            sys.exit(f"--metric {metric}: no such numeric column in {args.csv}; it has {', '.join(metrics)}.")
    else:
        metric = next((m for m in DEFAULT_METRICS if m in metrics), metrics[0] if metrics else None)
        if metric is None:
            sys.exit(f"{args.csv}: the finished points have no numeric metric to plot.")
    # One line per combination of the other swept keys.
    others = [k for k in swept if k != x_key]
    if metric == RATE and WIDTH in columns and args.fit != "no":
        # The width's key is the first swept key that is not a seed; seeds are pooled.
        if not args.x:
            x_key = next((k for k in swept if k not in REPLICATE_KEYS), x_key)
        return discharge_plot(args, done, rows, x_key,
                              [k for k in swept if k != x_key and k not in REPLICATE_KEYS],
                              [k for k in swept if k in REPLICATE_KEYS])
    fit_wanted = args.fit == "yes" or (args.fit == "auto" and is_speed(x_key) and "fill_ratio" in metric)
    series = {}
    for r in done:
        y = number(r.get(metric))
        if y is None:
            continue
        series.setdefault(tuple(r[k] for k in others), []).append((r[x_key], y))
    numeric_x = all(number(x) is not None for points in series.values() for x, _ in points)
    categories = sorted({x for points in series.values() for x, _ in points}, key=lambda s: (number(s) is None, number(s) or 0, s))

    fig, ax = plt.subplots(figsize=(8, 5))
    fits = []
    for k, (label_values, points) in enumerate(sorted(series.items())):
        colour = f"C{k % 10}"
        label = ", ".join(f"{key}={value}" for key, value in zip(others, label_values)) or None
        if numeric_x:
            points.sort(key=lambda p: number(p[0]))
            xs = np.array([number(x) for x, _ in points])
        else:
            xs = np.array([categories.index(x) for x, _ in points], dtype=float)
        ys = np.array([y for _, y in points])
        ax.plot(xs, ys, "o-" if not fit_wanted else "o", color=colour, label=label)
        if fit_wanted and numeric_x:
            fit = fit_fill_ratio(xs, ys)
            fit["series"] = dict(zip(others, label_values))
            fits.append(fit)
            if "v_c" in fit:
                grid = np.geomspace(max(xs.min(), 1e-12) / 1.5, xs.max() * 1.1, 300)
                ax.plot(grid, law(grid, fit["v_c"], fit["n"]), "-", color=colour,
                        label=f"{label + ': ' if label else ''}fit v_c = {fit['v_c']:.4g}, n = {fit['n']:.3g}")
                ax.axvline(fit["v_c"], color=colour, ls=":", lw=1)
                print(f"fit{' (' + label + ')' if label else ''}: v_c = {fit['v_c']:.6g}, n = {fit['n']:.6g}, "
                      f"rms {fit['rms']:.3g} over {fit['points']} points")
            else:
                print(f"fit{' (' + label + ')' if label else ''}: none, {fit['reason']}")
    if not numeric_x:
        ax.set_xticks(range(len(categories)), categories, rotation=20)
    if fit_wanted and not numeric_x:
        print(f"fit: none, the values of {x_key} are not numbers")
    ax.set_xlabel(x_key)
    ax.set_ylabel(metric)
    title = f"{args.title + ': ' if args.title else ''}{metric} against {x_key} ({len(done)} of {len(rows)} points)"
    if fit_wanted:
        title += "\nfill-ratio law $\\delta = (v_c / v)^n$ above $v_c$"
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    safe = metric.replace("/", "_").replace(".", "_")
    out = Path(args.output) / f"sweep_{safe}"
    save(fig, out)
    if args.fit_json:
        record = {"x": x_key, "metric": metric, "figure": str(out) + ".png", "fit": fits if fit_wanted else None}
        Path(args.fit_json).write_text(json.dumps(record, indent=2) + "\n")


def discharge_plot(args, done, rows, x_key, others, replicate_keys=()):
    """The discharge rate against the outlet width (summary.json's discharge block,
    whatever key set the width), each run and each width's mean with its error,
    and Beverloo's law fitted to each line (beverloo_fit.fit_runs: the seeds of a
    width pooled, clogged runs left out, runs not steady named)."""
    numbers = ("width", "rate", "rate_standard_error", "bulk_density", "gravity", "mean_diameter",
               "trend_relative_change", "trend_p", "quiet_time", "particles_above_opening")
    series = {}
    for r in done:
        run = {name: number(r.get(f"dem.discharge.{name}")) for name in numbers}
        run.update({"point": r["point"], "clogged": r.get("dem.discharge.clogged"),
                    "steady": r.get("dem.discharge.steady"),
                    "replicate": ", ".join(f"{k}={r[k]}" for k in replicate_keys)})
        if run["width"] is not None:
            series.setdefault(tuple(r[k] for k in others), []).append(run)
    fig, ax = plt.subplots(figsize=(8, 5))
    fits = []
    for n, (label_values, runs) in enumerate(sorted(series.items())):
        colour = f"C{n % 10}"
        label = ", ".join(f"{key}={value}" for key, value in zip(others, label_values))
        prefix = f"{label}: " if label else ""
        dimensions = {number(r.get("dem.dimension")) for r in done} - {None}
        if dimensions - {2}:
            # In 3D the rate is kg/s through a slot of the die's depth: not the 2D law's kg/s per metre.
            fit = {"reason": "a 3D run: Beverloo's 2D law takes a rate per metre of slot; not fitted",
                   "points": len(runs), "widths": [], "excluded": [], "warnings": []}
        else:
            fit = fit_runs(runs)
        fit["law"] = "beverloo"
        fit["series"] = dict(zip(others, label_values))
        if replicate_keys:
            fit["replicate_keys"] = list(replicate_keys)
        fits.append(fit)
        # Every run (small), the clogged ones crossed; each width's mean with its error.
        excluded = {e["point"] for e in fit["excluded"]}
        unsteady = {w["point"] for w in fit["warnings"]}
        shown = [r for r in runs if r["rate"] is not None]
        for subset, marker, what in (([r for r in shown if r["point"] not in excluded | unsteady], ".", "runs"),
                                     ([r for r in shown if r["point"] in unsteady], "^", "runs not steady"),
                                     ([r for r in shown if r["point"] in excluded], "x", "runs left out")):
            if subset:
                ax.plot([r["width"] * 1e3 for r in subset], [r["rate"] for r in subset], marker, color=colour,
                        alpha=0.6, ms=6, label=f"{prefix}{what}")
        table = fit["widths"]
        if table:
            D = np.array([row["width"] for row in table])
            W = np.array([row["rate"] for row in table])
            sigma = np.array([np.nan if row["standard_error"] is None else row["standard_error"] for row in table])
            replicated = any(row["n"] > 1 for row in table)
            ax.errorbar(D * 1e3, W, yerr=np.nan_to_num(sigma), fmt="o", color=colour, capsize=3, mfc="none",
                        label=f"{prefix}{'mean over runs' if replicated else 'steady rate'} +- standard error")
        name = f"fit{' (' + label + ')' if label else ''}"
        for row in table:
            spread = (f", spread {row['spread']:.3g}, between-run se {row['between_standard_error']:.3g}"
                      if row["spread"] is not None else "")
            within = row["within_standard_error"]
            print(f"{name}: D = {row['width'] * 1e3:.4g} mm: n = {row['n']}, mean W = {row['rate']:.4g}{spread}, "
                  f"within-run se {'n/a' if within is None else f'{within:.3g}'}, "
                  f"se {'n/a' if row['standard_error'] is None else format(row['standard_error'], '.3g')}")
        mm = lambda width: "n/a" if width is None else f"{width * 1e3:.4g} mm"  # noqa: E731
        for e in fit["excluded"]:
            print(f"{name}: left out {e['point']} (D = {mm(e['width'])}): {e['reason']}")
        for w in fit["warnings"]:
            print(f"{name}: warning: {w['point']} (D = {mm(w['width'])}) {w['warning']}")
        if "C" in fit and "reason" not in fit:
            grid = np.linspace(max(fit["k"] * fit["d"], 0.0), D.max() * 1.1, 300)
            interval = lambda q: (f" [{fit[q + '_ci95'][0]:.3g}, {fit[q + '_ci95'][1]:.3g}]"  # noqa: E731
                                  if q + "_ci95" in fit else "")
            ax.plot(grid * 1e3, beverloo(grid, fit["C"], fit["k"], fit["rho_b"], fit["g"], fit["d"]), "-",
                    color=colour, label=f"{prefix}Beverloo C = {fit['C']:.3g}{interval('C')}, "
                                        f"k = {fit['k']:.3g}{interval('k')} (95 %)")
            chi2 = f", chi2/dof {fit['chi2_per_dof']:.3g}" if "chi2_per_dof" in fit else ""
            print(f"{name}: C = {fit['C']:.6g}{interval('C')}, k = {fit['k']:.6g}{interval('k')} (95 %), "
                  f"rms {fit['rms']:.3g} over {fit['points']} points ({fit['runs']} runs){chi2}")
        else:
            print(f"{name}: none, {fit['reason']}")
    ax.set_xlabel("outlet width D (mm)")
    ax.set_ylabel("discharge rate W (kg/s per m of depth)")
    ax.set_title(f"{args.title + ': ' if args.title else ''}discharge rate against outlet width "
                 f"({len(done)} of {len(rows)} points)\nBeverloo $W = C \\rho_b \\sqrt{{g}}\\,(D - k d)^{{3/2}}$")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    out = Path(args.output) / "sweep_dem_discharge_rate"
    save(fig, out)
    if args.fit_json:
        record = {"x": WIDTH, "swept_key": x_key, "metric": RATE, "figure": str(out) + ".png", "fit": fits}
        Path(args.fit_json).write_text(json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main()
