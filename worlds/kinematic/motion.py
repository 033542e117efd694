"""Compiled motion of one batch entry: differential drive, contacts, pushing, carrying.

The drive is the pybullet engine's, exactly: each control step the wheel commands
become a world-frame velocity along the heading the robot had at the start of the
step and a yaw rate (pybullet servos its planar joints to those velocities, reached
within the first physics step — measured: a free-space open-loop trajectory matches
this Euler update to 1e-17 m). Contacts are resolved geometrically, in substeps short
enough that nothing can tunnel (``layout._substeps``):

1. every robot moves by its substep; a wall or obstacle it overlaps pushes it out
   along the contact normal — only the normal part of the motion is lost, so a robot
   pressed obliquely against a wall slides along it (pybullet's frictionless body does
   the same);
2. two overlapping robots are pushed apart by half the overlap each: they block each
   other, as two equal servos pushing head-on;
3. a robot overlapping a movable object pushes the object out of its way; if walls or
   other objects stop the object, the robot is pushed back instead;
4. after a few such passes, a robot still overlapping anything solid returns to where
   it was before the substep (heading kept: a disc turns freely), which makes
   penetration impossible whatever the speed.

Simplifications against pybullet (stated in the report): objects do not push other
objects (an object wedged against another stops the robot), objects have no inertia
or friction (they move only as far as they are pushed), and a carried object is held
exactly at the gripper, knocked out only when a solid blocks it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.worlds.kinematic.geometry import gap, near, overlaps_z
from evosub.worlds.kinematic.layout import (
    RAXIS,
    RLIFT,
    RLINE,
    RRAD,
    RREACH,
    RSPEED,
    RZHI,
    RZLO,
    SHX,
    SX,
    SY,
    SZHI,
    SZLO,
)

PASSES = 4  # resolution passes per substep (most substeps need none: nothing touches)
INSIDE = 1e-9  # m: overlap that counts as penetration (rounding of a push-out is 1e-17)
ARM_DOWN = 0.95  # as robots.gripper
KNOCKED_OUT = 0.012  # as robots.gripper: a carried object this far from its grip is lost
HELD, SEEN, GRASPED, RELEASED = range(4)  # int gripper state columns
ARM, FINGERS, ARM_T, FINGERS_T, HOLD_Z = range(5)  # float gripper state columns


@njit(cache=True, error_model="numpy", inline="always")
def raised(arm: float) -> float:
    """How far up the arm is (``robots.gripper.raised``)."""
    return min(max((ARM_DOWN - arm) / ARM_DOWN, 0.0), 1.0)


@njit(cache=True, error_model="numpy")
def push_out(sol: np.ndarray, lo: int, hi: int, skip: int, x: float, y: float, r: float,
             z_lo: float, z_hi: float) -> tuple[float, float, bool]:
    """Push a disc out of solids ``lo..hi`` (but ``skip``) its height overlaps; one pass."""
    pushed = False
    for i in range(lo, hi):
        if i == skip or not overlaps_z(sol, i, z_lo, z_hi) or not near(sol, i, x, y, r):
            continue
        d, nx, ny = gap(sol, i, x, y)
        if d < r - INSIDE:
            x += (r - d) * nx
            y += (r - d) * ny
            pushed = True
    return x, y, pushed


@njit(cache=True, error_model="numpy")
def clearance(sol: np.ndarray, n: int, skip_a: int, skip_b: int, x: float, y: float,
              r: float, z_lo: float, z_hi: float, reach: float) -> float:
    """The smallest rim-to-surface gap from a disc to the solids (``reach`` if none is near)."""
    best = reach
    for i in range(n):
        if i == skip_a or i == skip_b or not overlaps_z(sol, i, z_lo, z_hi):
            continue
        if near(sol, i, x, y, r + reach):
            d, _, _ = gap(sol, i, x, y)
            best = min(best, d - r)
    return best


@njit(cache=True, error_model="numpy")
def settle_object(sol: np.ndarray, n_fixed: int, o0: int, n_obj: int, row: int) -> None:
    """Push the object in ``row`` out of the fixed solids and the other objects."""
    r, z_lo, z_hi = sol[row, SHX], sol[row, SZLO], sol[row, SZHI]
    x, y = sol[row, SX], sol[row, SY]
    for _ in range(2):
        x, y, a = push_out(sol, 0, n_fixed, -1, x, y, r, z_lo, z_hi)
        x, y, b = push_out(sol, o0, o0 + n_obj, row, x, y, r, z_lo, z_hi)
        if not (a or b):
            break
    sol[row, SX], sol[row, SY] = x, y


@njit(cache=True, error_model="numpy", inline="always")
def move_entry(sol: np.ndarray, n_fixed: int, n_obj: int, heading: np.ndarray, p: int,
               wheels: np.ndarray, grip_all: np.ndarray, gripi_all: np.ndarray,
               robots: np.ndarray, scratch: np.ndarray, busy: np.ndarray, cache: np.ndarray,
               control_dt: float, substeps: int, limit: float) -> None:
    """Advance entry ``p``'s robots (rows after the objects) by one control step.

    ``scratch`` is ``(robots, 5)``; ``cache[p, k]`` holds robot ``k``'s cos and sin of
    its heading and whether anything is near (see ``kernel.advance``).
    """
    n = heading.shape[0]
    o0, r0 = n_fixed, n_fixed + n_obj
    dt = control_dt / substeps
    # Broad phase (worked out by the last sensing, from these very positions): a robot
    # with nothing within twice the longest travel of a step — its own and another
    # robot's — cannot touch anything this step and skips the contacts. The heading's
    # cosine and sine are the sensing's too.
    for k in range(n):
        busy[k] = cache[p, k, 2] != 0.0
        s0, s1 = wheels[p, k, 0] * robots[k, RSPEED], wheels[p, k, 1] * robots[k, RSPEED]
        forward = 0.5 * (s0 + s1)
        scratch[k, 0] = forward * cache[p, k, 0]
        scratch[k, 1] = forward * cache[p, k, 1]
        scratch[k, 2] = 0.0 if robots[k, RLINE] else (s1 - s0) / robots[k, RAXIS]
    if not busy.any():  # free space: one straight move, as the substeps would add up to
        for k in range(n):
            sol[r0 + k, SX] += scratch[k, 0] * control_dt
            sol[r0 + k, SY] += scratch[k, 1] * control_dt
            heading[k] += scratch[k, 2] * control_dt
        return
    grip, gripi = grip_all[p], gripi_all[p]
    for _ in range(substeps):
        for k in range(n):
            scratch[k, 3], scratch[k, 4] = sol[r0 + k, SX], sol[r0 + k, SY]
            sol[r0 + k, SX] += scratch[k, 0] * dt
            sol[r0 + k, SY] += scratch[k, 1] * dt
            heading[k] += scratch[k, 2] * dt
        unresolved = False
        for _p in range(PASSES):
            unresolved = False
            for k in range(n):
                if busy[k]:
                    unresolved |= _resolve(sol, n_fixed, o0, n_obj, r0, n, k,
                                           gripi[k, HELD], robots)
            if not unresolved:
                break
        if unresolved:
            _undo_penetrating(sol, r0 + n, o0, r0, n, scratch, robots, gripi)
        if n_obj:
            _carry(sol, n_fixed, o0, n_obj, r0, heading, grip, gripi, robots, limit)


@njit(cache=True, error_model="numpy")
def _resolve(sol: np.ndarray, n_fixed: int, o0: int, n_obj: int, r0: int, n: int, k: int,
             held: int, robots: np.ndarray) -> bool:
    """One pass of robot ``k``'s contacts: walls, other robots, objects; whether any."""
    row = r0 + k
    r, z_lo, z_hi = robots[k, RRAD], robots[k, RZLO], robots[k, RZHI]
    x, y, touched = push_out(sol, 0, n_fixed, -1, sol[row, SX], sol[row, SY], r, z_lo, z_hi)
    for q in range(k + 1, n):
        qr = r0 + q
        ex, ey = x - sol[qr, SX], y - sol[qr, SY]
        d = math.sqrt(ex * ex + ey * ey)
        over = r + sol[qr, SHX] - d
        if over > INSIDE and d > 1e-15:  # equal servos pushing: each gives half
            touched = True
            ux, uy = 0.5 * over * ex / d, 0.5 * over * ey / d
            x, y = x + ux, y + uy
            sol[qr, SX] -= ux
            sol[qr, SY] -= uy
    for j in range(n_obj):
        orow = o0 + j
        if j == held or not overlaps_z(sol, orow, z_lo, z_hi) or not near(sol, orow, x, y, r):
            continue
        d, nx, ny = gap(sol, orow, x, y)
        if d < r - INSIDE:  # push the object ahead, then let walls and objects stop it
            touched = True
            sol[orow, SX] -= (r - d) * nx
            sol[orow, SY] -= (r - d) * ny
            settle_object(sol, n_fixed, o0, n_obj, orow)
            d, nx, ny = gap(sol, orow, x, y)
            if d < r - INSIDE:  # wedged: the robot gives way
                x += (r - d) * nx
                y += (r - d) * ny
    sol[row, SX], sol[row, SY] = x, y
    return touched


@njit(cache=True, error_model="numpy")
def _undo_penetrating(sol: np.ndarray, n: int, o0: int, r0: int, n_robots: int,
                      scratch: np.ndarray, robots: np.ndarray, gripi: np.ndarray) -> None:
    """Return robots still inside something to their last position (until none is)."""
    for _ in range(n_robots + 1):
        changed = False
        for k in range(n_robots):
            row = r0 + k
            x, y = sol[row, SX], sol[row, SY]
            if x == scratch[k, 3] and y == scratch[k, 4]:
                continue
            held = gripi[k, HELD]
            skip = o0 + held if held >= 0 else -1
            if clearance(sol, n, row, skip, x, y, robots[k, RRAD], robots[k, RZLO],
                         robots[k, RZHI], 1.0) < -INSIDE:
                sol[row, SX], sol[row, SY] = scratch[k, 3], scratch[k, 4]
                changed = True
        if not changed:
            return


@njit(cache=True, error_model="numpy")
def _carry(sol: np.ndarray, n_fixed: int, o0: int, n_obj: int, r0: int, heading: np.ndarray,
           grip: np.ndarray, gripi: np.ndarray, robots: np.ndarray, limit: float) -> None:
    """Held objects follow their gripper; one a solid blocks is knocked out and dropped."""
    for k in range(heading.shape[0]):
        j = gripi[k, HELD]
        if j < 0:
            continue
        row = o0 + j
        reach = robots[k, RRAD] + robots[k, RREACH]
        gx = sol[r0 + k, SX] + reach * math.cos(heading[k])
        gy = sol[r0 + k, SY] + reach * math.sin(heading[k])
        half = 0.5 * (sol[row, SZHI] - sol[row, SZLO])
        z = grip[k, HOLD_Z] + raised(grip[k, ARM]) * robots[k, RLIFT]
        sol[row, SZLO], sol[row, SZHI] = z - half, z + half
        # Slide it there in short moves, so a wall between stops it rather than being
        # jumped (the gripper reaches 18 mm beyond the rim: past a 10 mm wall's far face).
        ox, oy = sol[row, SX], sol[row, SY]
        moves = max(1, int(math.ceil(math.hypot(gx - ox, gy - oy) / limit)))
        for _m in range(moves):
            sol[row, SX] += (gx - ox) / moves
            sol[row, SY] += (gy - oy) / moves
            settle_object(sol, n_fixed, o0, n_obj, row)
        if math.hypot(sol[row, SX] - gx, sol[row, SY] - gy) > KNOCKED_OUT:
            drop(sol, n_fixed, o0, n_obj, k, gripi)
            gripi[k, RELEASED] = 1


@njit(cache=True, error_model="numpy")
def drop(sol: np.ndarray, n_fixed: int, o0: int, n_obj: int, k: int, gripi: np.ndarray) -> None:
    """Let go: the object rests upright on the floor below where it was (``GripperBank``)."""
    row = o0 + gripi[k, HELD]
    sol[row, SZHI] -= sol[row, SZLO]
    sol[row, SZLO] = 0.0
    settle_object(sol, n_fixed, o0, n_obj, row)
    gripi[k, HELD] = -1
