#!/usr/bin/python3
"""Vertical stress against depth in the profile region: the DEM's vertical
stress sigma_yy against the CFD's stress (the gauge pressure; for kinetic the
particles' pressure plus the gauge gas pressure), the DEM's mean stress beside
them (shown, not compared), the hydrostatic line and the fitted Janssen curves.
    plot_profiles.py out/STUDY/compare/MODEL -o DIR"""
import csv

import numpy as np

from plotlib import CompareResult, input_output_parser, plt, save


def janssen_label(fit):
    """K mu_w with its 95 % interval, or why there is none (metrics.json's janssen_*)."""
    if fit.get("k_mu") is None:
        return "not fitted"
    high = "inf" if fit.get("k_mu_high") is None else f"{fit['k_mu_high']:.2g}"
    if not fit.get("arching_measurable", fit["k_mu"] > 0):
        return f"no measurable arching (K mu_w 0 to {high})"
    return f"K mu_w = {fit['k_mu']:.3g} (95 %: {fit.get('k_mu_low', 0):.2g} to {high})"


def main():
    parser = input_output_parser(__doc__, "compare_dir")
    args = parser.parse_args()
    c = CompareResult(args.compare_dir)
    with open(c.dir / "profiles.csv") as f:
        rows = list(csv.DictReader(f))
    col = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}
    p = c.metrics["profile"]
    # What the CFD side of the comparison is (older outputs: the gauge pressure).
    measure = p.get("cfd_stress", "gauge pressure")
    fig, ax = plt.subplots(figsize=(7, 6))
    if rows:
        d, e = col["dem_depth"], col["cfd_depth"]
        cfd_stress = col.get("cfd_stress", col["cfd_pressure"])
        ax.plot(col["dem_vertical_stress"][d > 0], d[d > 0], "o", ms=4, label="DEM vertical stress sigma_yy (compared)")
        ax.plot(col["dem_mean_stress"][d > 0], d[d > 0], "s", ms=3, mfc="none", color="0.5",
                label="DEM mean stress -tr(sigma)/2 (shown, not compared)")
        ax.plot(cfd_stress[e > 0], e[e > 0], "^", ms=4, label=f"CFD {measure} ({c.model}, compared)")
        if measure != "gauge pressure":
            ax.plot(col["cfd_pressure"][e > 0], e[e > 0], "v", ms=3, mfc="none", color="C2",
                    label="CFD gauge gas pressure (part of it)")
        ax.plot(col["hydrostatic"][d > 0], d[d > 0], "k--", label=f"hydrostatic, rho_bulk = {p['bulk_density']:.0f} kg/m^3")
        jd, jc = p["janssen_dem"], p["janssen_cfd"]
        ax.plot(col["janssen_dem"][d > 0], d[d > 0], "C0-", label=f"Janssen fit to DEM: {janssen_label(jd)}")
        ax.plot(col["janssen_cfd"][e > 0], e[e > 0], "C2-", label=f"Janssen fit to CFD {measure}: {janssen_label(jc)}")
    ax.invert_yaxis()
    ax.set_xlabel("vertical stress (Pa, compression positive)")
    ax.set_ylabel("depth below the powder surface (m)")
    ax.set_title(f"{c.study}: vertical stress against depth in '{p['region']}' (width {p['width']:.3g} m)\n"
                 f"DEM t = {c.dem_time:.3g} s, CFD {c.model} t = {c.cfd_time:.3g} s")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, f"{args.output}/pressure_depth_{c.model}")


if __name__ == "__main__":
    main()
