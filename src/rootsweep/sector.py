"""The part of the chamber a scene simulates (sample.sector): the whole, or the quarter
x >= 0, y >= 0 about the intruder axis, whose x_min and y_min walls are the symmetry planes
(scenes/sample.py sector_fraction explains the physics). One table for the scenes and the
analysis: a quarter's forces are a quarter of the body's."""

from .dem.system import ConfigError

SECTORS = {"full": 1.0, "quarter": 0.25}


def sector_fraction(sector):
    """The simulated fraction of the chamber (and of the intruder) for a sample.sector value."""
    if sector not in SECTORS:
        raise ConfigError(f"sample.sector = {sector!r}: allowed "
                          f"{', '.join(repr(k) for k in SECTORS)}")
    return SECTORS[sector]
