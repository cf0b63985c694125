#!/usr/bin/python3
"""Outflow: the mass that left through each open edge against time, from a DEM
run's outflow.csv (one row per particle that left). Nothing is drawn when no
particle left.
    plot_outflow.py out/STUDY/dem -o DIR"""
import csv
import json
from pathlib import Path

import numpy as np

from plotlib import input_output_parser, plt, save


def main():
    parser = input_output_parser(__doc__, "dem_dir")
    args = parser.parse_args()
    dem = Path(args.dem_dir)
    path = dem / "outflow.csv"
    if not path.exists():
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    summary = json.loads((dem / "summary.json").read_text()) if (dem / "summary.json").exists() else {}
    dimension = summary.get("dimension", 2)
    unit = "kg/m" if dimension == 2 else "kg"
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for edge in sorted({int(r["edge"]) for r in rows}):
        mine = [r for r in rows if int(r["edge"]) == edge]
        t = np.array([float(r["time"]) for r in mine])
        m = np.array([float(r["edge_mass"]) for r in mine])
        # A step per particle, from zero at the first departure's time.
        ax.step(np.concatenate(([t[0]], t)), np.concatenate(([0.0], m)), where="post",
                label=f"edge {edge}: {len(mine)} particles, {m[-1]:.4g} {unit}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"mass that left ({unit})")
    ax.set_title(f"{summary.get('study', dem.parent.name)}: outflow through the open edges")
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, Path(args.output) / "outflow.png")


if __name__ == "__main__":
    main()
