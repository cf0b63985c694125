#!/usr/bin/python3
"""Feed-shoe and vibration results of a DEM run: the density map left behind
(density_map.csv) and the wall forces over time (wall_forces.csv), titled with
the fill ratio (fill_metrics.json).   plot_feed_shoe.py out/STUDY/dem -o DIR"""
import csv
import json
import sys
from pathlib import Path

import numpy as np

from plotlib import input_output_parser, plt, save


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    parser = input_output_parser(__doc__, "dem_dir", input_help="the DEM output folder (out/STUDY/dem)", output_help="folder for the figures (PNG and SVG)")
    parser.add_argument("--sets", default="", help="comma-separated wall sets/edges to plot (default: every set)")
    args = parser.parse_args()
    dem = Path(args.dem_dir)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    metrics_file = dem / "fill_metrics.json"
    if not metrics_file.is_file():
        sys.exit(f"{metrics_file}: no such file; the study needs [metrics] fill_region and a finished run.")
    metrics = json.loads(metrics_file.read_text())
    label = f"{metrics['region']}: solid fraction {metrics['solid_fraction']:.3f}"
    if "fill_ratio" in metrics:
        label += f", fill ratio {metrics['fill_ratio']:.3f}"
    if "gamma" in metrics:
        label += f", Gamma {metrics['gamma']:.2f}"

    cells = read_csv(dem / "density_map.csv")
    x = np.array([float(c["x"]) for c in cells])
    y = np.array([float(c["y"]) for c in cells])
    phi = np.array([float(c["solid_fraction"]) for c in cells])
    inside = np.array([float(c["inside_fraction"]) for c in cells])
    xs, ys = np.unique(x), np.unique(y)
    grid = np.full((len(ys), len(xs)), np.nan)
    for xi, yi, p, a in zip(x, y, phi, inside):
        if a > 0.5:
            grid[np.searchsorted(ys, yi), np.searchsorted(xs, xi)] = p
    fig, ax = plt.subplots(figsize=(8, 4.5))
    dx = xs[1] - xs[0] if len(xs) > 1 else 1.0
    extent = [1e3 * (xs[0] - dx / 2), 1e3 * (xs[-1] + dx / 2), 1e3 * (ys[0] - dx / 2), 1e3 * (ys[-1] + dx / 2)]
    image = ax.imshow(grid, origin="lower", extent=extent, vmin=0.0, vmax=0.9, cmap="viridis")
    fig.colorbar(image, ax=ax, label="solid fraction (-)")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"density left behind at t = {metrics['time']:.3g} s\n{label}")
    fig.tight_layout()
    save(fig, out / "density_map")

    forces = dem / "wall_forces.csv"
    if forces.is_file():
        rows = read_csv(forces)
        wanted = [s for s in args.sets.split(",") if s] or sorted({r["set"] for r in rows if not r["set"].startswith("edge")})
        fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for name in wanted:
            t = np.array([float(r["time"]) for r in rows if r["set"] == name])
            for k, component in enumerate(("fx", "fy")):
                f = np.array([float(r[component]) for r in rows if r["set"] == name])
                axes[k].plot(t, f, lw=0.8, label=name)
        axes[0].set_ylabel("F_x on the walls (N/m)")
        axes[1].set_ylabel("F_y on the walls (N/m)")
        axes[1].set_xlabel("time (s)")
        axes[0].set_title("force of the particles on each wall set")
        for a in axes:
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
        fig.tight_layout()
        save(fig, out / "wall_forces")
    print(f"{label}; figures in {out}")


if __name__ == "__main__":
    main()
