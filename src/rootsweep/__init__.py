"""rootsweep: DEM study of root-like growth versus pushing in dry granular soil."""

__version__ = "0.1.0"
