#!/usr/bin/python3
"""Draws a DEM frame like the reference study's figures 19-25: the die, the disks
to scale coloured by speed or by local solid fraction, and the contact force
chains as lines whose width is proportional to the normal force (figure 22).

    scripts/plot_dem_snapshot.py out/STUDY/dem/frames/frame_000012.h5 -o snapshot.png
        [--colour speed|solid_fraction] [--no-chains] [--svg]
"""

import numpy as np
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle

from plotlib import EDGE_STYLE, die_edges, die_text, input_output_parser, open_h5, plt, text_attr


def local_solid_fraction(position, radius, window):
    """Solid fraction in a square window of side `window` around each particle:
    the disks are rasterised on pixels of a third of the smallest radius, and
    the covered share of the window's pixels is read off a summed-area table."""
    pixel = radius.min() / 3.0
    lo = position.min(axis=0) - radius.max() - window
    shape = np.ceil((position.max(axis=0) + radius.max() + window - lo) / pixel).astype(int) + 1
    covered = np.zeros((shape[1], shape[0]), dtype=bool)
    for (x, y), r in zip(position, radius):
        i0, i1 = int((x - r - lo[0]) / pixel), int((x + r - lo[0]) / pixel) + 1
        j0, j1 = int((y - r - lo[1]) / pixel), int((y + r - lo[1]) / pixel) + 1
        xs = lo[0] + (np.arange(i0, i1) + 0.5) * pixel
        ys = lo[1] + (np.arange(j0, j1) + 0.5) * pixel
        covered[j0:j1, i0:i1] |= (xs[None, :] - x) ** 2 + (ys[:, None] - y) ** 2 <= r * r
    table = np.zeros((shape[1] + 1, shape[0] + 1))
    table[1:, 1:] = covered.cumsum(axis=0).cumsum(axis=1)
    half = max(1, int(round(0.5 * window / pixel)))
    i = ((position[:, 0] - lo[0]) / pixel).astype(int)
    j = ((position[:, 1] - lo[1]) / pixel).astype(int)
    i0, i1 = np.clip(i - half, 0, shape[0]), np.clip(i + half, 0, shape[0])
    j0, j1 = np.clip(j - half, 0, shape[1]), np.clip(j + half, 0, shape[1])
    count = table[j1, i1] - table[j0, i1] - table[j1, i0] + table[j0, i0]
    return count / ((i1 - i0) * (j1 - j0))


def main():
    parser = input_output_parser(__doc__, "frame", input_help="a DEM frame, out/STUDY/dem/frames/frame_NNNNNN.h5", output_help="PNG file to write")
    parser.add_argument("--colour", choices=["speed", "solid_fraction"], default="speed")
    parser.add_argument("--no-chains", action="store_true", help="leave out the force chains")
    parser.add_argument("--svg", action="store_true", help="also write an SVG beside the PNG")
    args = parser.parse_args()

    with open_h5(args.frame) as f:
        position = f["particles/position"][:]
        radius = f["particles/radius"][:]
        velocity = f["particles/velocity"][:]
        branch = f["contacts/branch"][:]
        normal_force = f["contacts/normal_force"][:]
        time, cycle = float(f.attrs["time"]), int(f.attrs["cycle"])
        study_name, study_text = text_attr(f, "study_name"), die_text(f)
        dimension = int(f.attrs.get("dimension", 2))
    if dimension == 3:
        # Spheres seen from the front (looking along -z onto the outline's
        # plane): drawn back to front, so the nearest hide those behind.
        order = np.argsort(position[:, 2])
        position, radius, velocity = position[order, :2], radius[order], velocity[order]
        branch = branch.reshape(-1, 2, 3)[:, :, :2].reshape(-1, 4)

    edges = die_edges(study_text)
    xs = [p[0] for a, b, _ in edges for p in (a, b)]
    ys = [p[1] for a, b, _ in edges for p in (a, b)]
    width, height = max(xs) - min(xs), max(ys) - min(ys)
    # At least 5 inches wide, so that a tall, narrow die keeps its title and labels.
    fig, ax = plt.subplots(figsize=(max(6.0, 2.0 + 7.0 * width / max(width, height)), 1.0 + 8.0 * height / max(width, height)))

    if args.colour == "speed" or dimension == 3:  # a projected 3D bed has no area fraction
        values, label, cmap = np.linalg.norm(velocity, axis=1), "speed (m/s)", "viridis"
    else:
        values = local_solid_fraction(position, radius, 6.0 * radius.max())
        label, cmap = "local solid fraction, 6 r_max window (-)", "cividis"
    disks = PatchCollection([Circle(p, r) for p, r in zip(position, radius)], cmap=cmap, linewidths=0)
    disks.set_array(values)
    ax.add_collection(disks)
    fig.colorbar(disks, ax=ax, label=label, shrink=0.8)

    if not args.no_chains and len(normal_force) and normal_force.max() > 0:
        segments = branch.reshape(-1, 2, 2)
        widths = 4.0 * normal_force / normal_force.max()
        keep = widths > 0.05
        ax.add_collection(LineCollection(segments[keep], linewidths=widths[keep], colors="crimson", alpha=0.9))

    for a, b, kind in edges:
        ax.plot([a[0], b[0]], [a[1], b[1]], **EDGE_STYLE[kind])

    ax.set_aspect("equal")
    margin = 0.03 * max(width, height)
    ax.set_xlim(min(xs) - margin, max(xs) + margin)
    ax.set_ylim(min(ys) - margin, max(ys) + margin)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    chains = "" if args.no_chains else ", force chains (width ~ normal force)"
    kind = "spheres, 3D, seen along z" if dimension == 3 else "particles"
    ax.set_title(f"{study_name}: DEM, t = {time:.3f} s (cycle {cycle})\n{len(radius)} {kind}{chains}", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    if args.svg:
        fig.savefig(args.output.rsplit(".", 1)[0] + ".svg")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
