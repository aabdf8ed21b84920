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


#: the last figure saved (tests read its layout: layout_problems)
LAST = {}


def layout_problems(fig):
    """What a reader could not read at a glance, as a list of sentences: a data point under a
    legend drawn inside its axes or under a text, and two texts written over each other
    within one axes (annotations, notes; tick labels are left to matplotlib)."""
    from matplotlib.lines import Line2D
    from matplotlib.text import Text
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = []
    for k, ax in enumerate(fig.axes):
        points = []  # (label, display coordinates of its markers)
        for line in ax.get_lines():
            if not isinstance(line, Line2D) or not line.get_visible():
                continue
            xy = line.get_xydata()
            if len(xy) == 0 or line.get_marker() in (None, "", "None", " "):
                continue
            points.append((line.get_label(), ax.transData.transform(xy)))

        def covered(box, what):
            for label, pts in points:
                inside = (pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & \
                    (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)
                if inside.any():
                    out.append(f"axes {k}: {what} covers {int(inside.sum())} point(s) of "
                               f"{label!r}")

        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            covered(leg.get_window_extent(renderer), "the legend")
        texts = [t for t in ax.texts if t.get_visible() and t.get_text().strip()]
        # the text's own box (an annotation's leader line is not text)
        boxes = [Text.get_window_extent(t, renderer) for t in texts]
        for t, box in zip(texts, boxes):
            covered(box, f"the text {t.get_text()!r}")
        for i in range(len(texts)):
            for j in range(i + 1, len(texts)):
                if boxes[i].overlaps(boxes[j]):
                    out.append(f"axes {k}: {texts[i].get_text()!r} is written over "
                               f"{texts[j].get_text()!r}")
    return out


def save(fig, out):
    """Write out (PNG) and the PDF beside it, each atomically; returns (png, pdf)."""
    png = Path(out).with_suffix(".png")
    pdf = png.with_suffix(".pdf")
    png.parent.mkdir(parents=True, exist_ok=True)
    for path, fmt in ((png, "png"), (pdf, "pdf")):
        tmp = path.with_name(f".{path.name}.tmp")
        fig.savefig(tmp, format=fmt, dpi=150, bbox_inches="tight")
        os.replace(tmp, path)
    LAST["figure"] = fig
    return png, pdf


def read(path):
    """A stored dataset (closed after reading)."""
    return store.read(path)
