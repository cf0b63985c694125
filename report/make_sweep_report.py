#!/usr/bin/python3
"""Writes a sweep's report, SWEEP/report/index.html: what was swept, a table of
every point with its values, status and metrics (sweep.csv), the sweep plot and
the fill-ratio law's fit v_c, n (sweep.json). `diefill sweep` runs it at the end
of its collect step.

    report/make_sweep_report.py out/sweeps/STUDY
"""
import csv
import html
import sys
from pathlib import Path

from report_lib import figure, fmt, load_json, table, write_page

# Metric columns shown in the table (when present), besides fill_ratio and the plotted metric;
# sweep.csv has every column.
SHOWN = ("dem.fill_metrics.solid_fraction", "dem.fill_metrics.particles", "dem.solid_fraction_mean", "dem.time",
         "dem.end_reason", "dem.discharge.rate_standard_error", "dem.discharge.steady", "dem.discharge.clogged")


def number(text):
    try:
        return fmt(float(text), 4)
    except ValueError:
        return html.escape(text)


def beverloo_section(fits):
    rows, details = [], []
    for f in fits:
        series = ", ".join(f"{k} = {v}" for k, v in (f.get("series") or {}).items()) or "all points"
        if "C" in f and "reason" not in f:
            ci = lambda q: (f" [{fmt(f[q + '_ci95'][0], 3)}, {fmt(f[q + '_ci95'][1], 3)}]"  # noqa: E731
                            if q + "_ci95" in f else "")
            rows.append((html.escape(series), fmt(f["C"], 4) + ci("C"), fmt(f["k"], 4) + ci("k"), fmt(f.get("rms")),
                         fmt(f.get("chi2_per_dof")), fmt(f.get("points")), fmt(f.get("runs")), ""))
        else:
            rows.append((html.escape(series), "n/a", "n/a", "", "", fmt(f.get("points")), fmt(f.get("runs")),
                         html.escape(f.get("reason", ""))))
        widths = f.get("widths") or []
        if widths:
            details += [f"<h3>{html.escape(series)}: the points fitted, one a width</h3>",
                        table([(fmt(w["width"] * 1e3, 4), fmt(w["n"]), fmt(w["rate"], 4), fmt(w.get("spread")),
                                fmt(w.get("between_standard_error")), fmt(w.get("within_standard_error")),
                                fmt(w.get("standard_error")), html.escape(", ".join(map(str, w.get("points") or []))))
                               for w in widths],
                              ["D (mm)", "runs n", "mean W (kg/s/m)", "spread (sd)", "between-run se", "within-run se",
                               "se used", "points"])]
            excess = f.get("replicate_excess") or {}
            if excess.get("excess_dof"):
                details.append(f"<p>Run-to-run spread beyond the within-run errors: "
                               f"{fmt(100 * excess['excess_relative_sd'], 3)} % of the rate ({excess['excess_dof']} "
                               "degrees of freedom, pooled over the widths).</p>")
        notes = [f"left out {html.escape(str(e['point']))}: {html.escape(e['reason'])}"
                 for e in f.get("excluded") or []]
        notes += [f"warning, {html.escape(str(w['point']))}: {html.escape(w['warning'])}"
                  for w in f.get("warnings") or []]
        if notes:
            details.append("<ul>" + "".join(f"<li>{n}</li>" for n in notes) + "</ul>")
    return ["<h2>Beverloo's law</h2>",
            "<p>W = C rho_b sqrt(g) (D - k d)^(3/2) fitted to the steady discharge rates against the outlet width "
            "(weighted least squares, 95 % intervals from the fit's covariance; the runs of one width, other seeds, "
            "pooled into their mean with the error of the mean; clogged runs left out, runs whose window shows a "
            "trend named; scripts/beverloo_fit.py, docs/discharge.md).</p>",
            table(rows, ["series", "C [95 %]", "k [95 %]", "rms (kg/s/m)", "chi2/dof", "widths", "runs",
                         "no fit because"]),
            *details]


def fit_section(plot):
    fits = (plot or {}).get("fit")
    if fits and all(f.get("law") == "beverloo" for f in fits):
        return beverloo_section(fits)
    if fits is None:
        return ["<p>No fill-ratio law fit: it is made when the first swept key is a speed and the metric a fill "
                "ratio.</p>"]
    rows = []
    for f in fits:
        series = ", ".join(f"{k} = {v}" for k, v in (f.get("series") or {}).items()) or "all points"
        if "v_c" in f:
            rows.append((html.escape(series), fmt(f["v_c"], 4), fmt(f["n"], 4), fmt(f.get("rms")), fmt(f.get("points")),
                         ""))
        else:
            rows.append((html.escape(series), "n/a", "n/a", "", fmt(f.get("points")), html.escape(f.get("reason", ""))))
    return ["<h2>Fill-ratio law</h2>",
            "<p>delta = (v_c / v)^n above the critical speed v_c, delta = 1 below it (least squares, "
            "scripts/plot_sweep.py).</p>",
            table(rows, ["series", "v_c (m/s)", "n", "rms", "points", "no fit because"])]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sweep_dir = Path(sys.argv[1])
    record = load_json(sweep_dir / "sweep.json")
    if record is None or not (sweep_dir / "sweep.csv").exists():
        sys.exit(f"{sweep_dir}: no sweep.json and sweep.csv; run or collect the sweep first (diefill sweep ...).")
    with open(sweep_dir / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    swept = [k for k in record["keys"] if len(k["values"]) > 1]
    keys = [k["key"] for k in swept]
    plot = record.get("plot")
    metric = (plot or {}).get("metric")
    header = list(rows[0].keys()) if rows else []
    metrics = [c for c in ("fill_ratio", metric, *SHOWN) if c and c in header]
    metrics = list(dict.fromkeys(metrics))
    report_dir = sweep_dir / "report"

    fixed = [k for k in record["keys"] if len(k["values"]) <= 1]
    sections = [f"<h1>Sweep: {html.escape(record['study'])}</h1>",
                f"<p>Study file {html.escape(record['study_file'])}, mode {html.escape(record['mode'])}; "
                f"{record['done']} of {len(record['points'])} points done.</p>",
                table([(html.escape(k["key"]), html.escape(", ".join(map(str, k["values"])))) for k in swept]
                      + [(html.escape(k["key"]), html.escape(", ".join(map(str, k["values"]))) + " (every point)")
                         for k in fixed], ["key", "values"]),
                "<h2>Points</h2>",
                table([(html.escape(r["point"]), *(number(r[k]) for k in keys), html.escape(r["status"]),
                        *(number(r.get(m, "")) for m in metrics)) for r in rows],
                      ["point", *keys, "status", *metrics]),
                f"<p>Every column of every point: {html.escape(str(sweep_dir / 'sweep.csv'))}.</p>"]
    if plot and plot.get("figure"):
        sections += ["<h2>Plot</h2>",
                     figure(report_dir, Path(plot["figure"]), f"{plot.get('metric')} against {plot.get('x')}")]
    sections += fit_section(plot)
    write_page(report_dir, f"sweep {record['study']}", sections, footer="Written by DieFill's report/make_sweep_report.py from the sweep's outputs.")


if __name__ == "__main__":
    main()
