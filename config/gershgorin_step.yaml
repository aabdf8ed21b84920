# The default profile with the previous, guaranteed time step, as an overlay (the "before"
# of issue 14):  snakemake -j2 --configfile config/gershgorin_step.yaml
# dt = 0.5 x the Gershgorin bound (penetration) and 0.5 x the a priori bound (compaction, and
# the triaxial test that inherits its dt), against the default's 0.8 x 2 / sqrt(lambda_max)
# of the contact network (dem/spectrum.py). Its results go to results/ like the default's:
# run it in a separate clone to compare.
sample:
  time_step: gershgorin
  safety: 0.5
  triaxial: {time_step: null}
penetration:
  time_step: gershgorin
  safety: 0.5
