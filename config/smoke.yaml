# Smoke profile: the whole DAG on tiny scenes (a few hundred grains), run by CI end to end.
# Numbers from it test the plumbing, not the physics.
# threads 1: the smoke's scenes (a few hundred grains) gain nothing from a second thread,
# so `-j2` runs two jobs at once instead of one (results are identical for 1 and 2
# threads: tests/test_determinism.py)
threads: 1
sample:
  D50: 0.001
  porosity: 0.44
  porosity_tol: 0.05
  stress_tol: 0.02
  unbalanced_tol: 0.02
  compaction: {chunk: 500}
chamber:
  per_root: 1.6
  # 9 D50 (3 D_root at ratio 3): rigid boxes narrower than about 3 D_root cannot hold the
  # intruder's volume (measured in the chamber study, and here at 1.75 and 2.33 D_root)
  per_d50: 9
penetration:
  walls: fixed
  velocity: 1.0
  record_every: 100
  # travel until steady (tested every 5 records), at most 1.2 D_root / 6 D50 (tall boxes:
  # the room below the tip is the travel plus the margin); smoke runs are short, most of
  # them fail the analysis' test, which is what the smoke checks is marked
  max_travel: {per_root: 1.2, per_d50: 6, bottom_margin_root: 0.5, bottom_margin_d50: 2}
  stop: {check_every: 5, min_travel_root: 0.5, min_travel_d50: 3, min_records: 10}
sweep:
  # 2.5, not 4: a rigid box 9 D50 wide is 2.25 D_root at 4, too narrow for the intruder's
  # volume (measured: an overlap passes max_overlap at 55 MPa, as the chamber study's 2-3
  # D_root rigid boxes do)
  ratios: [0.05, 0.1, 0.3, 2.0, 2.5, 3.0]
  push_ratios: [0.1, 3.0]
  seeds: [0, 1]
steady:
  min_travel_root: 1.0
  min_travel_d50: 10
sensitivity:
  ratio: 3.0
  chamber_per_root: [3.0, 3.67]   # D_chamber = 9 and 11 D50 at ratio 3
  velocities: [0.5, 1.0, 4.0]
triaxial:
  chamber_per_d50: 7
  periodic_grains: 300
triaxial_sizes:
  periodic:
    - {porosity: 0.44, grains: [200, 300], seeds: [1, 1]}
  walls: {chamber_per_d50: [6, 7], seeds: [1, 1]}
analysis:
  force_ratios: [0.05, 3.0]
  chamber_study: []
# the chamber study's rules on tiny slabs (`snakemake -j2 chamber_study`, run by .ci/smoke)
chamber_study:
  walls: [fixed, lateral_servo]
  modes: [growth, push]
  # core_stress_min 0.5: the smoke's refined cores hold ~100 grains of a loose packing, so
  # their Love-Weber stress is noisy (measured 71 kPa of 100 in one); the profiles keep 0.75
  refinement: {factor: 1.5, max_scale: 2.0, layers: 3, core_stress_min: 0.5}
  studies:
    - ratio: 3.0
      unit: root
      tip_depth: 1.0
      widths: [3, 4]
      seeds: [0]
      refine_from: 4
      rref: 1.0
      # the series compacted by radius growth (as the default study), the refinement test's
      # packings by the wall servo
      compaction: growth
      refinement_test: {width: 4, rref: [1.0], seeds: [0]}
bench:
  particles: [2000]
  steps: 100
  threads: 2
speed_vs_error:
  in_main: true  # (the default profile leaves it to its own target)
  ratios: [0.1, 3.0]
  reference: {safety: 0.35, velocity: 0.7, density_scale: 1.0, representation: analytic}
  levers:
    safety: [0.8]
    spectral: [0.8]
    velocity: [2.0]
    density_scale: [10.0]
    refinement: [1.0]
    active_zone: [1.0]
    representation: [sphere_chain]
    # 1.3, not the default profile's 2.0: a lever at a chamber scale != 1 against the plain
    # run of that chamber (the analysis' baseline pairing) on the 1.3x packings the
    # chamber_scale lever compacts anyway; the 2x chambers (5,600 grains) were the smoke's
    # four costliest jobs (110, 87, 53, 46 s of its 1,190 job-seconds)
    "refinement+active_zone": [1.3]
  refinement: {per_root: 1.0, per_d50: 2.5, factor: 1.5, max_scale: 2.0, layers: 3, core_stress_min: 0.5}
  active_zone: {per_root: 1.0, per_d50: 2.0, freeze_fraction: 0.01, wake_fraction: 0.03, every: 50}
