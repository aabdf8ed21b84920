"""The paper's soil sample: a loose cloud in a chamber, compacted isotropically.

The chamber is D_chamber wide (x, y) and H_chamber tall (z; the paper's cube when not
given); an intruder's tip sits on the axis at tip_height above the bottom wall (the paper's
centre when not given), so a long penetration can have room below the tip.

Protocol (as Yade users reach a target porosity, e.g. Yade's triaxial tutorial):
1. servo all six walls to the confining pressure with the contact friction
   ``compaction.friction_start_deg`` until the walls are at the target stress;
2. while the porosity is above the target, multiply tan(phi) by ``compaction.friction_factor``
   and keep compacting (grains slide more easily, the walls follow);
3. restore the Table I friction and re-equilibrate: every wall within ``stress_tol`` of the
   pressure and the unbalanced-force ratio below ``unbalanced_tol``.
If the friction has fallen to zero and the porosity is still above target + tolerance, the
target cannot be reached with this PSD and chamber: stop with an error saying what was reached.

With ``compaction.method = growth`` a stage 0 comes first (``growth_cloud``,
``Compaction._grow``): the cloud is shrunk into a box of the chamber's shape that holds the
full-size grains at porosity + ``growth_slack``, and every radius grows by one factor with the
walls fixed (as Yade's growParticles); steps 1-3 follow from there. The stress then builds in
every part of a graded (refined) packing at once, where walls closing in let its coarse outer
shells jam first and arch over the fine core.
"""

import dataclasses
import math
import time

import numpy as np

from ..dem import diagnostics as dg
from ..dem.intruder import I_AX, I_AY, intruder_gap, make_intruder
from ..dem.cell_list import touching_in_list, touching_per_grain
from ..dem.system import ConfigError, ContactLaw, InstabilityError, System, Walls
from .cloud import lattice_box_cloud, psd_radii
from .compaction import is_equilibrated
from .refinement import refined_counts, refined_cloud, shell_layout
from ..sector import sector_fraction as fraction


def law_from(cfg_contact, phi_c_deg=None):
    c = dict(cfg_contact)
    if phi_c_deg is not None:
        c["phi_c_deg"] = phi_c_deg
    return ContactLaw(**c)


def sector_fraction(smp):
    """Fraction of the chamber (and of the intruder) simulated: 1 (full) or 1/4 (quarter).

    A quarter is the axisymmetric chamber cut by the two planes through the intruder axis
    (x = 0, y = 0), each a rigid frictionless wall that holds its normal displacement at zero
    and carries no shear: the mean field's symmetry conditions (DEM calibration chambers cut
    the same way, e.g. the 30-degree segment with particle refinement of Falagush, McDowell,
    Yu & de Bono 2015, Granular Matter 17(4); a 90-degree one here, whose planes are the
    box's own walls). A grain against the
    plane meets a flat wall, not its mirror image: the packing layers against it over a few
    D50, so the quarter's error is measured, not assumed (README, "The converged profile")."""
    sector = smp.get("sector", "full")
    f = fraction(sector)
    if f < 1.0 and not smp.get("intruder"):
        raise ConfigError("sample.sector = 'quarter' needs sample.intruder: the sector is cut "
                          "about the intruder's axis")
    return f


def box_width(smp):
    """Width (x and y) of the simulated box [m]: D_chamber, or D_chamber / 2 for a quarter."""
    return smp["D_chamber"] * (0.5 if sector_fraction(smp) < 1.0 else 1.0)


def servo_walls(smp):
    """The walls a servo may move: all six, or all but the quarter's symmetry planes
    (x_min, y_min: walls 0 and 2)."""
    return (1, 3, 4, 5) if sector_fraction(smp) < 1.0 else tuple(range(6))


def axis_xy(smp, width):
    """(x, y) of the intruder axis in a box [0, width]^2: the centre, or the quarter's
    corner (0, 0)."""
    return (0.0, 0.0) if sector_fraction(smp) < 1.0 else (0.5 * width, 0.5 * width)


def chamber_height(smp):
    """Height of the chamber [m]: sample.H_chamber, or D_chamber (a cube)."""
    return float(smp.get("H_chamber") or smp["D_chamber"])


def tip_height(smp):
    """Height of the intruder tip above the bottom wall [m] (default: half the height)."""
    h = chamber_height(smp)
    it = smp.get("intruder") or {}
    z = it.get("tip_height")
    z = 0.5 * h if z is None else float(z)
    if not (0.0 < z < h):
        raise ConfigError(f"sample.intruder.tip_height = {z:.4g} m must lie inside the "
                          f"chamber, in (0, {h:.4g}) m (sample.H_chamber)")
    return z


#: the compacted box comes out up to ~10 % shorter below the tip than its nominal size (the
#: cloud's lattice and the porosity reached): the room below the tip is built with slack
BELOW_SLACK = 1.25


def tall_chamber(width, d_root, d50, max_travel, tip_depth=None):
    """(H_chamber, tip_height) [m] of a chamber `width` wide for a penetration section's
    max_travel (a mapping, or None): the tip D_chamber / 2 below the top (the paper's centre
    as seen from the top), and below it BELOW_SLACK x (travel + bottom margin), at least
    D_chamber / 2. With max_travel None: the paper's cube, tip at the centre.

    tip_depth [m] (the chamber study's slab): the tip that far below the top and exactly
    BELOW_SLACK x (travel + bottom margin) above the bottom, whatever the width, so that a
    series of widths changes the lateral boundary only."""
    if tip_depth is not None:
        if not max_travel:
            raise ConfigError("tall_chamber: a tip_depth needs penetration.max_travel "
                              "(the room below the tip)")
        if not tip_depth > 0.0:
            raise ConfigError(f"tall_chamber: tip_depth = {tip_depth!r} m must be > 0")
    if not max_travel:
        return width, 0.5 * width
    mt = dict({"per_root": 3.0, "per_d50": 30.0, "ratio_split": 1.0,
               "bottom_margin_root": 1.0, "bottom_margin_d50": 5.0}, **max_travel)
    if d_root >= mt["ratio_split"] * d50:
        below = (mt["per_root"] + mt["bottom_margin_root"]) * d_root
    else:
        below = (mt["per_d50"] + mt["bottom_margin_d50"]) * d50
    if tip_depth is not None:
        below = BELOW_SLACK * below
        return float(tip_depth) + below, below
    below = max(0.5 * width, BELOW_SLACK * below)
    return 0.5 * width + below, below


def intruder_volume(smp):
    """Volume of the intruder inside the simulated box (tip at tip_height, shaft to the
    top; a quarter of it in a quarter)."""
    it = smp.get("intruder")
    if not it:
        return 0.0
    r = 0.5 * it["ratio"] * smp["D50"]
    h = r / math.tan(math.radians(it["half_angle_deg"]))
    length = chamber_height(smp) - tip_height(smp)
    f = sector_fraction(smp)
    if h >= length:
        return f * math.pi * (length * math.tan(math.radians(it["half_angle_deg"]))) ** 2 * \
            length / 3
    return f * math.pi * r * r * (h / 3.0 + (length - h))


def grain_count(smp):
    """Number of grains that fill the simulated box (less the intruder) at the target
    porosity."""
    if smp.get("refinement"):
        return int(refined_counts(smp, intruder_volume(smp))[2].sum())
    rng = np.random.default_rng(smp["seed"])
    probe = psd_radii(200_000, smp["psd"], smp["D50"], rng)
    v_mean = float(np.mean(4.0 / 3.0 * math.pi * probe ** 3))
    v_free = box_width(smp) ** 2 * chamber_height(smp) - intruder_volume(smp)
    return max(2, int(round((1.0 - smp["porosity"]) * v_free / v_mean)))


def intruder_params(smp, centre):
    """Intruder vector for the sample's intruder, tip at `centre`, at rest."""
    it = smp["intruder"]
    return make_intruder(centre[:2], centre[2], it["ratio"] * smp["D50"],
                         it["half_angle_deg"], centre[2] + 1e3 * chamber_height(smp))


def loose_cloud(smp):
    """A non-overlapping cloud filling a box larger than the chamber (same aspect); with an
    intruder, the grains that would overlap it are left out (its axis runs through the
    centre of the box, or along its x_min, y_min edge for a quarter; its tip at tip_height
    above the bottom of the compacted box).

    Returns (positions, radii, box sides (3,), intruder vector or None)."""
    rng = np.random.default_rng(smp["seed"])
    aspect = chamber_height(smp) / box_width(smp)
    if smp.get("refinement"):
        # graded grains, coarser away from the axis (refinement.py)
        pos, rad, _, side, height = refined_cloud(smp, intruder_volume(smp), rng)
    else:
        rad = psd_radii(grain_count(smp), smp["psd"], smp["D50"], rng)
        pos, side, height = lattice_box_cloud(rad, rng, aspect)
    sides = np.array([side, side, height])
    intr = None
    if smp.get("intruder"):
        # the walls close in by about the same distance from each side (their speed is
        # capped), so the tip keeps its distance to the bottom wall plus that excess
        z = 0.5 * (height - chamber_height(smp)) + tip_height(smp)
        intr = intruder_params(smp, np.array([*axis_xy(smp, side), z]))
        free = np.array([intruder_gap(p[0], p[1], p[2], r, intr)[0] > 0.0
                         for p, r in zip(pos, rad)])
        pos, rad = pos[free], rad[free]
    return pos, rad, sides, intr


def by_low_friction_growth(smp):
    """Whether a refined packing grows at a low friction into a box near the target porosity
    (compaction.low_friction_growth_from_ratio: D_root/D50 at or above it)."""
    c = smp["compaction"]
    start = c.get("low_friction_growth_from_ratio")
    it = smp.get("intruder") or {}
    return c.get("method", "walls") == "growth" and bool(smp.get("refinement")) and \
        start is not None and float(it.get("ratio", 0.0)) >= float(start)


def start_friction(smp):
    """The contact friction [deg] of the growth and the first compaction: compaction.
    friction_start_deg, or low_friction_growth_deg for a low-friction growth. Measured on the
    15 quarter (6.6 D50 shells): grown at 19 deg its shells shielded a loose core (0.42-0.44
    near the axis, a third to a half of its grains rattlers, with 3 or 9 chunks a round);
    grown at 3.31 deg (the friction the 3 D50 packings reach the porosity at) into a box at
    porosity + 0.005 the soil near the axis is the 6.8 packings' (0.387-0.409, coordination
    4.6-4.9, rattlers 9-11 %), its core at 101.7 kPa (README, "Ratio 15")."""
    c = smp["compaction"]
    return float(c["low_friction_growth_deg"] if by_low_friction_growth(smp)
                 else c["friction_start_deg"])


def growth_slack(smp):
    """The growth box's porosity above the target: compaction.growth_slack, or
    low_friction_growth_slack for a low-friction growth."""
    c = smp["compaction"]
    return float(c["low_friction_growth_slack"] if by_low_friction_growth(smp)
                 else c["growth_slack"])


def growth_cloud(smp):
    """The loose cloud of ``loose_cloud`` shrunk into the chamber for a compaction by radius
    growth: positions scaled along each axis onto a box of the chamber's shape whose volume
    holds the grains at full size at porosity + compaction.growth_slack (a little looser
    than the target, so that the growth at the starting friction ends near jamming, not
    above the pressure), the radii by the smaller of the axis factors (scaling keeps the
    grains apart). The grains that would overlap the intruder at full size are left out.

    Returns (positions, full radii, starting scale, box sides (3,), intruder or None)."""
    pos, rad, sides, intr = loose_cloud(smp)
    solid = float(np.sum(4.0 / 3.0 * math.pi * rad ** 3))
    h, w = chamber_height(smp), box_width(smp)
    v_box = solid / (1.0 - smp["porosity"] - growth_slack(smp))
    if smp.get("intruder"):
        v_box += intruder_volume(smp)
    k = (v_box / (w * w * h)) ** (1.0 / 3.0)  # the chamber's shape, this volume
    new_sides = np.array([k * w, k * w, k * h])
    f = new_sides / sides
    scale0 = float(f.min())
    if scale0 >= 1.0:
        raise ConfigError(f"sample.compaction.method = 'growth': the loose cloud is already "
                          f"denser than the growth box (scale {scale0:.3f} >= 1); lower "
                          f"sample.compaction.growth_slack = {growth_slack(smp)} (allowed "
                          f"(0, 0.2])")
    pos = pos * f
    if intr is not None:
        z = 0.5 * (new_sides[2] - h) + tip_height(smp)
        intr = intruder_params(smp, np.array([*axis_xy(smp, new_sides[0]), z]))
        free = np.array([intruder_gap(p[0], p[1], p[2], r, intr)[0] > 0.0
                         for p, r in zip(pos, rad)])
        pos, rad = pos[free], rad[free]
    return pos, rad, scale0, new_sides, intr


def by_shells(smp):
    """Whether a growth compaction watches each refinement shell's coordination
    (compaction.growth_shells_from_ratio) rather than the mean of all grains."""
    start = smp["compaction"].get("growth_shells_from_ratio")
    it = smp.get("intruder") or {}
    return bool(smp.get("refinement")) and start is not None and \
        float(it.get("ratio", 0.0)) >= float(start)


def growth_coordination(s, smp):
    """The coordination that sets the growth rate: the mean over all grains (2 x touching
    pairs / N), or with by_shells the largest mean over the refinement shells, a grain's
    shell read from its distance to the intruder axis (the shell edges scaled by the growth
    box's width over the chamber's: the walls stay fixed while the radii grow)."""
    if not by_shells(smp):
        return 2.0 * touching_in_list(s.pos, s.rad, s.row, s.pj) / s.n
    edges = shell_layout(smp)[0] * (float(s.walls.pos[1] - s.walls.pos[0]) / box_width(smp))
    rho = np.hypot(s.pos[:, 0] - s.intr[I_AX], s.pos[:, 1] - s.intr[I_AY])
    shell = np.clip(np.searchsorted(edges, rho, side="right") - 1, 0, len(edges) - 2)
    counts = touching_per_grain(s.pos, s.rad, s.row, s.pj)
    n = np.bincount(shell, minlength=len(edges) - 1)
    z = np.bincount(shell, weights=counts, minlength=len(edges) - 1)
    return float(np.max(z[n > 0] / n[n > 0]))


def growth_blow_up_hint(smp, scale, z):
    """What a blow-up during the radius growth points to (the step is the full-size grains'
    at the current radii, so the time step is rarely the cause): the growth outpacing the
    contacts, with the rate it ran at and the key that slows it. Measured: a 40 D_root
    refined packing at 6.8 (6 D50 far field) blew up at step 3,825 at the loose rate, its mean
    coordination below 1; with the per-shell watch it grew through (and at 15, 3,756 steps)."""
    c = smp["compaction"]
    loose = z < 1.0
    rate_key = "growth_rate_loose" if loose else "growth_rate"
    hint = (f"But during the radius growth (scale {scale:.4f}, watched coordination {z:.2f}, "
            f"at compaction.{rate_key} = {c[rate_key]:g}) the time step is rarely the cause: "
            f"the grains grew faster than their contacts relax. Lower compaction.{rate_key}")
    it = smp.get("intruder") or {}
    if loose and smp.get("refinement") and it.get("ratio") and not by_shells(smp):
        hint += (f", or set compaction.growth_shells_from_ratio <= {float(it.get('ratio', 0)):g}"
                 f" (the growth then slows once any refinement shell touches, not the mean "
                 f"of all grains: coarse shells jam while the fine core keeps the mean below "
                 f"1)")
    return hint + "."


def round_chunks(smp):
    """Chunks held at each friction before it is lowered: compaction.long_round_chunks for a
    refined packing with D_root/D50 at or above compaction.long_rounds_from_ratio, else
    compaction.round_chunks (3, every packing committed before them). Measured on the 10
    quarter (4.4 D50 shells): 3 chunks a round reached the porosity at 0.07 deg with the core
    at 34.2 kPa (refused), 9 at 3.31 deg with the core at 100.1 kPa and the soil of the 6.8
    packings (README, "Ratio 15")."""
    c = smp["compaction"]
    start = c.get("long_rounds_from_ratio")
    it = smp.get("intruder") or {}
    if smp.get("refinement") and start is not None and \
            float(it.get("ratio", 0.0)) >= float(start):
        return int(c["long_round_chunks"])
    return int(c["round_chunks"])


def judges_box(smp):
    """Whether the friction rounds judge the whole box's porosity: compaction.porosity_at =
    box, or a packing without an intruder (a triaxial cell: no tip, its box is its soil)."""
    return smp["compaction"].get("porosity_at", "box") == "box" or not smp.get("intruder")


def judged_porosity(s, smp):
    """The porosity the friction rounds judge against sample.porosity: the whole box's
    (compaction.porosity_at = box), or that of the soil ahead of the intruder's tip (tip:
    dem.diagnostics.tip_porosity within compaction.tip_porosity_radius_per_root D_root of
    its axis). Measured at 6.8 (docs/reproduction/widths/README.md): box-judged packings
    leave 0.375-0.397 ahead of the tip for a box at 0.400-0.408, and the tip pressure moves
    by about 1 % per 0.001 of it."""
    if judges_box(smp):
        return dg.porosity(s)
    c = smp["compaction"]
    return dg.tip_porosity(s.pos, s.rad, s.walls.pos, s.intr,
                           radius_root=c["tip_porosity_radius_per_root"])[0]


def judged_where(smp):
    """Words for judged_porosity's region (error messages)."""
    c = smp["compaction"]
    if judges_box(smp):
        return "the whole box"
    return (f"the soil within {c['tip_porosity_radius_per_root']:g} D_root of the axis "
            f"ahead of the tip, compaction.porosity_at = tip")


def by_core_servo(smp):
    """Whether a compaction ends with the core servo (compaction.core_servo_from_ratio): a
    refined packing with D_root/D50 at or above it."""
    start = smp["compaction"].get("core_servo_from_ratio")
    it = smp.get("intruder") or {}
    return bool(smp.get("refinement")) and start is not None and \
        float(it.get("ratio", 0.0)) >= float(start)


def core_grains(system, smp):
    """Mask (system order) of the grains within R_ref of the intruder axis: the true-size
    core the core servo grows."""
    from .refinement import refinement_radius
    it = smp.get("intruder") or {}
    r_ref = refinement_radius(smp["refinement"], it.get("ratio", 0.0) * smp["D50"],
                              smp["D50"])
    rho = np.hypot(system.pos[:, 0] - system.intr[I_AX], system.pos[:, 1] - system.intr[I_AY])
    return rho <= r_ref


class Compaction:
    """Runs the protocol; ``progress(system, stage, wall_stress, unbalanced)`` is called
    every chunk.

    The protocol is a state machine advanced one chunk (or one growth increment) at a time
    (``_advance``), so that a long compaction can write checkpoints between chunks
    (``run(checkpoint=...)``: scenes/checkpoint.py) and a killed one resumes from its last
    checkpoint to the same packing, bit for bit."""

    def __init__(self, smp, progress=None):
        self.smp = smp
        self.progress = progress
        self.stages = []

    def _chunk(self, s, stage):
        s.run(self.smp["compaction"]["chunk"])
        ok, sig, ub = is_equilibrated(s, self.smp["pressure"], self.smp["stress_tol"],
                                      self.smp["unbalanced_tol"], servo_walls(self.smp))
        if self.progress is not None:
            self.progress(s, stage, sig, ub)
        if s.steps > self.smp["compaction"]["max_steps"]:
            raise InstabilityError(
                f"compaction stage '{stage}' did not finish within compaction.max_steps = "
                f"{self.smp['compaction']['max_steps']} steps: wall stresses "
                f"{np.round(sig / 1e3, 2)} kPa, unbalanced force {ub:.3g}, porosity "
                f"{dg.porosity(s):.4f}. Raise compaction.max_steps.")
        return ok, sig, ub

    def _grow_step(self, s, st):
        """One radius increment of stage 0 (compaction.method = 'growth'): every radius
        grown by one factor in the fixed box. The growth per step is
        compaction.growth_rate_loose while the grains touch less than once each on average,
        then compaction.growth_rate (slow enough to stay quasi-static near jamming). The
        walls stay fixed: a wall servo would answer the growth's brief force peaks on the
        outer grains by retreating (measured: the box loosened from porosity 0.44 to 0.52
        while the grains grew). The stress builds up in every shell at once, where walls
        closing in on a graded cloud let the coarse shells arch over the core."""
        c = self.smp["compaction"]
        every = int(c["growth_every"])
        z = growth_coordination(s, self.smp)
        rate = c["growth_rate_loose"] if z < 1.0 else c["growth_rate"]
        st["scale"] = scale = min(1.0, st["scale"] * (1.0 + rate * every))
        s.set_radii(self.full * scale)
        try:
            s.run(every)
        except InstabilityError as e:
            if not getattr(e, "blow_up", False):  # a time-step or chain error: not the growth's
                raise
            raise InstabilityError(f"{e} {growth_blow_up_hint(self.smp, scale, z)}") from e
        if (s.steps - st["steps0"]) % c["chunk"] < every:
            ok, sig, ub = is_equilibrated(s, self.smp["pressure"], self.smp["stress_tol"],
                                          self.smp["unbalanced_tol"], servo_walls(self.smp))
            if self.progress is not None:
                self.progress(s, f"radius growth to {scale:.4f}", sig, ub)
        if s.steps > c["max_steps"]:
            raise InstabilityError(
                f"compaction by radius growth did not reach full size within "
                f"compaction.max_steps = {c['max_steps']} steps (scale {scale:.4f}). "
                f"Raise compaction.max_steps or compaction.growth_rate.")
        if scale >= 1.0:
            s.set_time_step(s.time_step, s.safety)  # the step of the full-size grains
            self.stages.append(("radius growth", start_friction(self.smp), s.steps,
                                dg.porosity(s)))
            self._start_servo(s)
            st["stage"] = "compact"

    def _core_servo(self, s, st):
        """One chunk of the core servo (compaction.core_servo_from_ratio): the radii of the
        grains within R_ref of the axis grow (or shrink) by one common factor, the walls held
        at the pressure, until the core's mean stress is within 3 x stress_tol of the
        pressure and the packing is in equilibrium. A local stress-controlled radius
        expansion (the core's grains change by a fraction of a percent, recorded as
        core_scale): growth compaction leaves a refined core shielded by its coarse shells
        (measured at D_root/D50 = 15: 68.9 kPa of 100 in the full chamber, 28 kPa in the
        quarter).

        The step is the stress deficit over the core's stiffness d sigma / d ln(scale), at
        most core_servo_step per chunk, halved at each change of the deficit's sign: the
        stiffness is first the contact modulus (Kn = Ec R: a relative overlap of sigma / Ec
        carries sigma, a jammed core's), then the chord measured since the servo started
        when that is softer (a loose core: its grains close gaps before they press; measured
        in the 15 quarter from a checkpoint: 28 kPa after 0.33 %, a chord of about 3.6 MPa,
        over a hundred times softer than Ec: the first law's 1.5e-4 a chunk would have needed
        over 110 chunks for the 2 % it took). The halving is what converges: the stress read one chunk after a
        step overshoots the relaxed one (103.6 kPa right after a step, 87 kPa at the same
        scale two chunks on), so that no secant through past readings can be trusted near
        the target, while a shrinking step bounds the walk about it.
        """
        smp, c = self.smp, self.smp["compaction"]
        p = smp["pressure"]
        ok, sig, ub = self._chunk(s, f"core servo, core radii x {st['core_scale']:.6f}")
        sigma = float(refined_core(s, smp)[1])
        scale = st["core_scale"]
        st["core_stress"] = sigma
        if ok and abs(sigma - p) <= 3.0 * smp["stress_tol"] * p:
            self.stages.append(("core servo", smp["contact"]["phi_c_deg"], s.steps,
                                dg.porosity(s)))
            st["stage"] = "done"
            return
        st.setdefault("core_start", [scale, sigma])
        sign = 1 if sigma < p else -1
        if abs(sigma - p) > 3.0 * smp["stress_tol"] * p:
            if st.get("core_sign", sign) != sign:
                st["core_flips"] = st.get("core_flips", 0) + 1
            st["core_sign"] = sign
        stiff = s.law.Ec
        if scale != st["core_start"][0]:
            chord = (sigma - st["core_start"][1]) / math.log(scale / st["core_start"][0])
            if chord > 0.0:
                stiff = min(stiff, chord)
        cap = c["core_servo_step"] / 2.0 ** st.get("core_flips", 0)
        step = min(cap, max(-cap, (p - sigma) / stiff))
        new = scale * (1.0 + step)
        if abs(new - 1.0) > c["core_servo_max"]:
            raise ConfigError(
                f"sample.compaction.core_servo_from_ratio: the refined core carries "
                f"{sigma / 1e3:.3g} kPa of the {p / 1e3:g} kPa pressure and would need its "
                f"radii scaled by {new:.4f}, beyond compaction.core_servo_max = "
                f"{c['core_servo_max']}: the coarse shells hold it. Use fewer or finer shells "
                f"(refinement.factor, max_scale) or raise core_servo_max (allowed (0, 0.05]).")
        rad = s.by_id("rad")
        core = np.empty(s.n, dtype=bool)
        core[s.ids] = core_grains(s, smp)
        rad[core] *= 1.0 + step
        s.set_radii(rad)
        st["core_scale"] = new

    def _start_servo(self, s):
        s.walls.servo(self.smp["pressure"], servo_walls(self.smp))
        s.servo_max_step = min(s.servo_max_step,
                               self.smp["compaction"]["max_wall_speed"] * s.dt)

    def _advance(self, s, st):
        """One chunk of the protocol from state st (a JSON-able mapping: stage, phi, tan_phi,
        the chunk count of the stage's round, the growth scale)."""
        smp = self.smp
        p = smp["pressure"]
        target = smp["porosity"]
        stage = st["stage"]
        if stage == "grow":
            self._grow_step(s, st)
        elif stage == "compact":
            # 1. compaction at the starting friction, to the target stress
            ok, sig, ub = self._chunk(s, f"compaction at {st['phi']:.2f} deg")
            held = sig[list(servo_walls(smp))]  # a quarter's planes are not held
            if np.all(np.abs(held - p) <= smp["stress_tol"] * p) and \
                    ub < 10 * smp["unbalanced_tol"]:
                self.stages.append(("compaction", st["phi"], s.steps, dg.porosity(s)))
                judged = judged_porosity(s, smp)
                if judged < target - smp["porosity_tol"]:
                    key = "low_friction_growth_deg" if by_low_friction_growth(smp) \
                        else "friction_start_deg"
                    raise ConfigError(
                        f"sample.porosity = {target}: compaction at the starting friction "
                        f"({st['phi']} deg) already gives porosity {judged:.4f} "
                        f"({judged_where(smp)}), below the target. Raise "
                        f"sample.compaction.{key} "
                        f"(allowed [0, 90)).")
                st["tan_phi"] = math.tan(math.radians(st["phi"]))
                st["stage"], st["k"] = "lower", 0
        elif stage == "lower":
            # 2. lower the friction while the porosity is above target: round_chunks(smp)
            # chunks a round
            if st["k"] == 0:
                if not judged_porosity(s, smp) > target:
                    st["stage"] = "frictionless" if st["tan_phi"] == 0.0 else "check"
                    return
                tan_phi = st["tan_phi"]
                if tan_phi < 1e-3:
                    if tan_phi == 0.0:
                        st["stage"] = "frictionless"
                        return
                    tan_phi = 0.0
                else:
                    tan_phi *= smp["compaction"]["friction_factor"]
                st["tan_phi"] = tan_phi
                st["phi"] = math.degrees(math.atan(tan_phi))
                s.law = dataclasses.replace(s.law, phi_c_deg=st["phi"])
            self._chunk(s, f"friction lowered to {st['phi']:.2f} deg")
            st["k"] += 1
            if not judges_box(smp) and not judged_porosity(s, smp) > target:
                # judged at the tip: stop at the first chunk that reaches the target, not at
                # the round's end (measured at 6.8, seed 0: the soil within 1 D_root of the
                # tip went from above 0.41 to 0.398 within one round of 3,000 steps at
                # 0.094 deg, the box from 0.414 to 0.407)
                self.stages.append(("lower friction", st["phi"], s.steps, dg.porosity(s)))
                st["stage"], st["k"] = "check", 0
                return
            if st["k"] >= round_chunks(smp):
                self.stages.append(("lower friction", st["phi"], s.steps, dg.porosity(s)))
                st["k"] = 0
        elif stage == "frictionless":
            # frictionless: let it settle before judging the porosity, until the target is
            # reached or the walls hold the stress with a small unbalanced force (the strict
            # criterion is for the final state: a frictionless packing creeps on and rarely
            # meets it, 800,000 steps at 1,000 grains around a large intruder; the servo walls
            # swing by +/- 2 % about the target in this stage)
            if not judged_porosity(s, smp) > target:
                st["stage"] = "check"
                return
            ok, sig, ub = self._chunk(s, "frictionless")
            held = sig[list(servo_walls(smp))]
            if np.all(np.abs(held - p) <= 3 * smp["stress_tol"] * p) and \
                    ub < 10 * smp["unbalanced_tol"]:
                st["stage"] = "check"
        elif stage == "check":
            reached = judged_porosity(s, smp)
            if reached > target + smp["porosity_tol"]:
                raise ConfigError(
                    f"sample.porosity = {target} cannot be reached with this PSD and chamber: "
                    f"frictionless compaction to {p / 1e3:g} kPa gives porosity {reached:.4f} "
                    f"({judged_where(smp)}). "
                    f"Raise sample.porosity (allowed range (0.26, 0.6)), widen the PSD or "
                    f"enlarge sample.D_chamber (walls loosen the packing near them).")
            # 3. restore the contact friction and re-equilibrate
            s.law = law_from(smp["contact"])
            st["stage"] = "restore"
        elif stage == "restore":
            if self._chunk(s, "friction restored")[0]:
                self.stages.append(("equilibrium", smp["contact"]["phi_c_deg"], s.steps,
                                    dg.porosity(s)))
                st["stage"] = "core" if by_core_servo(smp) else "done"
                st["core_scale"] = 1.0
        elif stage == "core":
            self._core_servo(s, st)
        else:  # pragma: no cover
            raise ValueError(f"compaction: unknown stage {stage!r}")

    def _start(self):
        """The system and the protocol's state at the start."""
        smp = self.smp
        growth = smp["compaction"].get("method", "walls") == "growth"
        if growth:
            pos, full, scale, sides, intr = growth_cloud(smp)
            rad = full * scale
        else:
            pos, rad, sides, intr = loose_cloud(smp)
            full, scale = None, 1.0
        phi = start_friction(smp)
        s = System(pos, rad, density=smp["density"], law=law_from(smp["contact"], phi),
                   walls=Walls.box(0.0, sides), damping=smp["damping"], safety=smp["safety"],
                   intruder=intr, time_step=smp["time_step"])
        st = dict(stage="grow" if growth else "compact", phi=phi, tan_phi=None, k=0,
                  scale=scale, steps0=s.steps)
        if not growth:
            self._start_servo(s)
        # the drawn radii by particle id (the growth's end point)
        self.full = None if full is None else np.ascontiguousarray(full)
        return s, st

    def run(self, checkpoint=None, every=0, key=""):
        """The compacted System. checkpoint: a path written between chunks once `every`
        steps have passed since the last one (0: never), with the settings' key; an existing
        checkpoint of the same key is resumed (``self.resumed``), one of other settings
        ignored and replaced."""
        from . import checkpoint as ck
        t0 = time.perf_counter()
        elapsed = 0.0
        self.resumed = False
        got = ck.load_compaction(checkpoint, key, self.smp) if checkpoint else None
        if got is None:
            s, st = self._start()
        else:
            s, st, self.stages, self.full, elapsed = got
            self.resumed = True
        last = s.steps
        while st["stage"] != "done":
            if checkpoint and every and s.steps - last >= every:
                ck.save_compaction(checkpoint, key, s, st, self.stages, self.full,
                                   elapsed + time.perf_counter() - t0)
                last = s.steps
            self._advance(s, st)
        self.core_scale = float(st.get("core_scale", 1.0))
        if self.smp.get("refinement"):
            check_refined_core(s, self.smp)
        self.wall_seconds = elapsed + time.perf_counter() - t0
        return s


def refined_core(system, smp):
    """(mask, mean stress [Pa]) of the refined core: grains between 1.5 D50 off the
    intruder's surface (or the axis without one) and R_ref (refinement.refinement_radius)."""
    from ..dem.intruder import I_AX, I_AY
    from .refinement import refinement_radius
    d50 = smp["D50"]
    it = smp.get("intruder") or {}
    d_root = it.get("ratio", 0.0) * d50
    r_ref = refinement_radius(smp["refinement"], d_root, d50)
    if it:
        ax, ay = system.intr[I_AX], system.intr[I_AY]
    else:
        ax = 0.5 * (system.walls.pos[0] + system.walls.pos[1])
        ay = 0.5 * (system.walls.pos[2] + system.walls.pos[3])
    rho = np.hypot(system.pos[:, 0] - ax, system.pos[:, 1] - ay)
    inner = 0.5 * d_root + 1.5 * d50 if it else 0.0
    mask = (rho >= inner) & (rho <= r_ref)
    planes = tuple(w for w in range(6) if w not in servo_walls(smp))  # a quarter's (0, 2)
    return mask, dg.region_mean_stress(system, mask, dg.porosity(system), planes)


def check_refined_core(system, smp):
    """Refuse a refined packing whose core does not carry the pressure (its coarse shells
    arching over it): ConfigError naming the stress reached and what to change."""
    mask, sigma = refined_core(system, smp)
    p = smp["pressure"]
    need = smp["refinement"].get("core_stress_min", 0.75)
    if not (sigma >= need * p):
        raise ConfigError(
            f"sample.refinement: the refined core ({int(mask.sum())} grains within R_ref) "
            f"carries a mean stress of {sigma / 1e3:.3g} kPa, below "
            f"refinement.core_stress_min = {need} of the {p / 1e3:g} kPa pressure: the coarse "
            f"shells bear the load and shield the core (arching). Use fewer or finer shells "
            f"(refinement.factor, max_scale), a wider R_ref, or no refinement.")


def compact(smp, progress=None, checkpoint=None, checkpoint_every=0, checkpoint_key=""):
    """Compact a sample; returns (system, info). With a checkpoint path: written every
    checkpoint_every chunks, resumed when it holds the same key (info["resumed"])."""
    c = Compaction(smp, progress)
    s = c.run(checkpoint, checkpoint_every, checkpoint_key)
    return s, {"wall_seconds": c.wall_seconds, "stages": c.stages, "resumed": c.resumed,
               "core_scale": c.core_scale}
