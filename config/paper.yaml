# The paper's sizes (Section III): D_chamber = max(20 D_root, 136 D50), 1 m/s, porosity 0.39.
# Millions of grains per packing: a cluster job (workflow/profiles/slurm/); README gives the
# estimated core-hours per stage (rootsweep estimate --config config/paper.yaml).
threads: 32
sample:
  D50: 0.001
  porosity: 0.39
  porosity_tol: 0.01
chamber:
  per_root: 20
  per_d50: 136
penetration:
  walls: fixed
  velocity: 1.0
  depth_fraction: 0.5
  record_every: 500
  safety: 0.5
sweep:
  ratios: [0.03, 0.05, 0.1, 0.17, 0.3, 0.5, 0.9, 1.5, 2.6, 4.5, 6.8, 10.0, 15.0]
  push_ratios: [0.1, 6.8]
sensitivity:
  ratio: 6.8
  chamber_per_root: [10, 15, 20, 25]
  velocities: [0.1, 0.5, 1.0, 2.0, 5.0, 10.0]
triaxial:
  chamber_per_d50: 20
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
    chamber_scale: [0.5]
  refinement: {per_root: 1.0, per_d50: 3.0, factor: 1.5, max_scale: 4.0, layers: 4}
  active_zone: {per_root: 1.5, per_d50: 4.0, freeze_fraction: 0.01, wake_fraction: 0.03, every: 50}
