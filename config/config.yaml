# Default profile (`snakemake -j2`): the whole study at reduced sizes, within 60 minutes on
# 2 cores, every run travelling until its pressure is steady. D50 = 1 mm;
# D_chamber = max(1.8 D_root, 10 D50) wide (paper: max(20 D_root, 136 D50)), tall enough for
# the travel; porosity 0.41 (the paper's 0.39 is not reachable in chambers this small: walls
# and the intruder loosen the grains next to them).
threads: 2
sample:
  D50: 0.001
  porosity: 0.41
  porosity_tol: 0.03
  # dt = 0.8 x 2 / sqrt(lambda_max) of the contact network (dem/spectrum.py), re-solved as
  # it changes; config/gershgorin_step.yaml restores the guaranteed 0.5 x Gershgorin bound
  time_step: spectral
  safety: 0.8
  triaxial: {time_step: spectral, safety: 0.8}
chamber:
  per_root: 1.8
  per_d50: 10
penetration:
  # Constant-stress side walls at the sample pressure, base and top fixed (BC1-like). A
  # chamber of six rigid walls this small never reaches a steady pressure: the intruder's
  # volume compresses the whole box (measured at D_root/D50 = 6.8, growth: in a 1.8 D_root
  # box the side walls climb to 5 MPa and the tip pressure to 53 MPa by 1.6 D_root of
  # travel, still rising; in a 3 D_root box to 1 MPa and 21 MPa by 0.6 D_root, rising),
  # while side walls held at 100 kPa give a plateau from 0.3 D_root on (1.5-1.7 MPa).
  # BC1 in a small chamber under-predicts the free-field resistance: a lower bound (README).
  walls: lateral_servo
  velocity: 1.0
  record_every: 100
  time_step: spectral
  safety: 0.8
  max_overlap: 0.75
  # travel until steady, at most 2 D_root (D_root/D50 >= 1) or 30 D50 (below: room for a
  # 15 D50 window after a transient of up to 15 D50), with
  # 0.75 D_root / 3 D50 of soil left below the tip; the box is tall enough for it
  max_travel: {per_root: 2.0, per_d50: 30.0, bottom_margin_root: 0.75, bottom_margin_d50: 3.0}
  # windows of 15 D50 below D_root/D50 = 1: from 15 D50 of travel on the packings differ
  # by about 25 % of the mean, at 10 D50 by 60 % (benchmarks/README.md, seeds against travel)
  stop: {check_every: 10, min_travel_d50: 15.0}
sweep:
  ratios: [0.03, 0.1, 0.3, 0.5, 1.5, 2.6, 4.5, 6.8, 10.0]
  push_ratios: [0.1, 6.8]
  # below D_root/D50 = 1 a point is the mean over three packings
  seeds: [0, 1, 2]
  # no mass scaling: with side walls at 100 kPa, x4 at D_root/D50 = 6.8 (I = 0.048) gave
  # +14 % over the unscaled run (I = 0.024), and 3 m/s (I = 0.072) +30 % (sweep.inertial_target
  # would turn it on)
steady:
  min_travel_root: 1.0
  min_travel_d50: 15.0
  alpha: 0.05
  trend_tol: 0.05
sensitivity:
  ratio: 6.8
  chamber_per_root: [1.8, 2.4, 3.0]
  velocities: [0.3, 1.0, 3.0]
triaxial:
  chamber_per_d50: 12
  # the pile-theory line's friction angle: a periodic cell (no walls) of this many grains
  # at the sample's porosity (README, "The soil's friction angle")
  periodic_grains: 8000
# `snakemake -j2 triaxial_sizes` (its own target, about 60 minutes on 2 cores): the
# friction angle against sample size; rigid boxes of 12.5 / 19.8 / 31.4 D50 hold about
# 2,000 / 8,000 / 32,000 grains at porosity 0.41
triaxial_sizes:
  periodic:
    - {porosity: 0.39, grains: [2000, 8000, 32000], seeds: [3, 2, 1]}
    - {porosity: 0.41, grains: [2000, 8000], seeds: [3, 1]}
  walls: {chamber_per_d50: [12.5, 19.8, 31.4], seeds: [3, 2, 1]}
# `snakemake -j2 chamber_study` (its own target): the chamber-width convergence, growth and
# push, rigid walls (fixed, BC3-like) against side walls at the sample pressure
# (lateral_servo, BC1-like), in slabs of one height (the tip tip_depth below the top, the
# travel and its margin below it), the wide chambers refined (README, "Chamber convergence")
chamber_study:
  walls: [fixed, lateral_servo]
  modes: [growth, push]
  # the coarse shells of a refined packing (scenes/refinement.py); R_ref is the study's rref
  refinement: {factor: 1.5, max_scale: 3.0, layers: 4}
  studies:
    - ratio: 6.8
      unit: root          # widths, tip_depth and rref in D_root
      tip_depth: 1.5
      # every packing compacted by radius growth (compacted by the wall servo, a refined
      # 10 D_root slab's core carried 8.9 kPa of 100: the coarse shells arched over it; by
      # growth 88 kPa); 2 and 3 D_root unrefined, from 5 D_root on refined with R_ref =
      # 1 D_root (the cheapest R_ref inside the seed spread at 5 D_root)
      widths: [2, 3, 5, 10, 20]
      seeds: [0]
      refine_from: 5
      rref: 1
      compaction: growth
      # the same runs on wall-servo packings at these widths (the protocol's share)
      protocol_widths: [2, 3, 5]
      # the base's share: at 10 and 20 D_root the same growth runs with 3 D_root of soil
      # left below the tip at the end of the travel instead of penetration.max_travel's 0.75
      # and the slab-height series at 20 D_root: 6 D_root below the tip (76,000 grains)
      vertical_test:
        - {widths: [10, 20], bottom: 3, modes: [growth]}
        - {widths: [20], bottom: [6], modes: [growth]}
      # the refinement error: R_ref against the unrefined packing at one width (growth,
      # both walls, wall-servo packings), the unrefined packings' seeds for the spread
      refinement_test: {width: 5, rref: [1, 1.5], seeds: [0, 1]}
      # measured: in rigid boxes 2 and 3 D_root wide the intruder's volume compresses the
      # slab until an overlap passes max_overlap (growth: 78 MPa with the tip 1.77 D_root
      # above the base, 62 MPa at 1.24 D_root): no result (the runs stop with the error)
      refused:
        - {walls: fixed, width: 2, why: "overlap > penetration.max_overlap (0.75) at 78 MPa (growth, tip 1.77 D_root above the base): the rigid box cannot hold the intruder's volume (measured on the wall-servo packing)"}
        - {walls: fixed, width: 3, why: "overlap > penetration.max_overlap (0.75) at 62 MPa (growth, tip 1.24 D_root above the base): the rigid box cannot hold the intruder's volume (measured on the wall-servo packing)"}
    - ratio: 0.1
      unit: d50           # widths, tip_depth and rref in D50
      tip_depth: 5
      # 10 and 20 D50 unrefined, 40 and the paper's 136 D50 refined with R_ref = 5 D50
      # (R_ref >= D_root / 2 + 2 D50 always), every packing compacted by radius growth
      widths: [10, 20, 40, 136]
      seeds: [0]
      refine_from: 40
      rref: 5
      compaction: growth
      # the refinement error at 20 D50: R_ref = 5 D50 against two unrefined packings, all
      # compacted by growth (the series' protocol)
      refinement_test: {width: 20, rref: [5], seeds: [0, 1], compaction: growth}
      # the seed ensemble: a second packing of the series' kind (growth, side walls) at 10,
      # 40 and 136 D50 (20 D50's is the refinement test's unrefined seed 1), so that each
      # width carries the packing spread (analysis.chamber.ensemble_test; 136 D50: 16.5 min a
      # packing with its run on 2 cores)
      ensemble: {seeds: [1], modes: [growth], walls: [lateral_servo], widths: [10, 20, 40, 136]}
analysis:
  force_ratios: [0.03, 6.8]
  # Fig. 5 (a) and (c) and the report draw on the stored chamber studies (`snakemake -j2
  # chamber_study`)
  chamber_study: ["docs/reproduction/chamber/analysis_ratio~6.8.h5",
                  "docs/reproduction/chamber/analysis_ratio~0.1.h5"]
speed_vs_error:
  # its own target (`snakemake -j2 speed_vs_error`, about 40 minutes): the main job's
  # 60 minutes go to steady runs
  in_main: false
  ratios: [0.1, 6.8]
  chain_min_ratio: 1.0
  reference: {safety: 0.25, velocity: 0.5, density_scale: 1.0, representation: analytic}
  levers:
    safety: [0.5, 0.8]
    spectral: [0.8]
    velocity: [1.0, 2.0, 4.0]
    density_scale: [4.0, 16.0]
    representation: [sphere_chain]
    chamber_scale: [1.3]
    seed: [2]
    # value: the chamber scale the lever runs at (x the profile's chamber); at 2 it is
    # compared with the plain run of the 2x chamber (a step towards the paper's sizes)
    refinement: [1.0, 2.0]
    active_zone: [1.0, 2.0]
    "refinement+active_zone": [2.0]
  refinement: {per_root: 1.0, per_d50: 3.0, factor: 1.5, max_scale: 3.0, layers: 4}
  active_zone: {per_root: 1.5, per_d50: 4.0, freeze_fraction: 0.01, wake_fraction: 0.03, every: 50}
bench:
  particles: [20000, 50000]
  steps: 500
  threads: 2
