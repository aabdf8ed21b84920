"""Kick-drift leapfrog integration (v at half steps, x at whole steps) with Cundall's
non-viscous local damping."""

from numba import njit


@njit(cache=True)
def damp(acc, vel, dt, damping):
    """Cundall local damping of one degree of freedom (Yade's NewtonIntegrator form).

    The acceleration is reduced by the factor (1 - damping * sign(a * v)), v being the
    velocity at the current time estimated from the half-step velocity.
    """
    if damping == 0.0:
        return acc
    p = acc * (vel + 0.5 * dt * acc)
    if p > 0.0:
        return acc * (1.0 - damping)
    if p < 0.0:
        return acc * (1.0 + damping)
    return acc


@njit(cache=True)
def kick_drift(x, v, force, inv_mass, dt, damping):
    """One leapfrog step of one degree of freedom: v(t+dt/2), x(t+dt)."""
    a = damp(force * inv_mass, v, dt, damping)
    v = v + dt * a
    return x + dt * v, v
