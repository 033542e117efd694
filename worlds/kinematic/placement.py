"""``worlds.placement`` compiled: start poses and object scatter for a whole batch at once.

In Python, ``start_poses`` and ``scatter`` cost about 270 µs per entry (rejection
sampling on tiny numpy arrays) — at batch 1,024 a reset would cost a third of a
500-step episode. This is the same algorithm on the same PCG64 streams (``rng``): the
same draws in the same order (``uniform(-s, s)`` as ``low + (high - low) * u``), the
same rejection tests computed by the same formulas as ``scene.overlaps_fixed``
(segment distance, cylinder norm, rotated-box hypot) and the same fallback after
``TRIES`` misses, so an entry starts exactly where the pybullet engine's would for the
same seed (``tests/worlds/test_kinematic_batch.py`` checks it against ``start_poses``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from evosub.robots.model import RobotModel
from evosub.worlds.kinematic.rng import next_double
from evosub.worlds.placement import TRIES
from evosub.worlds.scene import SceneSpec


def placement_tables(scene: SceneSpec, models: list[RobotModel]) -> tuple[np.ndarray, ...]:
    """The scene's placement data as arrays (``overlaps_fixed``'s inputs, precomputed)."""
    segs = scene.arena.segments()
    walls = np.array([(*a, *b) for a, b in segs], dtype=float).reshape(-1, 4)
    cyl, box = [], []
    for ob in scene.solids:
        if ob.shape == "cylinder":
            cyl.append((*ob.position, ob.radius))
        else:
            assert ob.size is not None
            c, s = np.cos(np.radians(-ob.yaw)), np.sin(np.radians(-ob.yaw))
            box.append((*ob.position, c, s, ob.size[0] / 2, ob.size[1] / 2))
    robots = np.array(
        [(*p.pose, *p.randomise.spread, p.randomise.heading, m.radius)
         for p, m in zip(scene.robots, models)],
        dtype=float,
    )
    objects = np.array(
        [(*o.position, o.scatter, o.diameter / 2, o.height / 2) for o in scene.objects],
        dtype=float,
    ).reshape(-1, 5)
    return (
        walls, np.array(cyl, dtype=float).reshape(-1, 3), np.array(box, dtype=float).reshape(-1, 6),
        robots, objects, np.array([scene.arena.wall_thickness / 2]),
    )


@njit(cache=True)
def _overlaps(x: float, y: float, radius: float, walls: np.ndarray, cyl: np.ndarray,
              box: np.ndarray, half_wall: float) -> bool:
    """``scene.overlaps_fixed`` for one point, operation for operation."""
    clearance = radius + half_wall
    for w in range(walls.shape[0]):
        ax, ay, bx, by = walls[w, 0], walls[w, 1], walls[w, 2], walls[w, 3]
        abx, aby = bx - ax, by - ay
        apx, apy = x - ax, y - ay
        t = (apx * abx + apy * aby) / max(abx * abx + aby * aby, 1e-12)
        t = min(max(t, 0.0), 1.0)
        dx, dy = x - (ax + t * abx), y - (ay + t * aby)
        if math.sqrt(dx * dx + dy * dy) < clearance:
            return True
    for c in range(cyl.shape[0]):
        lx, ly = x - cyl[c, 0], y - cyl[c, 1]
        if math.sqrt(lx * lx + ly * ly) < cyl[c, 2] + radius:
            return True
    for b in range(box.shape[0]):
        lx, ly = x - box[b, 0], y - box[b, 1]
        c, s = box[b, 2], box[b, 3]
        ox = abs(c * lx - s * ly) - box[b, 4]
        oy = abs(s * lx + c * ly) - box[b, 5]
        if np.hypot(max(ox, 0.0), max(oy, 0.0)) < radius:
            return True
    return False


@njit(cache=True)
def place(todo: np.ndarray, rng: np.ndarray, pose: np.ndarray, objs: np.ndarray,
          walls: np.ndarray, cyl: np.ndarray, box: np.ndarray, robots: np.ndarray,
          objects: np.ndarray, half_wall: np.ndarray) -> None:
    """Start poses, then object positions, of every entry in ``todo`` (``World.reset``'s order)."""
    hw = half_wall[0]
    for p in range(todo.shape[0]):
        if not todo[p]:
            continue
        st = rng[p]
        for k in range(robots.shape[0]):
            x, y, heading = robots[k, 0], robots[k, 1], robots[k, 2]
            sx, sy, sh, radius = robots[k, 3], robots[k, 4], robots[k, 5], robots[k, 6]
            px, py = x, y
            if sx != 0.0 or sy != 0.0:
                for _ in range(TRIES):
                    cx = x + (-sx + (sx - -sx) * next_double(st))
                    cy = y + (-sy + (sy - -sy) * next_double(st))
                    clear = True
                    for j in range(k):
                        if np.hypot(cx - pose[p, j, 0], cy - pose[p, j, 1]) <= (
                            radius + robots[j, 6]
                        ):
                            clear = False
                    if clear and not _overlaps(cx, cy, radius, walls, cyl, box, hw):
                        px, py = cx, cy
                        break
            h = heading
            if sh != 0.0:
                h = heading + (-sh + (sh - -sh) * next_double(st))
            pose[p, k, 0], pose[p, k, 1], pose[p, k, 2] = px, py, h * (math.pi / 180.0)
        for j in range(objects.shape[0]):
            ox, oy, spread, radius = objects[j, 0], objects[j, 1], objects[j, 2], objects[j, 3]
            objs[p, j, 0], objs[p, j, 1], objs[p, j, 2] = ox, oy, objects[j, 4]
            if spread <= 0.0:
                continue
            for _ in range(TRIES):
                cx = ox + (-spread + (spread - -spread) * next_double(st))
                cy = oy + (-spread + (spread - -spread) * next_double(st))
                if not _overlaps(cx, cy, radius, walls, cyl, box, hw):
                    objs[p, j, 0], objs[p, j, 1] = cx, cy
                    break
