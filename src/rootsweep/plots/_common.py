"""Shared plotting helpers: a pyplot-free Figure (Agg canvas), saving PNG + PDF atomically."""

import os
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import store

#: colours of the two strategies (the paper: growth pink, push green, Fig. 8)
COLOURS = {"growth": "#d6336c", "push": "#2b8a3e"}
MARKERS = {"growth": "o", "push": "^"}


def new_figure(ncols=1, nrows=1, width=4.2, height=3.4):
    fig = Figure(figsize=(width * ncols, height * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, list(axes.ravel())


def note(ax, text):
    """Say on a panel what is missing instead of drawing it."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center",
            fontsize=9, color="0.4", wrap=True)


def save(fig, out):
    """Write out (PNG) and the PDF beside it, each atomically; returns (png, pdf)."""
    png = Path(out).with_suffix(".png")
    pdf = png.with_suffix(".pdf")
    png.parent.mkdir(parents=True, exist_ok=True)
    for path, fmt in ((png, "png"), (pdf, "pdf")):
        tmp = path.with_name(f".{path.name}.tmp")
        fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight")
        os.replace(tmp, path)
    return png, pdf


def read(path):
    """A stored dataset (closed after reading)."""
    return store.read(path)
