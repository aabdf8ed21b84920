# Default profile (`snakemake -j2`). Later issues add the soil sample, penetration sweep,
# analysis and figure sections.
bench:
  particles: [20000, 50000]
  steps: 500
  threads: 2
