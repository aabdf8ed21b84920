"""Scenes: assemble the DEM core into the paper's experiments (sample, triaxial, penetration)."""
