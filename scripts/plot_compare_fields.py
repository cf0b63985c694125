#!/usr/bin/python3
"""Side by side on the common grid: CFD mixture density against DEM bulk
density and their difference; the CFD stress (gauge pressure; for kinetic the
particles' pressure plus the gauge gas pressure) against the DEM vertical
stress sigma_yy and their difference, with the DEM mean stress beside them
(shown, not compared).   plot_compare_fields.py out/STUDY/compare/MODEL -o DIR"""

from plotlib import CompareResult, finite_range, input_output_parser, plt, save


def main():
    parser = input_output_parser(__doc__, "compare_dir", output_help="folder for the figures")
    args = parser.parse_args()
    c = CompareResult(args.compare_dir)
    when = f"DEM t = {c.dem_time:.3g} s, CFD t = {c.cfd_time:.3g} s"
    # Older outputs: the gauge pressure against the DEM mean stress.
    new = "cfd_stress" in c.fields
    measure = c.metrics["profile"].get("cfd_stress", "gauge pressure")
    stress = ("cfd_stress", "dem_vertical_stress", "stress_difference") if new else \
        ("cfd_pressure", "dem_mean_stress", "pressure_difference")
    for kind, (cfd, dem, diff, unit, cmap) in {
        "density": ("cfd_density", "dem_bulk_density", "density_difference", "kg/m^3", "cividis"),
        "pressure": (*stress, "Pa", "magma"),
    }.items():
        beside = kind == "pressure" and new
        fig, axes = plt.subplots(1, 4 if beside else 3, figsize=(18.5 if beside else 14, 6.5))
        lo, hi = finite_range(c.fields[cfd], c.fields[dem])
        c.show(axes[0], cfd, cmap, lo, hi, f"CFD {'mixture density' if kind == 'density' else measure} ({unit})")
        axes[0].set_title(f"CFD ({c.model})")
        dem_label = "bulk density" if kind == "density" else "vertical stress sigma_yy" if new else "mean stress"
        c.show(axes[1], dem, cmap, lo, hi, f"DEM {dem_label} ({unit})")
        axes[1].set_title("DEM")
        m = finite_range(c.fields[diff], symmetric=True)
        c.show(axes[2], diff, "RdBu_r", m[0], m[1], f"DEM - CFD ({unit})")
        axes[2].set_title("difference")
        if beside:
            c.show(axes[3], "dem_mean_stress", cmap, lo, hi, f"DEM mean stress -tr(sigma)/2 ({unit})")
            axes[3].set_title("DEM mean stress (shown, not compared)")
        what = "vertical stress" if beside else kind
        fig.suptitle(f"{c.study}: {what}, DEM against CFD {c.model} on the common grid ({when})")
        fig.tight_layout()
        save(fig, f"{args.output}/{kind}_{c.model}")


if __name__ == "__main__":
    main()
