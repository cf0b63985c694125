#!/usr/bin/python3
"""DEM measurements: the porosity in the measurement circles (spheres in 3D; a
map and its distribution) and the tracked particles' speed against time.
    plot_dem_measurements.py out/STUDY/dem -o DIR"""
import csv
import glob
from pathlib import Path

import numpy as np
from matplotlib.patches import Circle

from plotlib import die_edges, die_text, draw_die, input_output_parser, open_h5, plt, save, text_attr


def main():
    parser = input_output_parser(__doc__, "dem_dir")
    args = parser.parse_args()
    dem = Path(args.dem_dir)
    frames = sorted(glob.glob(str(dem / "frames" / "frame_*.h5")))
    if not frames:
        raise SystemExit(f"{dem}: no DEM frames; run `diefill dem STUDY` first.")
    with open_h5(frames[-1]) as f:
        study, text, time = text_attr(f, "study_name"), die_text(f), float(f.attrs["time"])
        dimension = int(f.attrs.get("dimension", 2))
    # The densest packing of equal disks (2D) or spheres (3D) as a reference.
    if dimension == 3:
        shape, densest = "spheres", ("face-centred cubic packing", 1 - np.pi / (3 * np.sqrt(2)))
    else:
        shape, densest = "circles", ("hexagonal packing", 1 - np.pi / (2 * np.sqrt(3)))
    edges = die_edges(text)

    with open(dem / "measurements.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    if rows:
        porosity = np.array([float(r["porosity"]) for r in rows])
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 6), gridspec_kw={"width_ratios": [1.2, 1]})
        cmap = plt.get_cmap("viridis")
        lo, hi = porosity.min(), max(porosity.max(), porosity.min() + 1e-6)
        for r, n in zip(rows, porosity):
            a.add_patch(Circle((float(r["x"]), float(r["y"])), float(r["radius"]), color=cmap((n - lo) / (hi - lo))))
        draw_die(a, edges)
        mappable = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(lo, hi))
        fig.colorbar(mappable, ax=a, label="porosity (-)", shrink=0.8)
        a.set_title(f"measurement {shape}" + (" (centred at half the depth)" if dimension == 3 else ""))
        b.hist(porosity, bins=min(20, max(5, len(porosity) // 2)), color="C0")
        b.axvline(densest[1], color="k", ls="--", label=f"{densest[0]}, {densest[1]:.4f}")
        b.set_xlabel("porosity (-)")
        b.set_ylabel(shape)
        b.set_title(f"mean {porosity.mean():.3f}, std {porosity.std():.3f}")
        b.legend(fontsize=8)
        fig.suptitle(f"{study}: DEM porosity in {len(rows)} measurement {shape}, t = {time:.3g} s")
        fig.tight_layout()
        save(fig, Path(args.output) / "dem_porosity")

    history = dem / "history.h5"
    if history.exists():
        with open_h5(history) as f:
            ids, t, v = f["id"][:], f["time"][:], f["velocity"][:]
        fig, ax = plt.subplots(figsize=(8, 4.5))
        for k, pid in enumerate(ids[:12]):
            ax.plot(t, np.linalg.norm(v[:, k, :], axis=1), lw=1, label=f"particle {pid}")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("speed (m/s)")
        ax.set_title(f"{study}: DEM particle histories ({len(ids)} tracked, {min(12, len(ids))} shown)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3)
        fig.tight_layout()
        save(fig, Path(args.output) / "dem_particle_history")


if __name__ == "__main__":
    main()
