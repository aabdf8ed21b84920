"""The Numba DEM core: pure kernels (arrays in, arrays out) and the System that drives them.

Modules: contact_law (eqs. 1-4), cell_list (neighbour search), history (springs across
rebuilds), integrator (leapfrog + Cundall damping), walls (rigid box, servo), timestep
(critical step), the intruder's shapes (surface_contact, intruder_contact: the analytic body
and the dispatch, chain_contact: the sphere chain), simulate (the compiled time loop),
diagnostics, system.
"""

from .. import configure_numba

configure_numba()  # before any kernel below is decorated (its cache folder, threading layer)

from .system import (ConfigError, ContactLaw, InstabilityError, System,  # noqa: E402
                     Walls, check_range)

__all__ = ["ConfigError", "ContactLaw", "InstabilityError", "System", "Walls", "check_range"]
