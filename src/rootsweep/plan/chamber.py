"""The chamber study as a table of runs: exact `key~value` file names, the sample
section of every packing and the runs of every study (workflow/rules/chamber.smk calls
this; nothing here simulates).

Names: ``results/chamber/packings/ratio~6.8_top~1.5_wroot~5_rref~none_seed~0.h5`` and
``results/chamber/runs/mode~growth_walls~fixed_<the packing's pairs>.h5``; values are written
exactly (``workflow.exact``: the shortest text that reads back as the same float) and read
back with ``workflow.name_values``. ``wroot`` / ``wd50``: the width in D_root or in D50 (the
study's ``unit``); ``top`` (the tip's depth below the top) and ``rref`` (the refinement
radius; ``none``: unrefined) are in the same unit. A packing compacted by radius growth
(``sample.compaction.method = growth``) carries ``_comp~growth`` after its rref
(``rref~1_comp~growth``); the wall protocol (the default) adds nothing.
"""

from ..scenes.sample import tall_chamber
from ..workflow import exact

UNITS = ("root", "d50")
COMPACTIONS = ("walls", "growth")


def rref_token(rref, comp="walls"):
    """The value of a name's rref key: ``none``, the exact R_ref, then ``_comp~growth`` for a
    packing compacted by radius growth."""
    if comp not in COMPACTIONS:
        raise ValueError(f"chamber_study: compaction = {comp!r}, allowed {COMPACTIONS}")
    return ("none" if rref is None else exact(rref)) + ("" if comp == "walls" else f"_comp~{comp}")


def parse_rref(token):
    """(rref or None, compaction) from a name's rref token (rref_token's inverse)."""
    value, _, comp = token.partition("_comp~")
    comp = comp or "walls"
    if comp not in COMPACTIONS:
        raise ValueError(f"rref token {token!r}: compaction {comp!r}, allowed {COMPACTIONS}")
    return (None if value == "none" else float(value)), comp


def top_token(top, bottom=None):
    """The value of a name's top key: the tip's depth below the top, then ``_bot~<margin>``
    for a slab whose bottom margin (soil left below the tip at the end of the travel) is
    not the penetration section's (the vertical test)."""
    return exact(top) + ("" if bottom is None else f"_bot~{exact(bottom)}")


def parse_top(token):
    """(top, bottom margin or None) from a name's top token (top_token's inverse)."""
    value, _, bottom = token.partition("_bot~")
    return float(value), (float(bottom) if bottom else None)


def tag(study, width, rref, seed, comp="walls", bottom=None):
    """The key~value pairs naming one packing of a study."""
    unit = study.get("unit", "root")
    if unit not in UNITS:
        raise ValueError(f"chamber_study: unit = {unit!r}, allowed {UNITS}")
    return (f"ratio~{exact(study['ratio'])}_top~{top_token(study['tip_depth'], bottom)}"
            f"_w{unit}~{exact(width)}_rref~{rref_token(rref, comp)}_seed~{int(seed)}")


def packing_path(study, width, rref, seed, comp="walls", bottom=None):
    return f"results/chamber/packings/{tag(study, width, rref, seed, comp, bottom)}.h5"


def run_path(study, mode, walls, width, rref, seed, comp="walls", bottom=None):
    return (f"results/chamber/runs/mode~{mode}_walls~{walls}_"
            f"{tag(study, width, rref, seed, comp, bottom)}.h5")


def series_rref(study, width):
    """R_ref of the width series at `width`: the study's rref from refine_from on, else None."""
    rf = study.get("refine_from")
    return study["rref"] if rf is not None and width >= rf else None


def series_comp(study, width):
    """The compaction of the width series' packings: the study's ``compaction`` (default
    walls), one protocol at every width."""
    return study.get("compaction", "walls")


def other_comp(comp):
    """The other compaction protocol (the protocol test's)."""
    return "walls" if comp == "growth" else "growth"


def refusal(study, mode, walls, width):
    """The study's reason for not running (mode, walls, width), or None: `refused` entries
    {walls, width, why} (optionally mode), measured cases that cannot finish (e.g. a rigid
    box too narrow for the intruder's volume: its overlaps pass max_overlap)."""
    for r in study.get("refused", []) or []:
        if r["walls"] == walls and float(r["width"]) == float(width) \
                and r.get("mode", mode) == mode:
            return r["why"]
    return None


def study_runs(study, modes, walls):
    """Every run of one study, as dicts (mode, walls, width, rref, seed, role, path): the
    width series (role "series": every mode and boundary, each seed) and the refinement test
    (role "refinement": growth, both boundaries, the unrefined seeds and each R_ref at one
    width, compacted by ``refinement_test.compaction`` (default: the wall servo); its
    ``growth_rref`` entries by radius growth) and the
    seed ensemble (role "ensemble": ``ensemble_cases``, more packings of the series' kind) and the
    protocol test (role "protocol": at each of ``protocol_widths`` the series' runs on
    packings of the other compaction protocol) and the vertical test (role "vertical": at
    each of ``vertical_test.widths`` the series' runs in a slab with ``bottom`` of soil left below
    the tip instead of the penetration section's margin). A run in more than one keeps its
    first role; refused runs (``refusal``) are left out."""
    rows, seen = [], set()

    def add(role, mode, wall, width, rref, seed, comp="walls", bottom=None):
        path = run_path(study, mode, wall, width, rref, seed, comp, bottom)
        if refusal(study, mode, wall, width) is not None:
            return
        if path not in seen:
            seen.add(path)
            rows.append(dict(mode=mode, walls=wall, width=float(width),
                             rref=None if rref is None else float(rref), seed=int(seed),
                             comp=comp, bottom=None if bottom is None else float(bottom),
                             role=role, path=path))

    for w in study["widths"]:
        for seed in study.get("seeds", [0]):
            for m in modes:
                for b in walls:
                    add("series", m, b, w, series_rref(study, w), seed, series_comp(study, w))
    t = study.get("refinement_test")
    if t:
        base = t.get("compaction", "walls")
        for b in walls:
            for k in t["seeds"]:
                add("refinement", "growth", b, t["width"], None, k, base)
            for r in t["rref"]:
                add("refinement", "growth", b, t["width"], r, 0, base)
            for r in t.get("growth_rref", []) or []:
                add("refinement", "growth", b, t["width"], r, 0, "growth")
    for w in study.get("protocol_widths", []) or []:
        for m in modes:
            for b in walls:
                add("protocol", m, b, w, series_rref(study, w), 0,
                    other_comp(series_comp(study, w)))
    for w, seed, m, b in ensemble_cases(study, modes, walls):
        add("ensemble", m, b, w, series_rref(study, w), seed, series_comp(study, w))
    for w, bottom, vmodes, vwalls in vertical_cases(study, modes, walls):
        for m in vmodes:
            for b in vwalls:
                add("vertical", m, b, w, series_rref(study, w), 0, series_comp(study, w),
                    bottom)
    return rows


def ensemble_cases(study, modes, walls):
    """The seed ensemble's runs as (width, seed, mode, walls): ``ensemble`` {seeds, widths
    (default the series'), modes, walls (default the study's)}: more packings of the width
    series' kind (its R_ref and compaction) at each width, so that each width's mean
    carries the packing-to-packing spread (analysis.chamber.ensemble_test)."""
    e = study.get("ensemble") or {}
    if not e:
        return []
    bad = [w for w in e.get("widths", study["widths"]) if float(w) not in
           {float(x) for x in study["widths"]}]
    if bad:
        raise ValueError(f"chamber_study: ensemble.widths {bad} are not in the study's widths "
                         f"{study['widths']} (the ensemble adds packings to the width series)")
    return [(float(w), int(k), m, b) for w in e.get("widths", study["widths"])
            for k in e["seeds"] for m in e.get("modes", modes) for b in e.get("walls", walls)]


def vertical_cases(study, modes, walls):
    """The vertical test's slabs as (width, bottom margin, modes, walls): ``vertical_test``
    is one entry or a list of entries {widths, bottom (one margin or a list), modes, walls},
    each width with each margin (the modes and walls default to the study's)."""
    v = study.get("vertical_test") or []
    out = []
    for e in [v] if isinstance(v, dict) else v:
        bottoms = e["bottom"] if isinstance(e["bottom"], (list, tuple)) else [e["bottom"]]
        for w in e["widths"]:
            for bottom in bottoms:
                case = (float(w), float(bottom), list(e.get("modes", modes)),
                        list(e.get("walls", walls)))
                if case not in out:
                    out.append(case)
    return out


def study_sample(sample, max_travel, refinement, ratio, unit, top, width, rref, seed,
                 comp="walls", bottom=None):
    """The sample section of one packing: D_chamber = width, the slab's height (the tip
    `top` below the top, the travel and its margin below: scenes/sample.tall_chamber),
    the packing seed, the refinement (R_ref = rref in the unit) when rref is not None and
    the compaction method (`comp`: walls or growth, sample.compaction.method) and, with
    `bottom`, that much soil left below the tip at the end of the travel (max_travel's
    bottom margin in the unit).
    Every length argument is in the unit (D_root or D50); sample["D50"] in m."""
    if unit not in UNITS:
        raise ValueError(f"chamber_study: unit = {unit!r}, allowed {UNITS}")
    d50 = float(sample.get("D50", 0.001))
    ratio = float(ratio)
    scale = ratio * d50 if unit == "root" else d50
    w = float(width) * scale
    if bottom is not None:
        max_travel = dict(max_travel or {}, **{f"bottom_margin_{unit}": float(bottom)})
    height, tip = tall_chamber(w, ratio * d50, d50, max_travel, tip_depth=float(top) * scale)
    smp = dict(sample, D_chamber=w, H_chamber=height, seed=int(seed),
               intruder={"ratio": ratio, "tip_height": tip})
    if comp not in COMPACTIONS:
        raise ValueError(f"chamber_study: compaction = {comp!r}, allowed {COMPACTIONS}")
    if comp != "walls":
        smp["compaction"] = dict(sample.get("compaction") or {}, method=comp)
    if rref is not None:
        # R_ref = max(per_root D_root, per_d50 D50, D_root / 2 + 2 D50): the study's rref
        # sets the term of its unit, the other one is off
        ref = dict(refinement, per_root=0.0, per_d50=0.0)
        ref["per_root" if unit == "root" else "per_d50"] = float(rref)
        smp["refinement"] = ref
    return smp
