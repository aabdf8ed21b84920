"""Six axis-aligned rigid frictionless walls, and their servo control.

Walls are numbered 2*axis + side: 0 x-min, 1 x-max, 2 y-min, 3 y-max, 4 z-min, 5 z-max.
``wall_force[w]`` is the force the grains exert on wall w along its outward normal (>= 0).
A wall takes the particle's own radius as the other body (Kn = Ec R_p, Yade's box walls).
"""

import numpy as np
from numba import njit

WALL_NAMES = ("x_min", "x_max", "y_min", "y_max", "z_min", "z_max")

# control modes of a wall
FIXED = 0       # prescribed velocity (zero: fixed)
SERVO = 1       # stress-controlled
ABSENT = 2      # no wall


@njit(cache=True)
def wall_gap(x, r, wall, side):
    """Signed gap between a sphere (coordinate x along the axis, radius r) and a wall."""
    if side == 0:
        return (x - r) - wall
    return wall - (x + r)


@njit(cache=True)
def wall_areas(wall_pos):
    """Area of each wall of the box: the product of the box sides along the other axes."""
    lx = wall_pos[1] - wall_pos[0]
    ly = wall_pos[3] - wall_pos[2]
    lz = wall_pos[5] - wall_pos[4]
    out = np.empty(6)
    out[0] = out[1] = ly * lz
    out[2] = out[3] = lx * lz
    out[4] = out[5] = lx * ly
    return out


@njit(cache=True)
def servo_update(wall_pos, wall_vel, wall_force, wall_stiff, mode, target, gain, max_step, dt):
    """Move the walls one step: servo walls toward their target stress, others by velocity.

    A servo wall moves outward by gain * (F - F_target) / K, K being the summed normal
    stiffness of its contacts (Yade's TriaxialStressController rule); the step is limited
    to max_step (a control limit of the wall speed, reported in the wall velocity).
    """
    areas = wall_areas(wall_pos)
    for w in range(6):
        if mode[w] == SERVO:
            f_target = target[w] * areas[w]
            if wall_stiff[w] > 0.0:
                step = gain * (wall_force[w] - f_target) / wall_stiff[w]
            else:
                step = -max_step if f_target > 0.0 else 0.0
            if step > max_step:
                step = max_step
            elif step < -max_step:
                step = -max_step
            # outward is -axis for the min wall, +axis for the max wall
            if w % 2 == 0:
                wall_vel[w] = -step / dt
            else:
                wall_vel[w] = step / dt
        if mode[w] != ABSENT:
            wall_pos[w] += wall_vel[w] * dt
