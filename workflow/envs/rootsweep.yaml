# Software of every rule (used with `snakemake --sdm conda`; the default run uses the
# environment the package is installed in). Pinned: bit-identical trajectories (the bench
# hash, the smoke run files' series) hold for these NumPy / Numba / LLVM versions; the whole
# environment as measured is in requirements.lock (`pip install -r workflow/envs/requirements.lock`).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - numba==0.68.1
      - llvmlite==0.50.0
      - scipy==1.17.1
      - h5py==3.16.0
      - h5netcdf==1.8.3
      - xarray==2026.9.0
      - pandas==3.1.2
      - matplotlib==3.11.2
      - snakemake==9.27.1
      - pyyaml==6.0.5
      - tqdm==4.70.1
      - jsonschema==4.26.0
      - -e ../..
