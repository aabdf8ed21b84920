"""The Numba DEM core: pure kernels (arrays in, arrays out) and the System that drives them.

Modules: contact_law (eqs. 1-4), cell_list (neighbour search), history (springs across
rebuilds), integrator (leapfrog + Cundall damping), walls (rigid box, servo), timestep
(critical step), simulate (the compiled time loop), diagnostics, system.
"""

from .system import ConfigError, ContactLaw, InstabilityError, System, Walls, check_range

__all__ = ["ConfigError", "ContactLaw", "InstabilityError", "System", "Walls", "check_range"]
