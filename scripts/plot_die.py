#!/usr/bin/python3
"""The die of a study as a figure: walls, open edges and vents, the named
regions and the fill region.   plot_die.py out/STUDY/study.toml -o die.png"""
import tomllib

from matplotlib.patches import Rectangle

from plotlib import die_edges, draw_die, input_output_parser, plt, save


def main():
    parser = input_output_parser(__doc__, "study")
    args = parser.parse_args()
    text = open(args.study).read()
    study = tomllib.loads(text)
    fig, ax = plt.subplots(figsize=(5.5, 7))
    for k, (name, box) in enumerate(study["die"].get("regions", {}).items()):
        (x0, y0), (x1, y1) = box["min"], box["max"]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=f"C{k}", alpha=0.18))
        ax.text(x0 + 0.01 * (x1 - x0), y0 + 0.02 * (y1 - y0), name, color=f"C{k}", fontsize=8)
    # A study that starts from a file alone (powder.fill.from) may have no fill region.
    if "region" in study["powder"]["fill"]:
        (x0, y0), (x1, y1) = study["powder"]["fill"]["region"]["min"], study["powder"]["fill"]["region"]["max"]
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, hatch="//", edgecolor="tab:orange",
                               label="fill region"))
    draw_die(ax, die_edges(text))
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{study['study']['name']}: the die, its regions and the fill region", fontsize=10)
    fig.tight_layout()
    save(fig, args.output)


if __name__ == "__main__":
    main()
