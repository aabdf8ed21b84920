"""Penetration of the intruder: growth from the tip versus pushing from the top.

Kinematics (Figs. 2, 4): the tip (cone, apex and rim) advances at the set velocity in both
modes. Growth: the shaft's surface is at rest, so grains do not slide along it; the shaft
lengthens behind the tip. Push: the whole body moves, shaft included, so grains rub along
the shaft with kinetic friction. The axial force is the z-component of the grains' reaction
on the tip (and on the shaft), positive when it resists the downward motion.

Measured every ``record_every`` steps: depth, tip and shaft axial force (averaged over the
interval of steps), tip and shaft contact counts (interval means), the tip contact normal
forces at the record instant, wall stresses, kinetic energy. Growth pressure = tip force /
(pi D_root^2 / 4); push pressure = (tip + shaft) / same area.
"""

import math
import time

import numpy as np

from ..analysis.steady_state import SteadyRule, stop_check
from ..dem import diagnostics as dg
from ..dem.intruder import (A_NSHAFT, A_NTIP, A_SHAFT_FX, A_TIP_FX, I_ACTIVE, I_AX, I_AY, I_R,
                            I_VSHAFT, I_VTIP, I_ZTIP, I_ZTOP, NACC, intruder_contacts)
from ..dem.sphere_chain import to_sphere_chain
from ..dem.system import TIME_STEP_METHODS, ConfigError
from ..dem.timestep import critical_time_step

REPRESENTATIONS = ("analytic", "sphere_chain")
from ..dem.walls import FIXED, SERVO
from ..sector import sector_fraction


WALL_TYPES = ("fixed", "servo", "lateral_servo")


def set_chamber_walls(system, walls, pressure, sector="full"):
    """The chamber's boundary type: 'fixed' (the paper's six rigid walls; BC3-like in a
    calibration chamber's terms), 'lateral_servo' (the four side walls held at the confining
    pressure, base and top fixed: BC1-like) or 'servo' (all six at the pressure). In a
    quarter (sector 'quarter') the walls x_min and y_min are the symmetry planes through the
    axis and stay fixed whatever the type."""
    if walls == "fixed":
        system.walls.fix()
    elif walls == "servo":
        system.walls.servo(pressure)
    elif walls == "lateral_servo":
        system.walls.fix((4, 5))
        system.walls.servo(pressure, (0, 1, 2, 3))
    else:
        raise ConfigError(f"penetration.walls = {walls!r}: allowed "
                          f"{', '.join(repr(w) for w in WALL_TYPES)}")
    if sector_fraction(sector) < 1.0:
        system.walls.fix((0, 2))


def travel_limit(pen, d_root, d50, gap):
    """The travel limit [m] of a penetration section, for a tip `gap` m above the bottom
    wall: max_travel (per_root D_root or per_d50 D50 by regime), checked to leave its bottom
    margin; or depth_fraction x gap when max_travel is null."""
    mt = pen.get("max_travel")
    if not mt:
        return pen["depth_fraction"] * gap
    large = d_root >= mt["ratio_split"] * d50
    travel = mt["per_root"] * d_root if large else mt["per_d50"] * d50
    margin = mt["bottom_margin_root"] * d_root if large else mt["bottom_margin_d50"] * d50
    if travel + margin > gap:
        raise ConfigError(
            f"penetration.max_travel: the travel {travel:.4g} m plus the bottom margin "
            f"{margin:.4g} m exceed the {gap:.4g} m from the tip to the bottom wall "
            f"({gap / d_root:.3g} D_root, {gap / d50:.3g} D50): compact a taller chamber "
            f"(sample.H_chamber, sample.intruder.tip_height) or lower the travel")
    return travel


def stop_rule(pen):
    """(SteadyRule, check_every) of the penetration's stop section, or (None, 0)."""
    st = pen.get("stop")
    if not st:
        return None, 0
    st = dict(st)
    every = st.pop("check_every")
    for k in ("confirm_root", "confirm_d50"):
        st.pop(k, None)
    return SteadyRule.from_config(st), every


def stop_confirm(pen, d_root, d50):
    """Travel [m] a first pass of the stop rule must be confirmed over (stop_check): the stop
    section's confirm_root D_root for D_root/D50 >= its ratio_split, confirm_d50 D50 below;
    0 without a stop section."""
    st = pen.get("stop")
    if not st:
        return 0.0
    rule, _ = stop_rule(pen)  # the regime split of the rule the run applies
    if d_root >= rule.ratio_split * d50:
        return float(st.get("confirm_root", 0.0)) * d_root
    return float(st.get("confirm_d50", 0.0)) * d50


def tip_contact_forces(system):
    """Normal force magnitudes of the grains touching the tip now (from the geometry)."""
    s = system
    _, on_tip, fn = intruder_contacts(s.pos, s.rad, s.intr, s.law.Ec)
    return fn[on_tip]


def inertial_number(velocity, d_root, d50, density, pressure):
    """I = gamma_dot d sqrt(rho / p), with the shear rate gamma_dot = v / D_root at the tip."""
    return velocity / d_root * d50 * math.sqrt(density / pressure)


def density_scale_for(velocity, d_root, d50, density, pressure, target, max_scale=16.0):
    """The largest power of 2, at most max_scale, whose mass-scaled run keeps the inertial
    number at or below `target` (1 when even the unscaled run exceeds it)."""
    s = 1.0
    while s * 2.0 <= max_scale and \
            inertial_number(velocity, d_root, d50, density * s * 2.0, pressure) <= target:
        s *= 2.0
    return s


def _set_up(s, d50, mode, velocity, d_root, walls, pressure, representation, chain_spacing,
            safety, density_scale, inertial_bound, active_zone, time_step, sector):
    """The run's kinematics, mass scaling, time step, intruder representation, active zone
    and chamber walls (penetrate's settings, applied to the system once)."""
    s.intr[I_VTIP] = -velocity
    s.intr[I_VSHAFT] = 0.0 if mode == "growth" else -velocity
    if not (density_scale > 0):
        raise ConfigError(f"penetration.density_scale = {density_scale}: must be > 0")
    if density_scale != 1.0:
        i_scaled = inertial_number(velocity, d_root, d50, s.density * density_scale, pressure)
        if i_scaled > inertial_bound:
            raise ConfigError(
                f"penetration.density_scale = {density_scale}: the scaled run's inertial "
                f"number {i_scaled:.3g} exceeds penetration.inertial_bound = {inertial_bound} "
                f"(quasi-static limit); lower the scale or the velocity")
        s.inv_m /= density_scale
        s.inv_i /= density_scale
        s.density *= density_scale
    if time_step is not None and time_step not in TIME_STEP_METHODS:
        raise ConfigError(f"penetration.time_step = {time_step!r}: allowed {TIME_STEP_METHODS}")
    spectral = time_step == "spectral" or (time_step is None and s.time_step == "spectral")
    if safety is not None:
        if not (0.0 < safety <= 1.0):
            raise ConfigError(f"penetration.safety = {safety}: must lie in (0, 1]")
        if spectral:
            s.set_time_step("spectral", float(safety))
        else:
            s.time_step = "gershgorin"
            s.safety = float(safety)
            s.dt = s.safety * critical_time_step(s)[0]
    elif time_step == "spectral" and s.time_step != "spectral":
        s.set_time_step("spectral", s.safety)  # asked for: never silently the packing's dt
    if representation == "sphere_chain":
        z_top = float(s.intr[I_ZTIP] + s.intr[I_ZTOP])
        chain, slots = to_sphere_chain(s.intr, chain_spacing * d_root, float(s.rad.max()),
                                       z_top)
        s.set_intruder(chain, slots)
        if spectral:
            s.set_time_step("spectral", s.safety)
        else:
            s.dt = min(s.dt, s.safety * critical_time_step(s)[0])
    if active_zone:
        az = active_zone
        if not (0.0 < az["freeze_fraction"] <= az["wake_fraction"]):
            raise ConfigError(
                f"penetration.active_zone: freeze_fraction = {az['freeze_fraction']} must be "
                f"> 0 and <= wake_fraction = {az['wake_fraction']} (a grain must not wake at "
                f"a speed it is frozen at)")
        radius = max(az["per_root"] * d_root, az["per_d50"] * d50)
        if not radius > 0.0:
            raise ConfigError("penetration.active_zone: per_root and per_d50 are both 0: "
                              "the zone around the tip would be empty")
        s.set_active_zone(radius, az["freeze_fraction"] * velocity,
                          az["wake_fraction"] * velocity, az["every"])
    else:
        s.set_active_zone(None, 0, 0, 0)
    set_chamber_walls(s, walls, pressure, sector)
    s.walls.mode[:] = np.where(s.walls.mode == SERVO, SERVO, FIXED)


def penetrate(system, d50, mode="growth", velocity=1.0, depth=None, record_every=200,
              walls="fixed", pressure=1e5, progress=None, representation="analytic",
              chain_spacing=0.25, safety=None, density_scale=1.0, inertial_bound=0.1,
              active_zone=None, stop_rule=None, check_every=10, time_step=None,
              stop_confirm=0.0, checkpoint=None, checkpoint_every=0, checkpoint_key="",
              sector="full"):
    """Drive the intruder of a System (compacted around it) down, at most by `depth`.

    Travel until steady: with a stop_rule (analysis.steady_state.SteadyRule), the pressure
    series is tested every `check_every` records and the run stops at the first passing
    check at least `stop_confirm` [m] beyond the first passing one (0: at the first pass;
    analysis.steady_state.stop_check; stop_reason 'steady', the first pass's depth in
    stop_first_pass); otherwise it stops at `depth` (stop_reason 'max_travel'). The run
    returns raw series only: the steady start, mean, SEM and verdict are the analysis'
    (analysis/runs.py), which may apply other thresholds.

    representation: 'analytic' (cone + cylinder) or 'sphere_chain' (the paper's shaft of
    spheres of diameter D_root at spacing chain_spacing x D_root; the springs of the
    grain-shaft contacts start afresh, and dt is lowered if the chain's stiffer contacts
    need it). Returns a dict of time series and summary numbers.

    Scale levers (issue 6): safety sets dt = safety x the critical step of the network at the
    start (None: keep the packing's dt); time_step 'gershgorin' (the bound, dt then kept) or
    'spectral' (2 / sqrt(lambda_max), followed through the run, with the packing's safety
    when safety is None; None: the packing's kind); density_scale multiplies every grain's
    mass and inertia (dt grows as its square root) and is admitted only while the inertial number of
    the scaled run stays below inertial_bound. active_zone (dict: per_root, per_d50,
    freeze_fraction, wake_fraction, every, or None) freezes the grains far from the tip
    (see dem/simulate.py); the fraction frozen is recorded.

    Checkpoints (scenes/checkpoint.py): with `checkpoint` (a path) the run's state is written
    there every `checkpoint_every` records; a run started with a checkpoint of the same
    `checkpoint_key` resumes from it (the system passed in is then replaced by the stored
    one: the result's "system") and ends bit for bit as the uninterrupted run.

    sector 'quarter' (the packing's sample.sector): the system is the quarter x >= 0, y >= 0
    of the chamber about the axis, which runs along the x_min, y_min edge; the forces are the
    quarter body's and the pressures divide them by a quarter of the tip's area."""
    s = system
    if s.intr[I_ACTIVE] == 0.0:
        raise ConfigError("the packing has no intruder: compact it with sample.intruder set")
    if mode not in ("growth", "push"):
        raise ConfigError(f"penetration.mode = {mode!r}: allowed 'growth' or 'push'")
    if not (velocity > 0):
        raise ConfigError(f"penetration.velocity = {velocity}: must be > 0 m/s")
    if active_zone and walls != "fixed":
        raise ConfigError(
            f"penetration.active_zone needs penetration.walls = 'fixed' (got {walls!r}): a "
            f"frozen grain does not follow a servo wall, which would then press on rigid "
            f"grains")
    d_root = 2.0 * s.intr[I_R]
    z0 = float(s.intr[I_ZTIP])
    wp = s.walls.pos
    gap0 = float(z0 - wp[4])  # wp is the live wall array: servo walls move during the run
    frac = sector_fraction(sector)
    if frac < 1.0:
        # the quarter's axis lies on its symmetry planes (to rounding)
        tol = 1e-9 * float(wp[1] - wp[0])
        inside = abs(s.intr[I_AX] - wp[0]) <= tol and abs(s.intr[I_AY] - wp[2]) <= tol
        if not inside:
            raise ConfigError(
                f"sector = {sector!r}: the intruder axis ({s.intr[I_AX]:.4g}, "
                f"{s.intr[I_AY]:.4g}) m does not lie on the x_min, y_min edge "
                f"({wp[0]:.4g}, {wp[2]:.4g}) m: compact the packing with sample.sector = "
                f"{sector!r}")
        inside = inside and wp[4] < z0 < wp[5]
    else:
        if s.intr[I_AX] == wp[0] and s.intr[I_AY] == wp[2]:
            raise ConfigError(
                "the intruder axis lies on the x_min, y_min edge: this is a quarter chamber's "
                "packing (sample.sector = 'quarter'); run it with sector = 'quarter'")
        inside = wp[0] < s.intr[I_AX] < wp[1] and wp[2] < s.intr[I_AY] < wp[3] and \
            wp[4] < z0 < wp[5]
    if not inside:
        raise ConfigError("the intruder tip lies outside the chamber")
    if depth is None:
        raise ConfigError("penetration depth not given")
    if not (0.0 < depth < z0 - wp[4]):
        raise ConfigError(f"penetration depth = {depth:.4g} m must lie in (0, "
                          f"{z0 - wp[4]:.4g}) m, the distance from the tip to the bottom wall")
    if representation not in REPRESENTATIONS:
        raise ConfigError(f"penetration.representation = {representation!r}: allowed "
                          f"{', '.join(REPRESENTATIONS)}")
    if representation == "sphere_chain" and not (0.0 < chain_spacing <= 0.5):
        raise ConfigError(f"penetration.chain_spacing = {chain_spacing}: must lie in (0, 0.5] "
                          f"(a fraction of D_root)")
    resumed = None
    if checkpoint is not None and checkpoint_every > 0:
        from . import checkpoint as ck
        resumed = ck.load(checkpoint, checkpoint_key, s.max_overlap)
        if resumed is not None and "wall_position" not in resumed[2]:
            resumed = None  # written before the walls' positions were recorded: start afresh
    area = frac * math.pi * d_root ** 2 / 4.0  # the simulated part of the tip's area
    if resumed is None:
        _set_up(s, d50, mode, velocity, d_root, walls, pressure, representation,
                chain_spacing, safety, density_scale, inertial_bound, active_zone, time_step,
                sector)
        loop = dict(nsteps_total=int(math.ceil(depth / (velocity * s.dt))), done=0,
                    steps0=s.steps, time0=s.time, dt_now=s.dt, wall_before=0.0,
                    z0=z0, gap0=gap0, density_scale=density_scale, passed_at=None)
        rec = {k: [] for k in ("time", "depth", "tip_force", "shaft_force", "tip_contacts",
                               "shaft_contacts", "kinetic_energy", "max_overlap",
                               "frozen_fraction", "wall_stress", "wall_position")}
        tip_forces, tip_time = [], []
    else:
        s, loop, rec, tip_forces, tip_time = resumed
    z0, gap0 = loop["z0"], loop["gap0"]
    nsteps_total, done, dt_now = loop["nsteps_total"], loop["done"], loop["dt_now"]
    steps0, time0 = loop["steps0"], loop["time0"]
    t0 = time.perf_counter() - loop["wall_before"]
    stop_reason = "max_travel"
    passed_at = loop.get("passed_at")  # the depth of the first passing check
    s.pressure_context = dict(d_root=d_root, d50=d50, area=area, mode=mode)
    while done < nsteps_total:
        k = min(record_every, nsteps_total - done)
        s.acc[:] = 0.0
        s.run(k)
        done += k
        if s.dt != dt_now:  # a spectral solve moved dt: the steps left for the travel left
            dt_now = s.dt
            left = depth - (z0 - s.intr[I_ZTIP])
            nsteps_total = done + max(int(math.ceil(left / (velocity * s.dt) - 1e-9)), 0)
        nacc = s.acc[NACC]
        rec["time"].append(s.time - time0)
        rec["depth"].append(z0 - s.intr[I_ZTIP])
        rec["tip_force"].append(s.acc[A_TIP_FX + 2] / nacc)
        rec["shaft_force"].append(s.acc[A_SHAFT_FX + 2] / nacc)
        rec["tip_contacts"].append(s.acc[A_NTIP] / nacc)
        rec["shaft_contacts"].append(s.acc[A_NSHAFT] / nacc)
        rec["kinetic_energy"].append(dg.kinetic_energy(s))
        rec["max_overlap"].append(float(s.info[0]))
        rec["frozen_fraction"].append(s.frozen_fraction)
        rec["wall_stress"].append(dg.wall_stresses(s).copy())
        rec["wall_position"].append(s.walls.pos.copy())  # servo walls' travel: the far field's give
        f = tip_contact_forces(s)
        tip_forces.append(f)
        tip_time.append(np.full(len(f), len(rec["time"]) - 1))
        if progress is not None:
            progress(s, rec, nsteps_total, done)
        nrec = len(rec["time"])
        if stop_rule is not None and nrec % check_every == 0:
            force = np.asarray(rec["tip_force"])
            if mode == "push":
                force = force + np.asarray(rec["shaft_force"])
            stop, passed_at = stop_check(rec["depth"], force / area, d_root, d50, stop_rule,
                                         stop_confirm, passed_at)
            if stop:
                stop_reason = "steady"
                break
        # after the check, so that a run killed here resumes with this record's check done
        if checkpoint is not None and checkpoint_every > 0 and nrec % checkpoint_every == 0:
            loop.update(nsteps_total=nsteps_total, done=done, dt_now=dt_now,
                        wall_before=time.perf_counter() - t0, passed_at=passed_at)
            ck.save(checkpoint, s, checkpoint_key, loop, rec, tip_forces, tip_time)
    s.pressure_context = None
    wall = time.perf_counter() - t0
    rec = {k: np.asarray(v) for k, v in rec.items()}
    tip = rec["tip_force"]
    total = tip + rec["shaft_force"]
    force = tip if mode == "growth" else total
    tip_forces = np.concatenate(tip_forces) if tip_forces else np.zeros(0)
    tip_time = np.concatenate(tip_time).astype(np.int64) if tip_time else np.zeros(0, int)
    return dict(
        records=rec, pressure=force / area, tip_pressure=tip / area,
        total_pressure=total / area, tip_contact_force=tip_forces,
        tip_contact_record=tip_time, stop_reason=stop_reason, max_travel=float(depth),
        stop_first_pass=math.nan if passed_at is None else float(passed_at),
        tip_start_gap=gap0, system=s, resumed=resumed is not None,
        wall_seconds=wall, steps=s.steps - steps0,
        particle_steps_per_s=s.n * (s.steps - steps0) / wall, d_root=d_root, area=area,
        representation=representation, sector=sector, dt=s.dt,
        density_scale=loop["density_scale"],
        safety=s.safety, active_zone=bool(active_zone),
        mean_frozen_fraction=float(rec["frozen_fraction"].mean()),
        inertial_number=inertial_number(velocity, d_root, d50, s.density, pressure))
