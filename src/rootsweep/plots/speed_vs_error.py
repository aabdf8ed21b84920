"""Speed against error: wall time vs relative error of the steady pressure, per lever."""

import numpy as np
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from ._common import new_figure, note, read, save

LEVER_MARKERS = {"safety": "s", "velocity": "^", "density_scale": "D",
                 "representation": "P", "chamber_scale": "v", "default": "o",
                 "reference": "*", "refinement": "h", "active_zone": "X",
                 "refinement+active_zone": "p", "spectral": "d"}


CHAMBER_VALUED = ("chamber_scale", "refinement", "active_zone", "refinement+active_zone")
#: short names for the point labels (the legend gives the full lever names)
SHORT = {"safety": "safety", "spectral": "spectral", "velocity": "v", "density_scale": "mass x",
         "representation": "", "seed": "seed", "chamber_scale": "plain",
         "refinement": "refined", "active_zone": "active zone",
         "refinement+active_zone": "refined + a.z."}


def point_label(lever, value):
    """'safety 0.8', 'v 2', 'refined, x2 chamber', 'sphere_chain', ... for one point."""
    v = str(value)
    try:
        v = f"{float(value):g}"
    except (TypeError, ValueError):
        pass
    if lever in CHAMBER_VALUED:
        return f"{SHORT[lever]}, x{v} chamber"
    short = SHORT.get(lever, lever)
    if short.endswith("x"):
        return f"{short}{v}"
    return f"{short} {v}".strip()


#: label offsets tried in turn [points]: right of the point, above, below, left, further out
OFFSETS = tuple((sx * r, dy) for r in (4, 10, 18) for dy in (3, -9, 11, -17, 19, -25)
                for sx in (1, -1))


def _overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _place_labels(ax, labels, obstacles, size=6):
    """Annotate each (x, y, text) at the first offset whose box (estimated from the text
    length, in display coordinates once the layout is settled) overlaps no label already
    placed, no marker or error bar (obstacles: (x, y, y_lo, y_hi) in data coordinates) and
    stays inside the axes; the first offset if none is free."""
    fig = ax.figure
    ax.autoscale_view()
    fig.canvas.draw()  # the constrained layout settles the axes before anything is measured
    pt = fig.dpi / 72.0
    frame = ax.get_window_extent()
    blocked = []
    for x, y, lo, hi in obstacles:
        px, py = ax.transData.transform((x, y))
        _, plo = ax.transData.transform((x, lo))
        _, phi = ax.transData.transform((x, hi))
        blocked.append((px - 4 * pt, min(py - 4 * pt, plo), px + 4 * pt, max(py + 4 * pt, phi)))
    boxes = []
    for x, y, tag in sorted(labels):
        px, py = ax.transData.transform((x, y))
        w, h = 0.55 * size * len(tag) * pt, 1.2 * size * pt
        choice = None
        for dx, dy in OFFSETS:
            x0 = px + dx * pt if dx > 0 else px + dx * pt - w
            y0 = py + dy * pt
            box = (x0, y0, x0 + w, y0 + h)
            inside = frame.x0 <= box[0] and box[2] <= frame.x1 and frame.y0 <= box[1] \
                and box[3] <= frame.y1
            if inside and not any(_overlap(box, b) for b in boxes + blocked):
                choice = (dx, dy, box)
                break
        if choice is None:
            dx, dy = OFFSETS[0]
            x0 = px + dx * pt
            choice = (dx, dy, (x0, py + dy * pt, x0 + w, py + dy * pt + h))
        dx, dy, box = choice
        boxes.append(box)
        far = abs(dx) > 4 or abs(dy) > 11  # a thin leader line back to its point
        ax.annotate(tag, (x, y), fontsize=size, xytext=(dx, dy), textcoords="offset points",
                    ha="left" if dx > 0 else "right", va="bottom",
                    arrowprops=dict(arrowstyle="-", lw=0.4, color="0.5", shrinkA=0,
                                    shrinkB=3) if far else None)


def fig_speed_vs_error(path, out):
    """One panel per ratio: x wall time [s] (log), y relative error [%] with 1-sigma bars;
    the reference is the star at 0, the default profile's own setting the open circle."""
    ds = read(path)
    ratios = sorted(set(float(r) for r in ds["ratio"].values))
    fig, axes = new_figure(max(1, len(ratios)))
    axes = np.atleast_1d(axes)
    if not ratios:
        note(axes[0], "no runs")
        return save(fig, out)
    handles = {}
    for ax, ratio in zip(axes, ratios):
        labels, obstacles = [], []
        sel = ds.where(ds["ratio"] == ratio, drop=True)
        for lever in dict.fromkeys(str(v) for v in sel["lever"].values):
            s = sel.where(sel["lever"] == lever, drop=True)
            role = str(s["role"].values[0])
            mk = LEVER_MARKERS.get(role if role != "lever" else lever, "x")
            face = "none" if role == "default" else None
            ax.errorbar(s["wall_seconds"].values, 100 * s["relative_error"].values,
                        yerr=100 * s["relative_error_sem"].values, fmt=mk, ms=7 if role ==
                        "reference" else 5, mfc=face, capsize=2,
                        label=("reference" if role == "reference" else
                               "default profile" if role == "default" else lever))
            for t_, e_, s_ in zip(s["wall_seconds"].values, s["relative_error"].values,
                                  s["relative_error_sem"].values):
                obstacles.append((float(t_), 100 * float(e_), 100 * float(e_ - s_),
                                  100 * float(e_ + s_)))
            if role == "lever":
                for t, e, v in zip(s["wall_seconds"].values, s["relative_error"].values,
                                   s["value"].values):
                    labels.append((float(t), 100 * float(e), point_label(lever, v)))
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xscale("log")
        _place_labels(ax, labels, obstacles)
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("error of the steady pressure [%]")
        ax.set_title(f"$D_{{root}}/D_{{50}}$ = {ratio:g}", fontsize=9)
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    # one legend for all panels, below them: it covers no data
    fig.legend(list(handles.values()), list(handles.keys()), fontsize=7,
               ncol=min(6, len(handles)), loc="upper center", bbox_to_anchor=(0.5, 0.0),
               frameon=False)
    return save(fig, out)
