"""A DEM system: particle state (structure of arrays), walls, contact list and time loop.

Python orchestrates only the rare events (neighbour rebuilds, errors); every step runs in
compiled code (``simulate.advance``), many steps per call.
"""

import hashlib
import math
from dataclasses import dataclass, field

import numpy as np

from . import simulate
from .cell_list import build_pairs, cell_grid, cell_order, touching_in_list, transpose_pairs
from .history import NHIST, carry_history, set_springs_by_id, springs_by_id
from .intruder import (A_SHAFT_FZ, A_TIP_FZ, I_ACTIVE, I_K, I_VTIP, I_ZTIP, NACC, SLOT,
                       empty_springs, no_intruder, padded)
from .timestep import a_priori_time_step, critical_time_step
from .walls import ABSENT, FIXED, SERVO


class InstabilityError(RuntimeError):
    """The run blew up (non-finite state or overlaps beyond the allowed depth)."""


class ConfigError(ValueError):
    """A parameter is outside its allowed range (raised before any compute)."""


def inverse_mass_inertia(rad, density):
    """(1 / m, 1 / I) of solid spheres: m = 4/3 pi rho r^3, I = 2/5 m r^2."""
    mass = 4.0 / 3.0 * math.pi * density * rad ** 3
    return 1.0 / mass, 1.0 / (0.4 * mass * rad ** 2)


def check_range(name, value, lo=None, hi=None, lo_open=False, hi_open=False):
    """Raise ConfigError naming the key and the allowed range if value is outside it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {value!r} is not a number") from None
    bad = not math.isfinite(v)
    if lo is not None:
        bad |= v <= lo if lo_open else v < lo
    if hi is not None:
        bad |= v >= hi if hi_open else v > hi
    if bad:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        rng = f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"
        raise ConfigError(f"{name} = {value!r} is outside the allowed range {rng}")
    return v


@dataclass(frozen=True)
class ContactLaw:
    """Parameters of the contact law (Table I defaults)."""
    Ec: float = 5e8            # stiffness modulus [Pa], eq. 4
    alpha_s: float = 0.3       # shear to normal stiffness ratio
    alpha_r: float = 5.0       # rolling to shear stiffness ratio
    phi_c_deg: float = 19.0    # contact friction angle [deg]
    eta_r: float = 0.55        # plastic rolling coefficient

    def __post_init__(self):
        check_range("Ec", self.Ec, 0, None, lo_open=True)
        check_range("alpha_s", self.alpha_s, 0, None)
        check_range("alpha_r", self.alpha_r, 0, None)
        check_range("phi_c_deg", self.phi_c_deg, 0, 90, hi_open=True)
        check_range("eta_r", self.eta_r, 0, None)

    @property
    def tan_phi(self):
        return math.tan(math.radians(self.phi_c_deg))

    @property
    def rolling(self):
        """Whether the rolling spring exists at all (else the kernel skips it)."""
        return self.eta_r > 0.0 and self.alpha_r > 0.0 and self.alpha_s > 0.0


class ParticleViews:
    """Views of a particle system's state (System, PeriodicSystem): per-particle arrays in
    original id order (the core keeps them sorted by cell) and a hash of the state."""

    def by_id(self, name):
        """A per-particle array in original id order."""
        a = getattr(self, name)
        out = np.empty_like(a)
        out[self.ids] = a
        return out

    def state_sha256(self):
        """SHA-256 of positions, velocities and spins (float64, id order), then of the
        extra state that defines the system (state_extra: e.g. a periodic cell's sides)."""
        h = hashlib.sha256()
        for name in ("pos", "vel", "omg"):
            h.update(np.ascontiguousarray(self.by_id(name), dtype=np.float64).tobytes())
        for a in self.state_extra():
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        return h.hexdigest()

    def state_extra(self):
        return ()

    @property
    def n(self):
        return len(self.rad)


@dataclass
class Walls:
    """Six axis-aligned walls: positions, velocities, control modes, target stresses."""
    pos: np.ndarray
    vel: np.ndarray = field(default_factory=lambda: np.zeros(6))
    mode: np.ndarray = field(default_factory=lambda: np.full(6, FIXED, dtype=np.int64))
    target: np.ndarray = field(default_factory=lambda: np.zeros(6))
    force: np.ndarray = field(default_factory=lambda: np.zeros(6))
    stiffness: np.ndarray = field(default_factory=lambda: np.zeros(6))

    @classmethod
    def box(cls, lo, hi):
        lo = np.broadcast_to(np.asarray(lo, float), 3)
        hi = np.broadcast_to(np.asarray(hi, float), 3)
        return cls(pos=np.array([lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]], dtype=float))

    @classmethod
    def none(cls):
        w = cls(pos=np.array([-1e30, 1e30] * 3))
        w.mode[:] = ABSENT
        return w

    def servo(self, stress, walls=range(6)):
        for w in walls:
            self.mode[w] = SERVO
            self.target[w] = stress

    def fix(self, walls=range(6)):
        for w in walls:
            self.mode[w] = FIXED
            self.vel[w] = 0.0

    def copy(self):
        return Walls(*(np.array(getattr(self, k)) for k in
                       ("pos", "vel", "mode", "target", "force", "stiffness")))


TIME_STEP_METHODS = ("gershgorin", "spectral")
SPECTRAL_EVERY = 2000          # steps between spectral solves at most
SPECTRAL_REGROW = 1.05         # re-solve when the Gershgorin lambda grew by 5 %
SPECTRAL_MIN_COORDINATION = 2.0  # below: a loose cloud, the a priori rule (sheared dense
#                                  packings dilate to about 4: they keep the spectral step)


class System(ParticleViews):
    """Spheres in a box of walls with the paper's contact law.

    Parameters
    ----------
    pos, rad : (N, 3) and (N,) arrays [m]
    density : grain density [kg/m^3]
    law : ContactLaw
    walls : Walls (default: none)
    damping : Cundall local damping coefficient (0 = none)
    dt : time step [s]; default ``safety`` x the critical step of the current network
         (or, with no contacts yet, of ``coordination`` contacts per sphere)
    skin : Verlet skin [m] (default 0.2 x the mean radius)
    max_overlap : an overlap deeper than this fraction of the smaller radius stops the run
    time_step : how the step follows the contact network (`set_time_step`): ``"gershgorin"``
         keeps dt and refuses it above the Gershgorin bound; ``"spectral"`` sets
         dt = safety x 2 / sqrt(lambda_max) of the network (Lanczos), re-solved as it changes
    """

    @property
    def rolling(self):
        """Whether the kernel computes the rolling spring: the law's own switch
        (ContactLaw.rolling), so a new law brings its own, unless ``force_rolling`` is set
        (the benchmark without physics switches)."""
        return self.law.rolling if self.force_rolling is None else bool(self.force_rolling)

    def __init__(self, pos, rad, density=2650.0, law=None, walls=None, damping=0.2,
                 dt=None, safety=0.5, coordination=12.0, skin=None, max_overlap=0.5,
                 servo_gain=0.3, servo_max_step=None, vel=None, omg=None, ids=None,
                 hist_pairs=None, pos0=None, intruder=None, intruder_hist=None,
                 time_step="gershgorin", spectral_state=None):
        self.law = law if law is not None else ContactLaw()
        pos = np.ascontiguousarray(pos, dtype=float)
        rad = np.ascontiguousarray(rad, dtype=float)
        n = len(rad)
        if pos.shape != (n, 3):
            raise ConfigError(f"positions must have shape (N, 3) with N = {n}, got {pos.shape}")
        if n < 1:
            raise ConfigError("a system needs at least one particle")
        if np.any(rad <= 0) or not np.all(np.isfinite(rad)):
            raise ConfigError("radius: every radius must be finite and > 0")
        if not np.all(np.isfinite(pos)):
            raise ConfigError("positions must be finite")
        check_range("density", density, 0, None, lo_open=True)
        check_range("damping", damping, 0, 1, hi_open=True)
        check_range("safety", safety, 0, None, lo_open=True)
        check_range("max_overlap", max_overlap, 0, 1, lo_open=True)
        self.density = float(density)
        self.damping = float(damping)
        self.force_rolling = None  # a benchmark's override of the law's rolling switch
        self.walls = walls if walls is not None else Walls.none()
        self.pos = pos.copy()
        self.rad = rad.copy()
        self.vel = np.zeros((n, 3)) if vel is None else np.array(vel, dtype=float)
        self.omg = np.zeros((n, 3)) if omg is None else np.array(omg, dtype=float)
        self.inv_m, self.inv_i = inverse_mass_inertia(rad, self.density)
        self.ids = np.arange(n, dtype=np.int64) if ids is None else np.array(ids, dtype=np.int64)
        self.frc, self.trq = np.zeros((n, 3)), np.zeros((n, 3))
        self.intr = no_intruder() if intruder is None else padded(intruder)
        k = int(self.intr[I_K])
        if intruder_hist is None:
            self.ihist = empty_springs(n, k)
        else:
            h = np.array(intruder_hist, dtype=float)
            if h.shape == (n, NHIST) and k == 1:  # stored without the key column
                h = np.concatenate([h, empty_springs(n, 1)[:, -1:]], axis=1)
            if h.shape != (n, SLOT * k):
                raise ConfigError(f"intruder springs must have shape ({n}, {SLOT * k}), "
                                  f"got {h.shape}")
            self.ihist = h
        self.acc = np.zeros(NACC + 1)
        r_mean = float(rad.mean())
        self.skin = 0.2 * r_mean if skin is None else check_range("skin", skin, 0, None,
                                                                  lo_open=True)
        self.max_overlap = float(max_overlap)
        self.servo_gain = float(servo_gain)
        self.servo_max_step = (1e-3 * float(rad.min()) if servo_max_step is None
                               else float(servo_max_step))
        self.steps = 0
        self.time = 0.0
        self.pressure_context = None  # set by a penetration: names its pressure in errors
        self.rebuilds = 0
        self.info = np.zeros(4)
        # active zone (off: zone_every = 0) and per-grain frozen / wake flags
        self.zone = None
        self.frozen = np.zeros(n, dtype=np.int8)
        self.wake = np.zeros(n, dtype=np.int8)
        # wall reach switch (set at every rebuild); skip_unreached_walls = False computes
        # every present wall for every grain (the reference the switch is measured against)
        self.skip_unreached_walls = True
        self.wall_on = np.ones(6, dtype=np.int64)
        # empty list, then the first build
        self.row = np.zeros(n + 1, dtype=np.int64)
        self.pj = np.zeros(0, dtype=np.int64)
        self.hist = np.zeros((0, NHIST))
        # a restart passes the reference positions of the last build: rebuilding from them
        # reproduces the same order and list, so the continued run is bit-identical
        self.rebuild(reference=None if pos0 is None else np.array(pos0, dtype=float),
                     check=False)
        if hist_pairs is not None:
            self.set_history(*hist_pairs)
        self.safety = float(safety)
        self.coordination = float(coordination)
        if time_step not in TIME_STEP_METHODS:
            raise ConfigError(f"time_step = {time_step!r}: allowed {TIME_STEP_METHODS}")
        self.time_step = time_step
        # spectral step: (lambda_max at the last solve, Gershgorin lambda then, step of the
        # solve, solves so far); stored with a packing so that a restart re-solves when an
        # uninterrupted run would
        self.spectral_state = (np.zeros(4) if spectral_state is None
                               else np.array(spectral_state, dtype=float))
        if dt is None:
            dt = self.safety * self.stable_time_step()
        self.dt = check_range("dt", dt, 0, None, lo_open=True)
        if time_step == "spectral" and spectral_state is None:
            self.set_time_step("spectral", self.safety)
        self.check_time_step()

    # ------------------------------------------------------------------ time step
    def stable_time_step(self):
        """Critical step of the current network, or a priori if there is none yet."""
        dt_net, _ = critical_time_step(self, margin=0.0)
        dt_pri = a_priori_time_step(self.rad, self.density, self.law, self.coordination,
                                    self.rolling)
        if math.isfinite(dt_net):
            return min(dt_net, dt_pri) if self.coordination_number_now() < 2 else dt_net
        return dt_pri

    def coordination_number_now(self):
        from .diagnostics import coordination_number
        return coordination_number(self)

    def set_time_step(self, method, safety):
        """Choose how dt follows the network. ``"gershgorin"``: dt = safety x the
        Gershgorin bound now, then kept (refused if the bound falls below it).
        ``"spectral"``: dt = safety x 2 / sqrt(lambda_max) (`spectrum.py`), solved again
        after SPECTRAL_EVERY steps or when the Gershgorin bound's lambda has grown by
        SPECTRAL_REGROW since the last solve (new or deeper contacts); a network with mean
        coordination below SPECTRAL_MIN_COORDINATION (a loose cloud) keeps the Gershgorin /
        a priori rule.  The servo walls' largest step per time step follows dt (their
        largest speed is kept)."""
        if method not in TIME_STEP_METHODS:
            raise ConfigError(f"time_step = {method!r}: allowed {TIME_STEP_METHODS}")
        self.safety = check_range("safety", safety, 0, 1)
        self.time_step = method
        if method == "gershgorin":
            self._set_dt(self.safety * self.stable_time_step())
        else:
            self._solve_spectral(critical_time_step(self, margin=0.0)[0])
        return self.dt

    def _set_dt(self, dt):
        self.servo_max_step *= dt / self.dt
        self.dt = dt

    def _solve_spectral(self, dt_g):
        from scipy.sparse.linalg import ArpackNoConvergence

        from .spectrum import largest_eigenvalue
        st = self.spectral_state
        lam_g = 4.0 / dt_g ** 2 if math.isfinite(dt_g) else 0.0
        st[1] = lam_g
        st[2] = self.steps
        st[3] += 1
        if self.coordination_number_now() < SPECTRAL_MIN_COORDINATION or lam_g == 0.0:
            st[0] = 0.0  # loose: the a priori rule (contacts form faster than they are seen)
            self._set_dt(self.safety * min(self.stable_time_step(), a_priori_time_step(
                self.rad, self.density, self.law, self.coordination, self.rolling)))
            return
        try:
            lam, _ = largest_eigenvalue(self)
        except ArpackNoConvergence:
            lam = lam_g  # no converged estimate: the guaranteed (Gershgorin) bound
        st[0] = lam
        self._set_dt(self.safety * 2.0 / math.sqrt(lam))

    def check_time_step(self):
        """Refuse a time step above the critical step of the current contact network.

        Called at construction, at the start of every run() and after every neighbour
        rebuild: an unstable rotational mode would otherwise be bounded by the plastic caps
        of the springs and run on silently as spurious spin.  With the spectral step the
        bound checked is the spectral one (solved again when due, see set_time_step)."""
        dt_crit, binding = critical_time_step(self, margin=0.0)
        if self.time_step == "spectral":
            st = self.spectral_state
            lam_g = 4.0 / dt_crit ** 2 if math.isfinite(dt_crit) else 0.0
            if self.steps - st[2] >= SPECTRAL_EVERY or lam_g > st[1] * SPECTRAL_REGROW:
                self._solve_spectral(dt_crit)
            if self.spectral_state[0] > 0.0:
                dt_crit = 2.0 / math.sqrt(self.spectral_state[0])
                binding = "spectrum"
        if self.dt > dt_crit * (1.0 + 1e-12):
            raise InstabilityError(
                f"time step dt = {self.dt:.3e} s exceeds the critical step {dt_crit:.3e} s of "
                f"the current contact network at step {self.steps} ({binding} limits it; "
                f"with alpha_r = {self.law.alpha_r} the rolling spring is stiff). Lower dt, "
                f"or use safety < 1 (dt = safety x critical).")
        return dt_crit, binding

    # ------------------------------------------------------------------ neighbour list
    def rebuild(self, reference=None, check=True):
        """Sort particles by cell, rebuild the half neighbour list, carry the history.

        The list is built from ``reference`` positions (default: the current ones). With
        ``check`` (every rebuild but the first), the old list must have held every pair that
        touches now (the new one holds all of them by construction): a touching pair it
        lacked was a contact never computed, whatever its law (frictionless ones included),
        and stops the run; so does a spring that is not carried over."""
        n = len(self.rad)
        touching_before = touching_in_list(self.pos, self.rad, self.row, self.pj) if check else 0
        ref = self.pos if reference is None else reference
        lo, size, ncell = cell_grid(ref, self.rad, self.skin, 8)
        order, cell_start = cell_order(ref, lo, size, ncell)
        new_index = np.empty(n, dtype=np.int64)
        new_index[order] = np.arange(n)
        for name in ("pos", "vel", "omg", "rad", "inv_m", "inv_i", "ids", "frc", "trq", "ihist",
                     "frozen", "wake"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name)[order]))
        ref = np.ascontiguousarray(ref[order])
        row, pj = build_pairs(ref, self.rad, self.skin, lo, size, ncell, cell_start,
                              np.arange(n, dtype=np.int64))
        hist, carried, active = carry_history(self.row, self.pj, self.hist, new_index, row, pj)
        if check:
            touching_now = touching_in_list(self.pos, self.rad, row, pj)
            if touching_now != touching_before:
                self._blow_up(f"{touching_now - touching_before} touching pairs were missing "
                              f"from the neighbour list before this rebuild: grains moved "
                              f"more than the Verlet skin ({self.skin:.3e} m) between builds")
        if carried != active:
            self._blow_up(f"{active - carried} touching pairs were missing from the rebuilt "
                          f"neighbour list: grains moved more than the Verlet skin "
                          f"({self.skin:.3e} m) within one step")
        self.row, self.pj, self.hist = row, pj, hist
        self.trow, self.tlist = transpose_pairs(row, pj, n)
        self.out = np.zeros((len(pj), 6))
        self.pos0 = ref.copy()
        self.rebuilds += 1
        self.update_wall_reach()

    def set_radii(self, rad_by_id):
        """Give the grains new radii, indexed by grain id (a compaction by radius growth):
        the masses and inertias follow at the system's density, the Verlet skin and the
        servo walls' largest step scale with the mean radius, and the neighbour list is
        rebuilt for the new sizes. dt is kept (safe while the radii grow: the critical step
        grows as r); call set_time_step to take the larger step."""
        rad_by_id = np.asarray(rad_by_id, dtype=float)
        if rad_by_id.shape != self.rad.shape or np.any(rad_by_id <= 0) or \
                not np.all(np.isfinite(rad_by_id)):
            raise ConfigError(f"set_radii: {self.n} finite radii > 0 are needed")
        self.rebuild()  # the old list checked at the old sizes (this sorts the grains)
        rad = np.ascontiguousarray(rad_by_id[self.ids])
        ratio = float(rad.mean() / self.rad.mean())
        self.rad = rad
        self.inv_m, self.inv_i = inverse_mass_inertia(rad, self.density)
        self.skin *= ratio
        self.servo_max_step *= ratio
        self.rebuild(check=False)  # no step was taken with the old list at the new sizes

    def update_wall_reach(self):
        """wall_on[w] = 0 for an absent wall, and for a fixed wall that no grain can reach
        before the next rebuild (every gap at the build >= skin / 2: grains move less than
        skin / 2 between builds). Servo and moving walls are always computed."""
        w = self.walls
        for k in range(6):
            if w.mode[k] == ABSENT:
                self.wall_on[k] = 0
            elif not self.skip_unreached_walls or w.mode[k] != FIXED or w.vel[k] != 0.0:
                self.wall_on[k] = 1
            else:
                a, side = k // 2, k % 2
                x = self.pos0[:, a]
                gap = (x - self.rad - w.pos[k]) if side == 0 else (w.pos[k] - x - self.rad)
                self.wall_on[k] = int(gap.size > 0 and gap.min() < 0.5 * self.skin)

    def set_active_zone(self, radius, v_freeze, v_wake, every):
        """Turn the active zone on (see simulate.py): grains farther than radius [m] from
        the tip apex freeze below speed v_freeze [m/s] and wake when a neighbour is faster
        than v_wake; the zone is checked every `every` steps. radius = None turns it off."""
        if radius is None:
            self.zone = None
            self.frozen[:] = 0
            return
        check_range("active_zone radius", radius, 0, None, lo_open=True)
        check_range("active_zone freeze speed", v_freeze, 0, None, lo_open=True)
        check_range("active_zone wake speed", v_wake, v_freeze, None)
        check_range("active_zone every", every, 1, None)
        self.zone = (float(radius), float(v_freeze), float(v_wake), int(every))
        self.info[3] = float(every)  # check at the first step

    @property
    def frozen_fraction(self):
        return float(np.count_nonzero(self.frozen)) / self.n

    def set_history(self, id_i, id_j, hist):
        """Set the springs of contacts given by original ids (for restarts)."""
        set_springs_by_id(self.ids, self.row, self.pj, self.hist, id_i, id_j, hist)

    # ------------------------------------------------------------------ time loop
    def params(self):
        """The step's parameters (simulate.Params)."""
        law = self.law
        r, vf, vw, every = self.zone if self.zone is not None else (0.0, 0.0, 0.0, 0)
        return simulate.Params(
            dt=float(self.dt), ec=float(law.Ec), alpha_s=float(law.alpha_s),
            alpha_r=float(law.alpha_r), tan_phi=float(law.tan_phi), eta_r=float(law.eta_r),
            rolling=bool(self.rolling), damping=float(self.damping), skin=float(self.skin),
            max_overlap=float(self.max_overlap), servo_gain=float(self.servo_gain),
            servo_max_step=float(self.servo_max_step), zone_every=int(every),
            zone_r=float(r), v_freeze=float(vf), v_wake=float(vw))

    def run(self, nsteps):
        """Advance nsteps steps (compiled), rebuilding the neighbour list when needed."""
        nsteps = int(nsteps)
        self.check_time_step()
        params = self.params()
        w = self.walls
        self.update_wall_reach()  # the wall modes may have changed since the last build
        done = 0
        while done < nsteps:
            chunk = nsteps - done
            if self.time_step == "spectral":  # stop when a spectral solve is due
                due = int(self.spectral_state[2]) + SPECTRAL_EVERY - self.steps
                chunk = min(chunk, max(due, 1))
            status, k = simulate.advance(
                chunk,
                simulate.Particles(self.pos, self.vel, self.omg, self.rad, self.inv_m,
                                   self.inv_i, self.pos0, self.frc, self.trq, self.frozen,
                                   self.wake),
                simulate.PairList(self.row, self.pj, self.hist, self.out, self.trow,
                                  self.tlist),
                simulate.WallState(w.pos, w.vel, w.mode, self.wall_on, w.target, w.force,
                                   w.stiffness),
                params, simulate.IntruderState(self.intr, self.ihist, self.acc), self.info)
            done += k
            self.steps += k
            self.time += k * self.dt
            dt = self.dt
            if status == simulate.REBUILD:
                self.rebuild()
                self.check_time_step()
            elif status == simulate.DONE:
                if self.time_step == "spectral" and done < nsteps:  # a solve was due
                    self.check_time_step()
            elif status == simulate.NONFINITE:
                self._blow_up(f"non-finite position or spin of particle id "
                              f"{self.ids[int(self.info[1])]}")
            elif status == simulate.CHAIN_SLOTS:
                raise InstabilityError(
                    f"at step {self.steps} a grain touched more intruder parts than its "
                    f"{int(self.intr[I_K])} spring slots (sphere chain): a grain has moved "
                    f"inside the shaft. Lower the velocity or the time step, or use a larger "
                    f"penetration.chain_spacing")
            elif status == simulate.DEEP_OVERLAP:
                self._blow_up(f"an overlap of {self.info[0]:.3f} x the smaller radius "
                              f"(allowed: {self.max_overlap})")
            if self.dt != dt:  # a spectral solve moved the step: the kernel's copy too
                params = self.params()
        return self

    def _blow_up(self, what):
        try:
            dt_crit, binding = critical_time_step(self, margin=0.0)
            crit = f"{dt_crit:.3e} s ({binding}-limited)"
        except Exception:  # the state may be garbage
            crit = "unknown (state not finite)"
        vmax = float(np.nanmax(np.abs(self.vel))) if self.vel.size else 0.0
        if self.intr[I_ACTIVE] != 0.0 and self.intr[I_VTIP] != 0.0:
            what += self._intruder_causes()
        err = InstabilityError(
            f"the run blew up at step {self.steps} (t = {self.time:.4e} s): {what}. "
            f"dt = {self.dt:.3e} s, critical step of the current network {crit}, largest "
            f"grain velocity {vmax:.3e} m/s, largest wall speed "
            f"{float(np.max(np.abs(self.walls.vel))):.3e} m/s. Likely cause: the time step "
            f"is too large (lower dt or the safety factor) or a wall/intruder moves too fast "
            f"for the contact stiffness (lower the velocity).")
        err.blow_up = True  # a deep overlap or a non-finite state (scenes read the cause)
        raise err

    def _intruder_causes(self):
        """The two causes of a deep overlap in a penetration, with their sizes: the speed of
        the tip (a struck grain overlaps by v sqrt(m / Kn)) and the pressure (a grain of
        radius R carrying p (2R)^2 overlaps its neighbours by about 4 p R / Ec, i.e. 4 p / Ec
        of its radius), with the distance from the tip to the bottom wall (soil trapped
        between them is compressed without end)."""
        v = abs(self.intr[I_VTIP])
        r_min = self.rad.min()
        dv = v * math.sqrt(1.0 / (self.inv_m.max() * self.law.Ec * r_min)) / r_min
        msg = (f"; the intruder tip moves at {v:g} m/s (penetration.velocity): a grain "
               f"struck at that speed overlaps by about v sqrt(m / Kn) = {dv:.3g} of its "
               f"radius (lightest grain)")
        ctx = getattr(self, "pressure_context", None)
        n_acc = self.acc[NACC] if self.acc.size > NACC else 0.0
        if ctx and n_acc > 0:
            f_tip = self.acc[A_TIP_FZ] / n_acc
            f_shaft = self.acc[A_SHAFT_FZ] / n_acc
            f = f_tip if ctx["mode"] == "growth" else f_tip + f_shaft
            p = f / ctx["area"]
            gap = float(self.intr[I_ZTIP] - self.walls.pos[4])
            msg += (f"; the penetration pressure is {p / 1e6:.3g} MPa: grains pressed that "
                    f"hard overlap by about 4 p / Ec = {4.0 * p / self.law.Ec:.3g} of their "
                    f"radius; the tip is {gap / ctx['d_root']:.3g} D_root = "
                    f"{gap / ctx['d50']:.3g} D50 above the bottom wall, bottom wall stress "
                    f"{self.walls.force[4] / max(self._wall_area(4), 1e-300) / 1e3:.4g} kPa")
        msg += (". If the pressure term is the larger, the soil is being compressed (a closed "
                "rigid chamber, or soil trapped between the tip and the bottom wall): use a "
                "wider or taller chamber (chamber.per_root / per_d50, chamber.bottom_margin), "
                "lateral_servo walls, or allow deeper overlaps (penetration.max_overlap); if "
                "the speed term is, lower penetration.velocity")
        return msg

    def _wall_area(self, w):
        lx, ly, lz = (self.walls.pos[1] - self.walls.pos[0], self.walls.pos[3] -
                      self.walls.pos[2], self.walls.pos[5] - self.walls.pos[4])
        return (ly * lz, ly * lz, lx * lz, lx * lz, lx * ly, lx * ly)[w]

    def set_intruder(self, intr, slots):
        """Replace the intruder (e.g. by its sphere-chain version); springs start afresh."""
        self.intr = padded(intr)
        self.intr[I_K] = slots
        self.ihist = empty_springs(self.n, int(slots))

    # ------------------------------------------------------------------ views

    def history_pairs(self):
        """Active springs as (id_i, id_j, hist) for saving a restartable state."""
        return springs_by_id(self.ids, self.row, self.pj, self.hist)
