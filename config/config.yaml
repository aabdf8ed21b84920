# Default profile (`snakemake -j2`): the whole study at reduced sizes, under 45 minutes on
# 2 cores. D50 = 1 mm; D_chamber = max(1.8 D_root, 10 D50) (paper: max(20 D_root, 136 D50)),
# so 1,000 to 16,000 grains per packing; porosity 0.41 (the paper's 0.39 is not reachable in
# chambers this small: walls and the intruder loosen the grains next to them).
threads: 2
sample:
  D50: 0.001
  porosity: 0.41
  porosity_tol: 0.03
chamber:
  per_root: 1.8
  per_d50: 10
penetration:
  # rigid walls as in the paper. (Servo walls at 100 kPa let the soil of so small a chamber
  # escape: 0.77 MPa at D_root/D50 = 6.8 against ~20 MPa with fixed walls; at 1.5 D_root the
  # fixed walls jammed the grains beside a D_root = 10 D50 tip, hence 1.8 D_root.)
  walls: fixed
  # the 10 m/s run of the velocity sensitivity (dynamic regime) presses grains by up to
  # 0.5 R against the fixed walls of this small chamber; 0.75 R is still far from a blow-up
  max_overlap: 0.75
  velocity: 1.0
  depth_fraction: 0.5
  record_every: 100
  safety: 0.5
sweep:
  ratios: [0.03, 0.05, 0.1, 0.17, 0.3, 0.5, 0.9, 1.5, 2.6, 4.5, 6.8, 10.0, 15.0]
  push_ratios: [0.1, 6.8]
sensitivity:
  ratio: 6.8
  chamber_per_root: [1.8, 2.2, 2.6]
  velocities: [0.1, 0.3, 1.0, 3.0, 10.0]
triaxial:
  chamber_per_d50: 12
analysis:
  force_ratios: [0.03, 6.8]
speed_vs_error:
  ratios: [0.1, 6.8]
  chain_min_ratio: 1.0
  reference: {safety: 0.25, velocity: 0.5, density_scale: 1.0, representation: analytic}
  levers:
    safety: [0.5, 0.8]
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
