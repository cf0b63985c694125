#!/usr/bin/python3
"""Side by side on the common grid: CFD mixture density against DEM bulk
density and their difference; CFD gauge pressure against DEM mean stress and
their difference.   plot_compare_fields.py out/STUDY/compare/MODEL -o DIR"""
import argparse

from plotlib import CompareResult, finite_range, plt, save


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("compare_dir")
    parser.add_argument("-o", "--output", required=True, help="folder for the figures")
    args = parser.parse_args()
    c = CompareResult(args.compare_dir)
    when = f"DEM t = {c.dem_time:.3g} s, CFD t = {c.cfd_time:.3g} s"
    for kind, (cfd, dem, diff, unit, cmap) in {
        "density": ("cfd_density", "dem_bulk_density", "density_difference", "kg/m^3", "cividis"),
        "pressure": ("cfd_pressure", "dem_mean_stress", "pressure_difference", "Pa", "magma"),
    }.items():
        fig, axes = plt.subplots(1, 3, figsize=(14, 6.5))
        lo, hi = finite_range(c.fields[cfd], c.fields[dem])
        c.show(axes[0], cfd, cmap, lo, hi, f"CFD {'mixture density' if kind == 'density' else 'gauge pressure p'} ({unit})")
        axes[0].set_title(f"CFD ({c.model})")
        c.show(axes[1], dem, cmap, lo, hi, f"DEM {'bulk density' if kind == 'density' else 'mean stress'} ({unit})")
        axes[1].set_title("DEM")
        m = finite_range(c.fields[diff], symmetric=True)
        c.show(axes[2], diff, "RdBu_r", m[0], m[1], f"DEM - CFD ({unit})")
        axes[2].set_title("difference")
        fig.suptitle(f"{c.study}: {kind}, DEM against CFD {c.model} on the common grid ({when})")
        fig.tight_layout()
        save(fig, f"{args.output}/{kind}_{c.model}")


if __name__ == "__main__":
    main()
