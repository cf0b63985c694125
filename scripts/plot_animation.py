#!/usr/bin/python3
"""Animations of the fill as GIFs: the DEM particles frame by frame, and the CFD
powder fraction at every written time.
    plot_animation.py [--cfd-only] out/STUDY -o DIR
--cfd-only: no DEM animation (the study's DEM result is an engine's dumps, not out/STUDY/dem)."""
import glob
from pathlib import Path

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

from plotlib import die_edges, die_text, draw_die, input_output_parser, open_h5, plt, text_attr


def dem_animation(dem_dir, output):
    frames = sorted(glob.glob(str(dem_dir / "frames" / "frame_*.h5")))
    if not frames:
        return
    with open_h5(frames[-1]) as f:
        study, edges = text_attr(f, "study_name"), die_edges(die_text(f))
    fig, ax = plt.subplots(figsize=(5, 7))
    draw_die(ax, edges)
    disks = PatchCollection([], cmap="viridis", linewidths=0)
    ax.add_collection(disks)
    disks.set_clim(0, 1)
    fig.colorbar(disks, ax=ax, label="speed (m/s)", shrink=0.8)
    title = ax.set_title("")

    def draw(k):
        with open_h5(frames[k]) as f:
            position, velocity, time = f["particles/position"][:], f["particles/velocity"][:], float(f.attrs["time"])
            # Each frame's own particles: those that left through open edges are gone from later frames.
            radius = f["particles/radius"][:]
        disks.set_paths([Circle(p, r) for p, r in zip(position, radius)])
        speed = np.linalg.norm(velocity, axis=1)
        disks.set_array(speed)
        disks.set_clim(0, max(1e-6, float(np.percentile(speed, 99)) if len(speed) else 0.0))
        title.set_text(f"{study}: DEM fill, t = {time:.3f} s")
        return disks, title

    FuncAnimation(fig, draw, frames=len(frames)).save(output, writer=PillowWriter(fps=6))
    plt.close(fig)
    print(f"wrote {output}")


def cfd_animation(compare_dir, output):
    series = compare_dir / "series.h5"
    if not series.exists():
        return
    with open_h5(compare_dir / "compare.h5") as f:
        study, model, edges = text_attr(f, "study_name"), text_attr(f, "model"), die_edges(die_text(f))
    with open_h5(series) as f:
        times, alpha = f["cfd/time"][:], f["cfd/alpha"][:]
        g = f["grid"].attrs
        spacing, x0, y0 = float(g["spacing"]), float(g["origin_x"]), float(g["origin_y"])
    if not len(times):
        return
    extent = (x0, x0 + alpha.shape[2] * spacing, y0, y0 + alpha.shape[1] * spacing)
    fig, ax = plt.subplots(figsize=(5, 7))
    image = ax.imshow(alpha[0], origin="lower", extent=extent, cmap="Blues", vmin=0, vmax=max(1e-9, np.nanmax(alpha)))
    draw_die(ax, edges)
    fig.colorbar(image, ax=ax, label="powder volume fraction (-)", shrink=0.8)
    title = ax.set_title("")

    def draw(k):
        image.set_data(alpha[k])
        title.set_text(f"{study}: CFD {model}, t = {times[k]:.3f} s")
        return image, title

    FuncAnimation(fig, draw, frames=len(times)).save(output, writer=PillowWriter(fps=6))
    plt.close(fig)
    print(f"wrote {output}")


def main():
    parser = input_output_parser(__doc__, "study_dir", input_help="out/STUDY")
    parser.add_argument("--cfd-only", action="store_true", help="no DEM animation")
    args = parser.parse_args()
    study_dir, out = Path(args.study_dir), Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    if not args.cfd_only:
        dem_animation(study_dir / "dem", out / "dem_fill.gif")
    for compare_dir in sorted((study_dir / "compare").glob("*")):
        cfd_animation(compare_dir, out / f"cfd_fill_{compare_dir.name}.gif")


if __name__ == "__main__":
    main()
