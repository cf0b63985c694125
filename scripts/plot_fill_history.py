#!/usr/bin/python3
"""Solid fraction of each named region over time, by DEM (lines) and CFD
(dashes), with where each run ended (at rest or still moving): the fill history.
    plot_fill_history.py out/STUDY/compare/MODEL -o DIR"""
from plotlib import CompareResult, input_output_parser, open_h5, plt, save, text_attr


def main():
    parser = input_output_parser(__doc__, "compare_dir")
    args = parser.parse_args()
    c = CompareResult(args.compare_dir)
    with open_h5(c.dir / "series.h5") as f:
        names = text_attr(f, "region_names").split(",")
        dem_t, dem = f["dem/time"][:], f["dem/region_solid_fraction"][:]
        cfd_t, cfd = f["cfd/time"][:], f["cfd/region_solid_fraction"][:]
    fig, ax = plt.subplots(figsize=(8, 5))
    for k, name in enumerate(names):
        colour = f"C{k % 10}"
        if len(dem_t):
            ax.plot(dem_t, dem[:, k], "-", color=colour, label=f"{name}: DEM")
        if len(cfd_t):
            ax.plot(cfd_t, cfd[:, k], "--", color=colour, label=f"{name}: CFD")
    # Where each run ended: at rest, or still moving at its cap (metrics.json "rest").
    for method, style in (("dem", "-"), ("cfd", "--")):
        rest = c.metrics.get("rest", {}).get(method, {})
        if rest.get("known"):
            state = "at rest" if rest.get("at_rest") else "still moving"
            ax.axvline(rest["run_end_time"], color="0.4", linestyle=style, linewidth=0.8)
            ax.annotate(f"{method.upper()} end: {state}", (rest["run_end_time"], 1.0),
                        xycoords=("data", "axes fraction"), rotation=90, va="top", ha="right", fontsize=7,
                        color="0.3")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("solid fraction of the region (-)")
    ax.set_title(f"{c.study}: fill history, DEM and CFD {c.model}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    save(fig, f"{args.output}/fill_history_{c.model}")


if __name__ == "__main__":
    main()
