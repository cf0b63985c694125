"""Shared pieces of DieFill's plotting scripts: reading the outputs (HDF5,
CSV, JSON) and drawing the die, so that every figure has the same look:
axes in metres, colour bars with units, a title naming study, model and time.
Run with /usr/bin/python3 (Debian's, which has matplotlib, h5py and numpy)."""
import argparse
import contextlib
import json
import sys
import tomllib
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported)
import numpy as np  # noqa: E402


def input_output_parser(doc, input_name, input_help=None, output_help=None):
    """The command line most scripts share, `SCRIPT INPUT -o OUTPUT`: a parser
    described by the first line of the script's docstring `doc`, with the
    positional `input_name` and the required -o/--output. Add the script's own
    options to it, then parse."""
    parser = argparse.ArgumentParser(description=doc.split("\n")[0])
    parser.add_argument(input_name, help=input_help)
    parser.add_argument("-o", "--output", required=True, help=output_help)
    return parser


@contextlib.contextmanager
def open_h5(path):
    """An HDF5 output opened for reading. A file that cannot be opened, or lacks
    what the script reads from it (damaged, cut short, another program's), ends
    the script with a message naming the file instead of a traceback."""
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        sys.exit(f"{path}: cannot read it as HDF5 ({error}); rerun the stage that wrote it.")
    with f:
        try:
            yield f
        except (KeyError, OSError, ValueError, TypeError) as error:
            sys.exit(f"{path}: damaged or not a DieFill output ({type(error).__name__}: {error}); "
                     "rerun the stage that wrote it.")


def text_attr(h5, name):
    value = h5.attrs[name]
    return value.decode() if isinstance(value, bytes) else str(value)


def die_text(h5):
    """The study text to draw the die from: the resolved study where the output
    has it (its outline holds the corners also when the study file reads them
    from a drawing), else the study as given."""
    return text_attr(h5, "study_resolved" if "study_resolved" in h5.attrs else "study_text")


def die_edges(study_text):
    """The outline's edges as (a, b, kind), from a study's text."""
    text = "\n".join(line for line in study_text.splitlines() if not line.startswith("# --set"))
    die = tomllib.loads(text)["die"]
    corners = [tuple(c) for c in die["outline"]][:-1]
    open_edges, vents = set(die.get("open_edges", [])), set(die.get("vent_edges", []))
    return [(a, corners[(i + 1) % len(corners)], "atmosphere" if i in open_edges else "vent" if i in vents else "wall")
            for i, a in enumerate(corners)]


EDGE_STYLE = {"wall": dict(color="black", lw=2), "atmosphere": dict(color="tab:blue", lw=1.5, ls="--"),
              "vent": dict(color="tab:green", lw=2.5, ls=":")}


def draw_die(ax, edges):
    for a, b, kind in edges:
        ax.plot([a[0], b[0]], [a[1], b[1]], **EDGE_STYLE[kind])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


class CompareResult:
    """compare.h5 of one study and model: the grid, every field, the metrics."""

    def __init__(self, compare_dir):
        self.dir = Path(compare_dir)
        path = self.dir / "compare.h5"
        if not path.exists():
            sys.exit(f"{path}: no comparison here; run `diefill compare STUDY --model M` first.")
        with open_h5(path) as f:
            self.study = text_attr(f, "study_name")
            self.study_text = text_attr(f, "study_text")
            self.die_text = die_text(f)
            self.model = text_attr(f, "model")
            self.dem_time = float(f.attrs["dem_time"])
            self.cfd_time = float(f.attrs["cfd_time"])
            self.metrics = json.loads(text_attr(f, "metrics"))
            g = f["grid"].attrs
            self.spacing, self.origin = float(g["spacing"]), (float(g["origin_x"]), float(g["origin_y"]))
            self.fields = {name: f["fields"][name][:] for name in f["fields"]}
        ny, nx = self.fields["inside_fraction"].shape
        self.extent = (self.origin[0], self.origin[0] + nx * self.spacing,
                       self.origin[1], self.origin[1] + ny * self.spacing)
        self.edges = die_edges(self.die_text)

    def show(self, ax, name, cmap="viridis", vmin=None, vmax=None, label=""):
        image = ax.imshow(self.fields[name], origin="lower", extent=self.extent, cmap=cmap, vmin=vmin, vmax=vmax,
                          interpolation="nearest")
        draw_die(ax, self.edges)
        plt.colorbar(image, ax=ax, label=label, shrink=0.85)
        return image


def save(fig, path):
    """PNG and SVG side by side."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path.with_suffix(".png"), dpi=110)
    fig.savefig(path.with_suffix(".svg"))
    plt.close(fig)
    print(f"wrote {path.with_suffix('.png')}")


def finite_range(*arrays, symmetric=False):
    values = np.concatenate([a[np.isfinite(a)].ravel() for a in arrays if np.isfinite(a).any()] or [np.zeros(1)])
    lo, hi = float(np.percentile(values, 1)), float(np.percentile(values, 99))
    if symmetric:
        m = max(abs(lo), abs(hi)) or 1.0
        return -m, m
    return lo, hi if hi > lo else lo + 1.0
