#!/usr/bin/python3
"""CFD snapshots like the reference study's figures 4-11: the powder fraction
with velocity vectors at chosen times, and the final pressure (figure 12).
    plot_cfd_snapshots.py out/STUDY/compare/MODEL -o DIR [--times 0.2 0.35 0.5 1.0]"""

import numpy as np

from plotlib import CompareResult, draw_die, input_output_parser, open_h5, plt, save


def main():
    parser = input_output_parser(__doc__, "compare_dir")
    parser.add_argument("--times", type=float, nargs="*", help="times to draw (default: four spread over the run)")
    args = parser.parse_args()
    c = CompareResult(args.compare_dir)
    with open_h5(c.dir / "series.h5") as f:
        times, alpha, pressure, velocity = f["cfd/time"][:], f["cfd/alpha"][:], f["cfd/p"][:], f["cfd/velocity"][:]
    if not len(times):
        raise SystemExit(f"{c.dir}/series.h5 holds no CFD time")
    wanted = args.times or list(np.linspace(times[0], times[-1], 5)[1:])
    picks = sorted({int(np.argmin(abs(times - t))) for t in wanted})
    fig, axes = plt.subplots(1, len(picks), figsize=(3.6 * len(picks) + 1, 6.5), squeeze=False)
    ny, nx = alpha.shape[1:]
    x = c.extent[0] + (np.arange(nx) + 0.5) * c.spacing
    y = c.extent[2] + (np.arange(ny) + 0.5) * c.spacing
    step = max(1, nx // 12)
    for ax, k in zip(axes[0], picks):
        image = ax.imshow(alpha[k], origin="lower", extent=c.extent, cmap="Blues", vmin=0, vmax=max(1e-9, np.nanmax(alpha)))
        u, v = velocity[k, ::step, ::step, 0], velocity[k, ::step, ::step, 1]
        ax.quiver(x[::step], y[::step], u, v, color="crimson", scale_units="xy", angles="xy",
                  scale=max(1e-9, np.nanmax(np.hypot(u, v))) / (1.5 * step * c.spacing))
        draw_die(ax, c.edges)
        ax.set_title(f"t = {times[k]:.3g} s", fontsize=10)
    fig.colorbar(image, ax=axes[0].tolist(), label="powder volume fraction (-)", shrink=0.8)
    fig.suptitle(f"{c.study}: CFD {c.model}, powder fraction and velocity (arrows)")
    save(fig, f"{args.output}/cfd_snapshots_{c.model}")

    fig, ax = plt.subplots(figsize=(5.5, 7))
    image = ax.imshow(pressure[-1], origin="lower", extent=c.extent, cmap="magma")
    draw_die(ax, c.edges)
    fig.colorbar(image, ax=ax, label="pressure p (Pa)", shrink=0.85)
    ax.set_title(f"{c.study}: CFD {c.model}, pressure at t = {times[-1]:.3g} s")
    fig.tight_layout()
    save(fig, f"{args.output}/cfd_pressure_{c.model}")


if __name__ == "__main__":
    main()
