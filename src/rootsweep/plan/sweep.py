"""The main workflow's runs from a profile: file names, packings, the seeds and mass scaling
of every sweep point, and the speed-against-error target's settings with the rules that
refuse some of them (nothing here simulates; workflow/rules/common.smk binds these names).

Every number in a file name is spelled by ``workflow.fmt`` (the planned value, written
exactly), so a run is found by its values and runs with the value its name says:

``results/runs/<mode>_r<ratio>_c<D_chamber/D50>[_<lev>]_v<velocity>_<representation>_<step><safety>_m<density scale>.h5``

lev: ``pr`` refined packing, ``az`` active zone, ``praz`` both, ``sd<k>`` the packing of seed
k, ``q`` the quarter chamber (sample.sector = quarter; chamber.quarter); step: ``s`` = safety x the Gershgorin bound, ``sp`` = safety x the spectral critical step.
"""

import copy
import math
import os

from ..config import validate as validate_sections
from ..scenes.penetration import density_scale_for, inertial_number
from ..scenes.refinement import refinement_radius
from ..scenes.sample import tall_chamber
from ..workflow import fmt


def _folders(value):
    """A config value that is a folder or a list of folders, as a list ([] for none)."""
    if not value:
        return []
    return [value] if isinstance(value, str) else list(value)


def seeds_at(ratio, sweep, mode=None):
    """sample.seed values of the sweep point at D_root/D50 = ratio (and mode; None: every
    packing the point needs) for a profile's sweep section: a point listed in point_seeds
    (for its modes, default both) its own list, else sweep.seeds below seeds_below (default
    1) and at seed_ratios, else [0]."""
    if mode is None:  # every packing the point's runs need: the union over its modes
        push = any(math.isclose(float(ratio), float(r)) for r in sweep.get("push_ratios", []))
        both = set(seeds_at(ratio, sweep, "growth")) | (
            set(seeds_at(ratio, sweep, "push")) if push else set())
        return sorted(both)
    for p in sweep.get("point_seeds", []):
        if math.isclose(float(ratio), float(p["ratio"])) and \
                mode in p.get("modes", ("growth", "push")):
            return [int(k) for k in p["seeds"]]
    seeds = [int(k) for k in sweep.get("seeds", [0])]
    ensemble = float(ratio) < float(sweep.get("seeds_below", 1.0)) or any(
        math.isclose(float(ratio), float(r)) for r in sweep.get("seed_ratios", []))
    return seeds if ensemble else [0]


STEP_TOKEN = {"gershgorin": "s", "spectral": "sp"}
STEP_KIND = {v: k for k, v in STEP_TOKEN.items()}
LEVER_TOKEN = {"refinement": "pr", "active_zone": "az", "refinement+active_zone": "praz"}


def tip_depth_for(config, ratio):
    """The tip's depth below the top [m] of a sweep packing at this ratio, from
    chamber.tip_depth: max(per_root D_root, per_d50 D50), the chamber rule's form (at
    D_root/D50 = 1 a per_root-only slab would leave 1.5 grains above the tip): the chamber
    study's slab (scenes/sample.py tall_chamber), whose height only the travel, its margin
    and this depth set. None (no tip_depth): the paper's cube rule, the tip D_chamber / 2
    below the top."""
    td = config["chamber"].get("tip_depth")
    if not td:
        return None
    d50 = float(config["sample"].get("D50", 0.001))
    return max(td["per_root"] * float(ratio), td["per_d50"]) * d50


def sector_for(config, ratio):
    """The sweep's sector at a ratio: 'quarter' from chamber.quarter.from_ratio on, else
    'full'."""
    q = config["chamber"].get("quarter") or {}
    start = q.get("from_ratio")
    return "quarter" if start is not None and float(ratio) >= float(start) else "full"


def packing_stem(run_stem):
    """The packing's name part (``r<ratio>_c<cd50>[_pr|_seed<k>|_q|_q_seed<k>]``) of a run
    file's stem: the run's packing is results/packings/intruder_<it>.h5 (the active zone runs
    on the plain or refined packing)."""
    return run_stem.split("_", 1)[1].rsplit("_v", 1)[0].replace("_praz", "_pr") \
        .replace("_az", "").replace("_qsd", "_q_seed").replace("_sd", "_seed")


def chamber_d50(config, ratio, per_root=None):
    """D_chamber / D50 for a ratio: max(per_root x D_root, per_d50 x D50) (paper: 20, 136)."""
    c = config["chamber"]
    k = c["per_root"] if per_root is None else per_root
    return max(k * float(ratio), c["per_d50"])


class SweepPlan:
    """The runs of one workflow profile (a config mapping, as Snakemake loads it)."""

    def __init__(self, config):
        self.config = config
        # the package's schema checks the sample and penetration sections (key + range);
        # the sections with the package's defaults filled in: the admissibility rules read
        # these, never defaults of their own
        self.checked = validate_sections({"sample": copy.deepcopy(config["sample"]),
                                          "penetration": copy.deepcopy(config["penetration"])})
        sve = config.get("speed_vs_error", {}) or {}
        validate_sections({"sample": dict(copy.deepcopy(config["sample"]),
                                          refinement=copy.deepcopy(sve.get("refinement"))),
                           "penetration": dict(copy.deepcopy(config["penetration"]),
                                               active_zone=copy.deepcopy(sve.get("active_zone")))})
        pen = config["penetration"]
        self.sve = sve
        self.sve_in_main = bool(sve.get("in_main", True))
        self.d50 = float(config["sample"].get("D50", 0.001))
        self.threads = config["threads"]
        self.velocity = pen["velocity"]
        self.representation = pen.get("representation", "analytic")
        self.safety = pen.get("safety", 0.5)
        self.density_scale = pen.get("density_scale", 1.0)
        self.step = STEP_TOKEN[pen.get("time_step") or config["sample"].get("time_step",
                                                                             "gershgorin")]
        sw = config["sweep"]
        # committed run files (sweep.stored_runs: a folder, or folders searched in order): a
        # run found there is an input, not a job; new pieces are stored in the first folder
        self.stored_folders = _folders(sw.get("stored_runs"))
        self.stored_runs = self.stored_folders[0] if self.stored_folders else None
        # seeds are read where needed (seeds_at); only their ratios are checked here, and
        # that point_seeds gives a (ratio, mode) one list
        seen = []
        for p in sw.get("point_seeds", []):
            for m in p.get("modes", ("growth", "push")):
                if any(math.isclose(float(p["ratio"]), r) and m == mm for r, mm in seen):
                    raise ValueError(f"sweep.point_seeds: ratio {float(p['ratio']):g} "
                                     f"({m}) is listed twice (one list of seeds per point "
                                     f"and mode)")
                seen.append((float(p["ratio"]), m))
        for key, rs in (("seed_ratios", sw.get("seed_ratios", [])),
                        ("point_seeds", [p["ratio"] for p in sw.get("point_seeds", [])])):
            for r in (float(x) for x in rs):
                if not any(math.isclose(r, float(x)) for x in sw["ratios"]):
                    raise ValueError(f"sweep.{key}: {r:g} is not one of sweep.ratios "
                                     f"{sw['ratios']} (a seed ensemble of a point the sweep "
                                     f"does not run)")
        self.sens = config["sensitivity"]
        tc = fmt(config["triaxial"]["chamber_per_d50"])
        self.plain = f"results/packings/plain_c{tc}.h5"
        self.triax = f"results/triaxial/plain_c{tc}.h5"
        self.triax_periodic = self.periodic_triaxial_path(
            config["triaxial"].get("periodic_grains", 8000), config["sample"]["porosity"])

    # ---- packings
    def chamber_d50(self, ratio, per_root=None):
        return chamber_d50(self.config, ratio, per_root)

    @staticmethod
    def packing_path(ratio, cd50):
        return f"results/packings/intruder_r{fmt(ratio)}_c{fmt(cd50)}.h5"

    def chamber_geometry(self, ratio, cd50):
        """(H_chamber, tip_height) [m] of a packing (scenes/sample.py tall_chamber): room
        below the tip for penetration.max_travel and its bottom margin, the tip D_chamber / 2
        below the top (or chamber.tip_depth: tip_depth_for); the cube without max_travel."""
        return tall_chamber(float(cd50) * self.d50, float(ratio) * self.d50, self.d50,
                            self.config["penetration"].get("max_travel"),
                            tip_depth=tip_depth_for(self.config, ratio))

    def intruder_sample(self, ratio, cd50, sector="full", **extra):
        """The sample section of a packing compacted around the intruder at (ratio, cd50):
        the whole chamber, or its quarter (sector 'quarter', the packing ``..._q.h5``)."""
        height, tip = self.chamber_geometry(ratio, cd50)
        return dict(self.config["sample"], D_chamber=float(cd50) * self.d50, H_chamber=height,
                    intruder={"ratio": float(ratio), "tip_height": tip},
                    **({} if sector == "full" else {"sector": sector}), **extra)

    def plain_sample(self, cd50, seed=None):
        """The sample section of a plain packing (the triaxial test's) cd50 D50 wide."""
        smp = dict(self.config["sample"], D_chamber=float(cd50) * self.d50)
        return smp if seed is None else dict(smp, seed=int(seed))

    # ---- the sweep
    def seeds_at(self, ratio, mode=None):
        """Packings (sample.seed values) of a sweep point (mode None: every packing its runs
        need): sweep.point_seeds where it lists the point (and mode), else an ensemble below
        seeds_below, where one packing's grains decide the answer, and at sweep.seed_ratios
        (a point whose seed spread is measured); the profile's own packing (seed 0)
        elsewhere."""
        return seeds_at(ratio, self.config["sweep"], mode)

    def density_scale_at(self, ratio, velocity=None):
        """Mass scaling of a run: penetration.density_scale, or with sweep.inertial_target
        set the largest power of 2 (at most sweep.max_density_scale) keeping the scaled
        inertial number at or below the target (scenes/penetration.py density_scale_for)."""
        sw = self.config["sweep"]
        target = sw.get("inertial_target")
        if not target:
            return self.density_scale
        smp = self.checked["sample"]
        return density_scale_for(self.velocity if velocity is None else float(velocity),
                                 float(ratio) * self.d50, self.d50, smp["density"],
                                 smp["pressure"], target, sw.get("max_density_scale", 16.0))

    def run_path(self, mode, ratio, cd50=None, velocity=None, rep=None, safety=None,
                 mscale=None, lev="", step=None):
        """The run file of (mode, ratio, chamber, ...); defaults: the profile's penetration
        section (module docstring: the name's fields)."""
        cd50 = self.chamber_d50(ratio) if cd50 is None else cd50
        tag = f"_{lev}" if lev else ""
        v = self.velocity if velocity is None else velocity
        return (f"results/runs/{mode}_r{fmt(ratio)}_c{fmt(cd50)}{tag}_v{fmt(v)}"
                f"_{self.representation if rep is None else rep}"
                f"_{self.step if step is None else step}"
                f"{fmt(self.safety if safety is None else safety)}"
                f"_m{fmt(self.density_scale if mscale is None else mscale)}.h5")

    def seed_run_path(self, mode, ratio, seed, **kw):
        """The run of one packing seed (seed 0: the profile's own packing); from
        chamber.quarter.from_ratio on, the quarter chamber's (lev q, or qsd<k> for seed k)."""
        lev = "" if int(seed) == 0 else f"sd{int(seed)}"
        if sector_for(self.config, ratio) == "quarter":
            lev = "q" + lev
        return self.run_path(mode, ratio, mscale=self.density_scale_at(ratio), lev=lev, **kw)

    def sector_test_runs(self, ratio=None):
        """The quarter-chamber growth runs of chamber.quarter.test_ratios, one per packing seed
        of the point (seeds_at), beside its full runs: the quarter's error where the full
        chamber is affordable, against the seed spread where the point has an ensemble."""
        q = self.config["chamber"].get("quarter") or {}
        return [self.run_path("growth", r, mscale=self.density_scale_at(r),
                              lev="q" if int(k) == 0 else f"qsd{int(k)}")
                for r in q.get("test_ratios", [])
                if ratio is None or float(r) == float(ratio)
                for k in self.seeds_at(r, "growth")]

    def stored(self, path):
        """The committed copy of a run (<a sweep.stored_runs folder>/<its file name>, the
        first folder that holds one) when there is one, else the path itself: a stored run is
        read, never rerun."""
        for folder in self.stored_folders:
            copy_ = os.path.join(folder, os.path.basename(path))
            if os.path.exists(copy_):
                return copy_
        return path

    def stored_bracket(self):
        """The committed twins of stored runs with the other boundary type
        (analysis.stored_bracket: a folder of run files, analysis/bracket.py); [] without."""
        folder = (self.config.get("analysis") or {}).get("stored_bracket")
        if not folder:
            return []
        if not os.path.isdir(folder):
            raise ValueError(f"analysis.stored_bracket: {folder!r} is not a folder (a folder of "
                             "run files with the other boundary type; leave the key out for none)")
        return sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".h5"))

    def stored_bracket_twins(self):
        """The runs the bracket files pair with where the profile's own runs are no longer
        the same scene (``<analysis.stored_bracket>/twins/``: e.g. the side-wall runs of an
        earlier stop rule, kept beside their rigid twins); [] without that subfolder."""
        folder = (self.config.get("analysis") or {}).get("stored_bracket")
        sub = os.path.join(folder, "twins") if folder else None
        if not (sub and os.path.isdir(sub)):
            return []
        return sorted(os.path.join(sub, f) for f in os.listdir(sub) if f.endswith(".h5"))

    def stored_widths(self):
        """Committed runs of one scene at several chamber widths (analysis.stored_widths: a
        folder of run files, or a list of folders, one series each: analysis/width.py);
        [] without."""
        out = []
        for folder in _folders((self.config.get("analysis") or {}).get("stored_widths")):
            if not os.path.isdir(folder):
                raise ValueError(f"analysis.stored_widths: {folder!r} is not a folder (a folder "
                                 "of run files of one scene at several chamber widths, or a "
                                 "list of such folders; leave the key out for none)")
            out += sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".h5"))
        return out

    def stored_steady(self):
        """analysis.stored_steady ({folder: overrides of steady}) checked: every folder is the
        stored_bracket folder or one of stored_widths, else a ValueError naming it (a key that
        judges nothing is a typo, not a choice); its overrides, merged onto ``steady``, make a
        rule (analysis.steady_state.SteadyRule.from_config), else a ValueError naming the
        folder, before the analysis job starts."""
        from ..analysis.steady_state import SteadyRule
        an = self.config.get("analysis") or {}
        over = an.get("stored_steady") or {}
        known = {os.path.normpath(f) for f in _folders(an.get("stored_widths"))}
        if an.get("stored_bracket"):
            known.add(os.path.normpath(an["stored_bracket"]))
        for folder, keys in over.items():
            if os.path.normpath(str(folder)) not in known:
                raise ValueError(f"analysis.stored_steady: {folder!r} is neither "
                                 "analysis.stored_bracket nor one of analysis.stored_widths "
                                 f"({sorted(known)}): it would judge no run")
            try:
                SteadyRule.from_config(dict(self.config.get("steady") or {}, **dict(keys or {})))
            except (TypeError, ValueError) as err:
                raise ValueError(f"analysis.stored_steady[{folder!r}]: {err}") from None
        return {str(k): dict(v or {}) for k, v in over.items()}

    def shadowed(self, path):
        """The copies of a run in the later sweep.stored_runs folders, which a copy in the
        first folder hides (stored() reads the first folder that holds one): a run stored
        under the profile's rule in front of one of an earlier rule, said when it is stored."""
        name = os.path.basename(path)
        return [os.path.join(f, name) for f in self.stored_folders[1:]
                if os.path.exists(os.path.join(f, name))]

    def is_stored(self, path):
        folder = os.path.dirname(os.path.normpath(path))
        return any(folder == os.path.normpath(f) for f in self.stored_folders)

    def sweep_table(self):
        """The sweep's runs as dicts (stage, mode, ratio, seed, path): growth at every sweep
        ratio, push at push_ratios, each over seeds_at(ratio, mode)."""
        sw = self.config["sweep"]
        return [dict(stage=stage, mode=mode, ratio=float(r), seed=k,
                     path=self.stored(self.seed_run_path(mode, r, k)))
                for stage, mode, ratios in (("growth sweep", "growth", sw["ratios"]),
                                            ("push", "push", sw["push_ratios"]))
                for r in ratios for k in self.seeds_at(r, mode)]

    def sweep_runs(self):
        return [e["path"] for e in self.sweep_table()]

    def sensitivity_chamber_runs(self):
        """Fig. 5a: D_chamber = k D_root exactly (no D50 floor), k from
        sensitivity.chamber_per_root."""
        r = self.sens["ratio"]
        return [self.stored(self.run_path("growth", r, k * r, mscale=self.density_scale_at(r)))
                for k in self.sens["chamber_per_root"]]

    def sensitivity_velocity_runs(self):
        return [self.stored(self.run_path("growth", self.sens["ratio"], velocity=v))
                for v in self.sens["velocities"]]

    def point_runs(self, ratio):
        """The sweep's runs at one ratio (every seed, growth and push): one point's target."""
        runs = [e["path"] for e in self.sweep_table() if e["ratio"] == float(ratio)]
        if not runs:
            raise ValueError(f"point r{ratio}: not a ratio of sweep.ratios "
                             f"{self.config['sweep']['ratios']}")
        return runs + [self.stored(p) for p in self.sector_test_runs(ratio)]

    # ---- triaxial tests
    @staticmethod
    def periodic_triaxial_path(grains, porosity, seed=0):
        """results/triaxial/periodic_n<grains>_p<porosity>_s<seed>.h5: the periodic-cell test."""
        return f"results/triaxial/periodic_n{int(grains)}_p{fmt(porosity)}_s{int(seed)}.h5"

    def triaxial_size_runs(self):
        """The triaxial_sizes target's tests: periodic cells (per porosity: sizes and seeds)
        and rigid-wall boxes (sample.porosity) of about the same sizes."""
        ts = self.config.get("triaxial_sizes")
        if not ts:
            return []
        out = []
        for entry in ts["periodic"]:
            if len(entry["grains"]) != len(entry["seeds"]):
                raise ValueError("triaxial_sizes.periodic: grains and seeds must have the same "
                                 "length (packings per size)")
            out += [self.periodic_triaxial_path(n, entry["porosity"], k)
                    for n, m in zip(entry["grains"], entry["seeds"]) for k in range(m)]
        w = ts["walls"]
        if len(w["chamber_per_d50"]) != len(w["seeds"]):
            raise ValueError("triaxial_sizes.walls: chamber_per_d50 and seeds must have the "
                             "same length (packings per box)")
        out += [f"results/triaxial/plain_c{fmt(c)}_seed{k}.h5"
                for c, m in zip(w["chamber_per_d50"], w["seeds"]) for k in range(m)]
        return out

    # ---- speed against error
    def inertial(self, ratio, velocity, scale):
        """The inertial number of a run (scenes/penetration.py inertial_number) at the
        profile's density x scale and pressure."""
        smp = self.checked["sample"]
        return inertial_number(velocity, float(ratio) * self.d50, self.d50,
                               smp["density"] * scale, smp["pressure"])

    def lever_refusal(self, ratio, lever, value, cd50, velocity):
        """Why the speed_vs_error target cannot run a lever setting, or None: mass scaling
        past penetration.inertial_bound, a sphere chain below chain_min_ratio, the active
        zone with servo walls, a refinement radius that reaches the walls."""
        if lever == "density_scale":
            bound = self.checked["penetration"].get("inertial_bound", 0.1)
            i = self.inertial(ratio, velocity, value)
            if i > bound:
                return f"inertial number {i:.3g} > {bound}"
        elif lever == "representation":
            lo = self.sve.get("chain_min_ratio", 1.0)
            if value == "sphere_chain" and ratio < lo:
                # the chain spheres (radius D_root/2) take grain-scale forces with the
                # stiffness 2 Ec R_root: they overlap grains by more than half their radius
                # and the run stops (measured at D_root/D50 = 0.1)
                return (f"D_root/D50 < chain_min_ratio = {lo}: chain spheres overlap grains "
                        f"beyond max_overlap")
        elif lever in LEVER_TOKEN:
            walls = self.config["penetration"].get("walls", "fixed")
            if "active_zone" in lever and walls != "fixed":
                return f"penetration.walls = {walls}: frozen grains do not follow servo walls"
            if "refinement" in lever:
                r_ref = refinement_radius(self.sve["refinement"], ratio, 1.0)  # in D50
                if r_ref >= 0.5 * cd50:
                    return (f"refinement radius {r_ref:.3g} D50 reaches the walls of a "
                            f"{cd50:.4g} D50 chamber")
        return None

    def sve_settings(self):
        """(entries, refused): every run of the speed_vs_error target (dicts ratio, lever,
        value, role, path[, baseline]) and the settings refused (``lever_refusal``)."""
        entries, refused = [], []
        sve = self.sve
        ref = sve["reference"]
        for ratio in sve["ratios"]:
            # the reference and the safety lever: safety x the Gershgorin bound (a
            # guaranteed step), whatever the profile's own kind
            base = dict(velocity=ref["velocity"], rep=ref["representation"],
                        safety=ref["safety"], mscale=ref["density_scale"], step="s")
            cd = self.chamber_d50(ratio)
            entries.append(dict(ratio=ratio, lever="reference", value="", role="reference",
                                path=self.run_path("growth", ratio, cd, **base)))
            entries.append(dict(ratio=ratio, lever="default", value="", role="default",
                                path=self.seed_run_path("growth", ratio, 0)))
            for lever, values in sve["levers"].items():
                for v in values:
                    kw, cdl = dict(base), cd
                    if lever in ("refinement", "active_zone", "refinement+active_zone"):
                        # value: the chamber scale it runs at (1: the profile's chamber); at a
                        # scale != 1 the comparison is with the plain run of the same chamber
                        cdl = v * cd
                    elif lever == "chamber_scale":
                        cdl = v * cd  # the profile's chamber, enlarged (or shrunk) by v
                    why = self.lever_refusal(ratio, lever, v, cdl, kw["velocity"])
                    if why is not None:
                        refused.append(dict(ratio=ratio, lever=lever, value=v, why=why))
                        continue
                    if lever == "safety":
                        kw["safety"] = v
                    elif lever == "spectral":
                        # dt = v x the spectral critical step, followed through the run
                        kw["safety"] = v
                        kw["step"] = "sp"
                    elif lever == "velocity":
                        kw["velocity"] = v
                    elif lever == "density_scale":
                        kw["mscale"] = v
                    elif lever == "representation":
                        kw["rep"] = v
                    elif lever == "seed":
                        kw["lev"] = f"sd{int(v)}"  # another realization of the same packing
                    elif lever in LEVER_TOKEN:
                        kw["lev"] = LEVER_TOKEN[lever]
                        if v != 1.0:
                            # the enlarged chamber at the profile's own settings (4x cheaper
                            # than the reference's), lever off and on: the difference is the
                            # lever's
                            prof = dict(velocity=self.velocity, rep=self.representation,
                                        safety=self.safety, mscale=self.density_scale)
                            plain = self.run_path("growth", ratio, cdl, **prof)
                            entries.append(dict(ratio=ratio, lever="chamber_scale", value=v,
                                                role="lever", path=plain))
                            entries.append(dict(ratio=ratio, lever=lever, value=v,
                                                role="lever", baseline=plain,
                                                path=self.run_path("growth", ratio, cdl,
                                                                   **prof, lev=kw["lev"])))
                            continue
                    elif lever != "chamber_scale":
                        raise ValueError(f"speed_vs_error.levers: unknown lever {lever!r}")
                    entries.append(dict(ratio=ratio, lever=lever, value=v, role="lever",
                                        path=self.run_path("growth", ratio, cdl, **kw)))
        seen, unique = set(), []
        for e in entries:  # a chamber lever may be listed twice
            key = (e["ratio"], e["lever"], str(e["value"]), e["path"])
            if key not in seen:
                seen.add(key)
                unique.append(e)
        return unique, refused

    def point_pieces(self, ratio, into=None):
        """One point's files for the first sweep.stored_runs folder (or into, another of
        them), as groups of (produced file, committed copy) pairs: first the point's table
        (results/points/r<ratio>.md), then per run its run file, job benchmark and log and its
        packing's compaction benchmark and log, each under the stored folder's parent
        (points/, runs/, benchmarks/, logs/)."""
        if not self.stored_runs:
            raise ValueError("sweep.stored_runs is not set: no folder to store a point in")
        folder = self.stored_runs
        if into is not None:
            known = [os.path.normpath(f) for f in self.stored_folders]
            if os.path.normpath(into) not in known:
                raise ValueError(f"{into!r} is not one of sweep.stored_runs "
                                 f"{self.stored_folders}: no folder to store a point in")
            folder = self.stored_folders[known.index(os.path.normpath(into))]
        top = os.path.dirname(os.path.normpath(folder))
        groups = [[(f"results/points/r{fmt(ratio)}.md",
                    os.path.join(top, "points", f"r{fmt(ratio)}.md"))]]
        runs = [self.seed_run_path(e["mode"], e["ratio"], e["seed"])
                for e in self.sweep_table() if e["ratio"] == float(ratio)]
        for run in runs + self.sector_test_runs(ratio):
            stem = os.path.splitext(os.path.basename(run))[0]
            pack = packing_stem(stem)
            group = [(run, os.path.join(folder, os.path.basename(run)))]
            for kind, name in (("benchmarks", f"{stem}.tsv"), ("logs", f"{stem}.log"),
                               ("benchmarks", f"compact_intruder_{pack}.tsv"),
                               ("logs", f"compact_intruder_{pack}.log")):
                group.append((f"results/{kind}/{name}", os.path.join(top, kind, name)))
            groups.append(group)
        return groups

    # ---- the report's speed table
    def all_benchmarks(self):
        """Snakemake benchmark TSVs of every simulation in the main DAG."""
        runs = self.sweep_runs() + self.sensitivity_chamber_runs() + \
            self.sensitivity_velocity_runs()
        if self.sve_in_main:
            runs += [e["path"] for e in self.sve_settings()[0]]
        # a stored run's benchmarks lie beside its folder (<its stored_runs folder>/../
        # benchmarks), when they were committed with it
        names = set()
        for r in runs:
            stem = os.path.splitext(os.path.basename(r))[0]
            pack = packing_stem(stem)
            folder = "results/benchmarks"
            if self.is_stored(r):
                folder = os.path.join(os.path.dirname(os.path.dirname(os.path.normpath(r))),
                                      "benchmarks")
            for n in (f"{folder}/{stem}.tsv", f"{folder}/compact_intruder_{pack}.tsv"):
                if not self.is_stored(r) or os.path.exists(n):
                    names.add(n)
        names = sorted(names, key=lambda n: (os.path.basename(n), n))  # by stage
        cd = fmt(self.config["triaxial"]["chamber_per_d50"])
        names += [f"results/benchmarks/compact_plain_c{cd}.tsv",
                  f"results/benchmarks/triaxial_c{cd}.tsv", "results/benchmarks/numba_warm.tsv"]
        return names
