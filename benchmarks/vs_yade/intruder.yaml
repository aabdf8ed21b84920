# Agreement test (b): a packing of about 1,700 grains compacted around an intruder of
# D_root = 4 D50 (tip at the chamber centre, shaft up through the top wall).
sample:
  D50: 0.001
  D_chamber: 0.012
  porosity: 0.44
  porosity_tol: 0.05
  stress_tol: 0.02
  unbalanced_tol: 0.02
  intruder: {ratio: 4.0}
penetration:
  mode: push
  representation: sphere_chain
  walls: fixed
  velocity: 1.0
  max_overlap: 0.75
