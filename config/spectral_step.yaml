# The default profile with the spectral time step (issue 14), as an overlay:
#   snakemake -j2 --configfile config/spectral_step.yaml
# dt = 0.8 x 2 / sqrt(lambda_max) of the contact network in compaction, triaxial test and
# penetration (dem/spectrum.py), against 0.5 x the Gershgorin bound (penetration) and
# 0.5 x the a priori bound (compaction, and the triaxial test that inherits its dt).
# Its results go to results/ like the default's: run it in a separate clone to compare.
sample:
  time_step: spectral
  safety: 0.8
  triaxial: {time_step: spectral, safety: 0.8}
penetration:
  time_step: spectral
  safety: 0.8
