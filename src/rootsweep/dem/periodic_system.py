"""A periodic cell of spheres with the paper's contact law (issue 13): state, neighbour
list with images, time step and the compiled loop (periodic_cell.advance).

The counterpart of system.System for scenes without walls or intruder (the periodic
triaxial test and its compaction). Positions are wrapped into [0, L) at every neighbour
rebuild (between rebuilds a grain may leave the cell: its pairs keep the image shift of
the build, so the motion is continuous).
"""

import math

import numpy as np

from . import periodic_cell as pc
from .cell_list import transpose_pairs
from .diagnostics import image_contacts
from .history import NHIST, carry_history, set_springs_by_id, springs_by_id
from .periodic import build_pairs_periodic, periodic_grid, wrap
from .system import (ConfigError, ContactLaw, InstabilityError, ParticleViews, Walls,
                     check_range, inverse_mass_inertia)
from .intruder import no_intruder
from .timestep import a_priori_time_step, gershgorin_rows

NO_WALLS = Walls.none()
NO_FLAGS = np.zeros(0, dtype=np.int8)  # the active zone's flags: no zone in a periodic cell
NO_INTRUDER = no_intruder()

# rows of the cell array (periodic_cell.advance)
C_LENGTH, C_BUILD, C_MODE, C_LVEL, C_TARGET, C_STRESS, C_STIFF = range(7)


class PeriodicSystem(ParticleViews):
    """Spheres in a periodic box [0, L_0) x [0, L_1) x [0, L_2).

    Parameters as System's (density, law, damping, dt / safety, skin, max_overlap, servo
    gain); max_strain_rate caps the servo's strain rate of a cell side [1/s]."""

    def __init__(self, pos, rad, length, density=2650.0, law=None, damping=0.2, dt=None,
                 safety=0.5, coordination=12.0, skin=None, max_overlap=0.5, servo_gain=0.3,
                 max_strain_rate=None, vel=None, omg=None, ids=None, hist_pairs=None):
        self.law = law if law is not None else ContactLaw()
        pos = np.ascontiguousarray(pos, dtype=float)
        rad = np.ascontiguousarray(rad, dtype=float)
        length = np.array(length, dtype=float).reshape(3)
        n = len(rad)
        if pos.shape != (n, 3) or n < 2:
            raise ConfigError(f"positions must have shape (N, 3), N >= 2, got {pos.shape}")
        if np.any(rad <= 0) or not np.all(np.isfinite(rad)) or not np.all(np.isfinite(pos)):
            raise ConfigError("radii must be finite and > 0, positions finite")
        if not np.all(length > 0) or not np.all(np.isfinite(length)):
            raise ConfigError(f"periodic cell lengths must be finite and > 0, got {length}")
        check_range("density", density, 0, None, lo_open=True)
        check_range("damping", damping, 0, 1, hi_open=True)
        check_range("max_overlap", max_overlap, 0, 1, lo_open=True)
        self.density = float(density)
        self.damping = float(damping)
        self.rad = rad.copy()
        self.pos = wrap(pos, np.zeros(3), length)
        self.vel = np.zeros((n, 3)) if vel is None else np.array(vel, dtype=float)
        self.omg = np.zeros((n, 3)) if omg is None else np.array(omg, dtype=float)
        self.inv_m, self.inv_i = inverse_mass_inertia(rad, self.density)
        self.ids = np.arange(n, dtype=np.int64) if ids is None else np.array(ids, dtype=np.int64)
        self.frc, self.trq = np.zeros((n, 3)), np.zeros((n, 3))
        self.skin = 0.2 * float(rad.mean()) if skin is None else check_range(
            "skin", skin, 0, None, lo_open=True)
        self.max_overlap = float(max_overlap)
        self.servo_gain = check_range("servo_gain", servo_gain, 0, 1, lo_open=True)
        self.cell = np.zeros((7, 3))
        self.cell[C_LENGTH] = length
        self.cell[C_MODE] = pc.MODE_RATE
        self.info = np.zeros(6)
        self.steps = 0
        self.time = 0.0
        self.rebuilds = 0
        self.row = np.zeros(n + 1, dtype=np.int64)
        self.pj = np.zeros(0, dtype=np.int64)
        self.hist = np.zeros((0, NHIST))
        self.rebuild()
        if hist_pairs is not None:
            self.set_history(*hist_pairs)
        self.safety = check_range("safety", safety, 0, 1, lo_open=True)
        self.coordination = float(coordination)
        if dt is None:
            dt = self.safety * self.stable_time_step()
        self.dt = check_range("dt", dt, 0, None, lo_open=True)
        # the servo's largest strain step per time step (default: the wall servo's
        # 1e-3 r_min per step, as a strain of the cell)
        if max_strain_rate is None:
            self.max_strain_step = 1e-3 * float(rad.min()) / float(length.min())
        else:
            self.max_strain_step = check_range("max_strain_rate", max_strain_rate, 0, None,
                                               lo_open=True) * self.dt
        self.check_time_step()

    # ------------------------------------------------------------------ cell control
    @property
    def length(self):
        return self.cell[C_LENGTH]

    @property
    def volume(self):
        return float(np.prod(self.cell[C_LENGTH]))

    @property
    def stress(self):
        """Love-Weber stress diagonal of the last step [Pa], compression positive."""
        return self.cell[C_STRESS].copy()

    def servo(self, stress, axes=range(3)):
        """Hold the normal stress of the given axes at `stress` [Pa]."""
        for a in axes:
            self.cell[C_MODE, a] = pc.MODE_STRESS
            self.cell[C_TARGET, a] = check_range("servo stress", stress, 0, None)

    def strain_at(self, axis, rate):
        """Deform `axis` at the engineering strain rate `rate` of its current length
        (dL / dt = -rate L_now; rate > 0 compresses)."""
        self.cell[C_MODE, axis] = pc.MODE_RATE
        self.cell[C_LVEL, axis] = -float(rate) * self.cell[C_LENGTH, axis]

    # ------------------------------------------------------------------ time step
    def critical_time_step(self):
        law = self.law
        ru, rw = gershgorin_rows(self.pos, self.rad, self.inv_m, self.inv_i, self.row,
                                 self.pj, self.shift, self.length, 0.0, law.Ec, law.alpha_s,
                                 law.alpha_r, law.tan_phi > 0.0, law.rolling, NO_WALLS.pos,
                                 NO_WALLS.mode, NO_INTRUDER)
        top = max(ru.max(), rw.max()) if ru.size else 0.0
        return 2.0 / math.sqrt(top) if top > 0.0 else math.inf

    def stable_time_step(self):
        """Critical step of the network; a loose cloud (coordination < 2): also the a priori
        step of `coordination` contacts per grain (contacts form faster than they are seen)."""
        dt_net = self.critical_time_step()
        dt_pri = a_priori_time_step(self.rad, self.density, self.law, self.coordination,
                                    self.law.rolling)
        if math.isfinite(dt_net) and self.coordination_number() >= 2.0:
            return dt_net
        return min(dt_net, dt_pri)

    def set_time_step(self, safety):
        """dt = safety x the critical step of the current network (kept until refused)."""
        self.safety = check_range("safety", safety, 0, 1, lo_open=True)
        dt = self.safety * self.stable_time_step()
        self.max_strain_step *= dt / self.dt
        self.dt = dt
        return dt

    def check_time_step(self):
        dt_crit = self.critical_time_step()
        if self.dt > dt_crit * (1.0 + 1e-12):
            raise InstabilityError(
                f"time step dt = {self.dt:.3e} s exceeds the critical step {dt_crit:.3e} s "
                f"of the current contact network at step {self.steps}: lower dt or the "
                f"safety factor (dt = safety x critical)")
        return dt_crit

    # ------------------------------------------------------------------ neighbour list
    def rebuild(self):
        """Wrap, sort by cell, rebuild the image pair list, carry the springs."""
        n = len(self.rad)
        length = self.cell[C_LENGTH]
        try:
            size, ncell = periodic_grid(length, self.rad, self.skin)
        except ValueError as e:
            raise InstabilityError(f"{e} (cell {length} m, {n} grains)") from None
        ref = wrap(self.pos, np.zeros(3), length)
        from .cell_list import cell_order
        order, _ = cell_order(ref, np.zeros(3), size, ncell)
        new_index = np.empty(n, dtype=np.int64)
        new_index[order] = np.arange(n)
        for name in ("vel", "omg", "rad", "inv_m", "inv_i", "ids", "frc", "trq"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[order]))
        self.pos = np.ascontiguousarray(ref[order])
        row, pj, shift = build_pairs_periodic(self.pos, self.rad, self.skin, np.zeros(3),
                                              length)
        hist, carried, active = carry_history(self.row, self.pj, self.hist, new_index, row, pj)
        if carried != active:
            raise InstabilityError(
                f"the run blew up at step {self.steps}: {active - carried} touching pairs "
                f"were missing from the rebuilt neighbour list (grains moved more than the "
                f"Verlet skin {self.skin:.3e} m between rebuilds). Lower the time step or "
                f"the strain rate")
        self.row, self.pj, self.shift, self.hist = row, pj, shift, hist
        self.trow, self.tlist = transpose_pairs(row, pj, n)
        self.out = np.zeros((len(pj), 6))
        self.pos0 = self.pos.copy()
        self.cell[C_BUILD] = length
        self.rebuilds += 1

    def set_history(self, id_i, id_j, hist):
        """Set the springs of contacts given by original ids (for restarts)."""
        set_springs_by_id(self.ids, self.row, self.pj, self.hist, id_i, id_j, hist)

    def history_pairs(self):
        """Active springs as (id_i, id_j, hist) for saving a restartable state."""
        return springs_by_id(self.ids, self.row, self.pj, self.hist)

    # ------------------------------------------------------------------ time loop
    def params(self):
        """The step's parameters (periodic_cell.PeriodicParams)."""
        law = self.law
        return pc.PeriodicParams(
            dt=float(self.dt), ec=float(law.Ec), alpha_s=float(law.alpha_s),
            alpha_r=float(law.alpha_r), tan_phi=float(law.tan_phi), eta_r=float(law.eta_r),
            rolling=bool(law.rolling), damping=float(self.damping), skin=float(self.skin),
            max_overlap=float(self.max_overlap), gain=float(self.servo_gain),
            max_strain_step=float(self.max_strain_step), r_max=float(self.rad.max()))

    def run(self, nsteps):
        """Advance nsteps steps (compiled), rebuilding the neighbour list when needed."""
        nsteps = int(nsteps)
        self.check_time_step()
        params = self.params()
        done = 0
        while done < nsteps:
            status, k = pc.advance(
                nsteps - done,
                pc.Particles(self.pos, self.vel, self.omg, self.rad, self.inv_m, self.inv_i,
                             self.pos0, self.frc, self.trq, NO_FLAGS, NO_FLAGS),
                pc.PeriodicPairs(self.row, self.pj, self.shift, self.hist, self.out,
                                 self.trow, self.tlist),
                self.cell, params, self.info)
            done += k
            self.steps += k
            self.time += k * self.dt
            if status == pc.REBUILD:
                self.rebuild()
                self.check_time_step()
            elif status == pc.NONFINITE:
                self._blow_up(f"non-finite position or spin of grain id "
                              f"{self.ids[int(self.info[1])]}")
            elif status == pc.DEEP_OVERLAP:
                self._blow_up(f"an overlap of {self.info[0]:.3f} x the smaller radius "
                              f"(allowed: {self.max_overlap})")
        return self

    def _blow_up(self, what):
        try:
            crit = f"{self.critical_time_step():.3e} s"
        except Exception:
            crit = "unknown (state not finite)"
        raise InstabilityError(
            f"the periodic run blew up at step {self.steps} (t = {self.time:.4e} s): {what}. "
            f"dt = {self.dt:.3e} s, critical step {crit}, cell {self.length} m. Likely "
            f"cause: the time step is too large (lower the safety factor) or the cell "
            f"deforms too fast for the contact stiffness (lower the strain rate)")

    # ------------------------------------------------------------------ views
    def state_extra(self):
        return (self.length,)

    def contact_table(self):
        """Touching image pairs as a dict of arrays (force on j from the current overlap
        and the stored shear spring)."""
        from .contact_law import stiffnesses
        ci, cj, delta, branch, shear, roll = image_contacts(
            self.pos, self.rad, self.row, self.pj, self.shift, self.length, self.hist)
        law = self.law
        kn = stiffnesses(self.rad[ci], self.rad[cj], law.Ec, law.alpha_s, law.alpha_r)[0]
        normal = branch / np.linalg.norm(branch, axis=1)[:, None] if len(ci) else branch
        force = (kn * delta)[:, None] * normal + shear
        return dict(i=ci, j=cj, overlap=delta, normal=normal, force=force, branch=branch,
                    rolling_moment=roll)

    def love_weber_stress(self):
        """Stress tensor (1 / V) sum_c f (x) d from the contact table (compression
        positive): independent of the kernel's running sum (numpy, current state)."""
        c = self.contact_table()
        sig = np.einsum("ca,cb->ab", c["force"], c["branch"]) / self.volume
        return 0.5 * (sig + sig.T)

    def porosity(self):
        return float(1.0 - np.sum(4.0 / 3.0 * math.pi * self.rad ** 3) / self.volume)

    def coordination_number(self):
        ci = image_contacts(self.pos, self.rad, self.row, self.pj, self.shift, self.length,
                            self.hist)[0]
        return 2.0 * len(ci) / self.n

    def unbalanced_force_ratio(self):
        c = self.contact_table()
        if len(c["i"]) == 0:
            return math.inf
        mean_f = np.linalg.norm(c["force"], axis=1).mean()
        return float(np.linalg.norm(self.frc, axis=1).mean() / mean_f) if mean_f else math.inf
