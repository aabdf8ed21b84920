# Agreement test (a): a plain packing of about 2,000 grains, compacted by rootsweep itself.
sample:
  D50: 0.001
  D_chamber: 0.0123
  porosity: 0.44
  porosity_tol: 0.05
  stress_tol: 0.02
  unbalanced_tol: 0.02
