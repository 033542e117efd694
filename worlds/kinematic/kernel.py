"""The one compiled call per control step: act, move, drain, sense — for the whole batch.

The order within an entry is ``World.step``'s: the gripper moves toward its targets
(grasping what the barrier saw after the last step, releasing when the fingers open),
the robots move, the battery drains or charges with the commands just applied and the
charger the robot stood on, and then every sensor is read and the noise added — from
the entry's own PCG64 stream, in the pybullet engine's order (all IR, all light, all
floor, then each camera), so the same seed gives the same noise values.

Numba's on-disk cache does not notice edits to the helper modules this one calls; after
changing ``geometry``, ``motion`` or ``sensing``, delete ``worlds/kinematic/__pycache__``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.worlds.kinematic.layout import (
    RARMT,
    RCAM,
    RCHARGE,
    RDRAIN,
    RFINT,
    RGRIP,
    RSLOPE,
    RSPEED,
    RSTILL,
    SX,
    SY,
    SZHI,
    SZLO,
    ZCHARGER,
    ZCIRCLE,
    ZEX,
    ZEY,
    ZFLOOR,
    ZX,
    ZY,
)
from evosub.worlds.kinematic.motion import (
    ARM,
    ARM_DOWN,
    ARM_T,
    FINGERS,
    FINGERS_T,
    GRASPED,
    HELD,
    HOLD_Z,
    RELEASED,
    SEEN,
    drop,
    move_entry,
)
from evosub.worlds.kinematic.rng import noisy
from evosub.worlds.kinematic.sensing import sense_robot

CLOSED = 0.95  # as robots.gripper
OPEN = 0.5
CONTACT = 0.00085  # m: pybullet reports a contact from a gap of 0.8 mm (measured; not 0.9)


@njit(cache=True, error_model="numpy", inline="always")
def _toward(value: float, target: float, step: float) -> float:
    return value + min(max(target - value, -step), step)


@njit(cache=True, error_model="numpy")
def _gripper(sol: np.ndarray, n_fixed: int, n_obj: int, grip: np.ndarray, gripi: np.ndarray,
             robots: np.ndarray, dt: float) -> None:
    """``GripperBank.advance`` for one entry: move, release on opening, grasp on closing."""
    for k in range(grip.shape[0]):
        gripi[k, GRASPED] = 0
        gripi[k, RELEASED] = 0
        if not robots[k, RGRIP]:
            continue
        grip[k, ARM] = _toward(grip[k, ARM], grip[k, ARM_T], dt / robots[k, RARMT])
        grip[k, FINGERS] = _toward(grip[k, FINGERS], grip[k, FINGERS_T], dt / robots[k, RFINT])
        holding = gripi[k, HELD] >= 0
        if holding and grip[k, FINGERS] < OPEN:
            gripi[k, RELEASED] = 1
            drop(sol, n_fixed, n_fixed, n_obj, k, gripi)
        elif (not holding and grip[k, ARM] >= ARM_DOWN and grip[k, FINGERS] >= CLOSED
              and gripi[k, SEEN] >= 0):
            gripi[k, GRASPED] = 1
            gripi[k, HELD] = gripi[k, SEEN]
            row = n_fixed + gripi[k, SEEN]
            grip[k, HOLD_Z] = 0.5 * (sol[row, SZLO] + sol[row, SZHI])


@njit(cache=True, error_model="numpy")
def _zones(x: float, y: float, p: int, k: int, enabled: np.ndarray, zones: np.ndarray,
           inside: np.ndarray) -> tuple[float, bool]:
    """``ZoneTable.inside`` for one robot; the floor reading and whether on a charger."""
    floor, charger = 0.0, False
    for z in range(zones.shape[0]):
        dx, dy = x - zones[z, ZX], y - zones[z, ZY]
        if zones[z, ZCIRCLE]:
            hit = dx**2 + dy**2 <= zones[z, ZEX] ** 2
        else:
            hit = abs(dx) <= zones[z, ZEX] and abs(dy) <= zones[z, ZEY]
        hit = hit and enabled[p, z]
        inside[p, k, z] = hit
        if hit:
            floor = max(floor, zones[z, ZFLOOR])
            charger = charger or zones[z, ZCHARGER] != 0.0
    return floor, charger


@njit(cache=True, error_model="numpy")
def advance(
    move: bool, active: np.ndarray, wheels: np.ndarray, pose: np.ndarray, battery: np.ndarray,
    on_charger: np.ndarray, objs: np.ndarray, grip: np.ndarray, gripi: np.ndarray,
    zone_on: np.ndarray, rng: np.ndarray, cache: np.ndarray, solids: np.ndarray, n_fixed: int,
    robots: np.ndarray, ir_ends: np.ndarray, ir_table: np.ndarray, sensor_axes: np.ndarray,
    cam_angles: np.ndarray,
    cam_ends: np.ndarray, cam_bounds: np.ndarray, lights: np.ndarray, zones: np.ndarray,
    control_dt: float, substeps: int, limit: float, noise: float,
    ir: np.ndarray, light: np.ndarray, floor: np.ndarray, camera: np.ndarray,
    barrier: np.ndarray, gstate: np.ndarray, collision: np.ndarray, inside: np.ndarray,
) -> None:
    """One control step of every entry (``move``), or only the sensing (a reset).

    Entries whose ``active`` is false are skipped altogether (nothing of theirs is read or
    written: the caller keeps their old readings) — a meeting whose outcome is settled.

    ``wheels`` (a copy of the commands) is made into the commands applied, in place.
    ``cache[p, k]`` carries from one call to the next the cosine and sine of each
    robot's heading and whether anything is near it (the motion's broad phase).

    ``solids`` is the layout's table; the kernel works on a copy whose movable rows
    (objects, then robots) it loads from and stores back to ``objs`` and ``pose``.
    """
    n_robots, n_obj = pose.shape[1], objs.shape[1]
    sol = solids.copy()
    r0 = n_fixed + n_obj
    rows = np.empty(sol.shape[0], np.int64)
    fr = np.empty(ir_ends.shape[2])
    lit = np.empty(lights.shape[0], np.bool_)
    scratch = np.empty((n_robots, 5))
    margin = 2.0 * control_dt * robots[:, RSPEED].max() + 1e-3
    heading = np.empty(n_robots)
    busy = np.empty(n_robots, np.bool_)
    has_gripper = robots[:, RGRIP].any()
    for p in range(pose.shape[0]):
        if not active[p]:
            continue
        for j in range(n_obj):
            row = n_fixed + j
            half = 0.5 * (solids[row, SZHI] - solids[row, SZLO])
            sol[row, SX], sol[row, SY] = objs[p, j, 0], objs[p, j, 1]
            sol[row, SZLO], sol[row, SZHI] = objs[p, j, 2] - half, objs[p, j, 2] + half
        for k in range(n_robots):
            sol[r0 + k, SX], sol[r0 + k, SY] = pose[p, k, 0], pose[p, k, 1]
            heading[k] = pose[p, k, 2]
        if move:
            for k in range(n_robots):  # World.step: NaN -> 0, clip, an empty battery stops
                for w in range(2):
                    v = wheels[p, k, w]
                    v = 0.0 if v != v else min(max(v, -1.0), 1.0)
                    wheels[p, k, w] = 0.0 if battery[p, k] <= 0.0 else v
            if has_gripper:
                _gripper(sol, n_fixed, n_obj, grip[p], gripi[p], robots, control_dt)
            move_entry(sol, n_fixed, n_obj, heading, p, wheels, grip, gripi, robots, scratch,
                       busy, cache, control_dt, substeps, limit)
            for k in range(n_robots):
                activity = 0.5 * (abs(wheels[p, k, 0]) + abs(wheels[p, k, 1]))
                if on_charger[p, k] and activity <= robots[k, RSTILL]:
                    rate = robots[k, RCHARGE]
                else:
                    rate = -(robots[k, RDRAIN] + activity * robots[k, RSLOPE])
                battery[p, k] = min(max(battery[p, k] + rate * control_dt, 0.0), 1.0)
            for j in range(n_obj):
                row = n_fixed + j
                objs[p, j, 0], objs[p, j, 1] = sol[row, SX], sol[row, SY]
                objs[p, j, 2] = 0.5 * (sol[row, SZLO] + sol[row, SZHI])
            for k in range(n_robots):
                pose[p, k, 0], pose[p, k, 1] = sol[r0 + k, SX], sol[r0 + k, SY]
                pose[p, k, 2] = heading[k]
        for k in range(n_robots):
            x, y = pose[p, k, 0], pose[p, k, 1]
            floor[p, k, 0], on_charger[p, k] = _zones(x, y, p, k, zone_on, zones, inside)
            held = gripi[p, k, HELD]
            # the carried object is no contact: pybullet disables that pair
            skip = n_fixed + held if held >= 0 else -1
            c, s = math.cos(heading[k]), math.sin(heading[k])
            seen, touching, near_any = sense_robot(
                sol, r0 + k, skip, heading[k], c, s, margin, k, robots, ir_ends, ir_table,
                sensor_axes,
                cam_angles, cam_ends, cam_bounds, lights, grip[p, k, ARM], rows, fr, lit, p,
                ir, light, camera, CONTACT,
            )
            cache[p, k, 0], cache[p, k, 1] = c, s
            cache[p, k, 2] = 1.0 if near_any else 0.0
            if robots[k, RGRIP]:
                gripi[p, k, SEEN] = seen
                barrier[p, k, 0] = 1.0 if (seen >= 0 or held >= 0) else 0.0
                gstate[p, k, 0], gstate[p, k, 1] = grip[p, k, ARM], grip[p, k, FINGERS]
            collision[p, k] = touching
        if noise > 0.0:
            _noise(p, noise, rng[p], ir, light, floor, camera, robots)


@njit(cache=True, error_model="numpy")
def _noise(p: int, a: float, st: np.ndarray, ir: np.ndarray, light: np.ndarray,
           floor: np.ndarray, camera: np.ndarray, robots: np.ndarray) -> None:
    """``World._noisy``'s draws, in its order, from entry ``p``'s stream."""
    for arr in (ir, light, floor):
        for k in range(arr.shape[1]):
            for i in range(arr.shape[2]):
                arr[p, k, i] = noisy(arr[p, k, i], a, st)
    for k in range(camera.shape[1]):
        if robots[k, RCAM]:
            for i in range(camera.shape[2]):
                camera[p, k, i] = noisy(camera[p, k, i], a, st)
