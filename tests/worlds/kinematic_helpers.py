"""Shared helpers of the kinematic-engine tests: both engines on one scene, teleports."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from evosub.worlds.bullet import BulletWorld
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.scene import SceneSpec, overlaps_fixed


def place_pybullet(world: BulletWorld, poses: np.ndarray) -> dict[str, np.ndarray]:
    """Teleport every robot to ``poses (batch, robots, 3)`` and sense (test-only)."""
    for i, client in enumerate(world._clients):
        for body, (x, y, h) in zip(client.bodies, poses[i]):
            body.set_pose(x, y, h)
    return world._sense()


def place_kinematic(world: KinematicWorld, poses: np.ndarray) -> dict[str, np.ndarray]:
    """Teleport every robot to ``poses`` and sense (test-only)."""
    world._pose[:] = poses
    return world._advance(False)


def free_poses(
    scene: SceneSpec, objects: np.ndarray, batch: int, rng: np.random.Generator,
    clearance: float = 0.002, others: np.ndarray | None = None,
) -> np.ndarray:
    """Poses clear of walls, obstacles and each entry's objects.

    Without ``others``: ``(batch, robots, 3)``, every robot of the scene, apart from each other
    (a scene with moving robots has several). With ``others (batch, M, 2)``, the other robots'
    centres: ``(batch, 1, 3)``, robot 0 alone, 2 cm clear of them.
    """
    radius = scene.robots[0].model.radius  # type: ignore[union-attr]
    points = np.array([p for seg in scene.arena.segments() for p in seg])
    lo, hi = points.min(0), points.max(0)
    out: list[list[tuple[float, float, float]]] = []
    while len(out) < batch:
        if others is not None:
            xy = rng.uniform(lo, hi)
            if overlaps_fixed(scene, xy[None], radius + clearance)[0]:
                continue
            near = objects[len(out), :, :2] - xy
            if len(near) and (np.hypot(near[:, 0], near[:, 1]) < radius + 0.02).any():
                continue
            if (np.hypot(*(others[len(out)] - xy).T) < 2 * radius + 0.02).any():
                continue
            out.append([(*xy, rng.uniform(-np.pi, np.pi))])
            continue
        entry: list[tuple[float, float, float]] = []
        while len(entry) < len(scene.robots):
            xy = rng.uniform(lo, hi)
            if overlaps_fixed(scene, xy[None], radius + clearance)[0]:
                continue
            near = objects[len(out), :, :2] - xy
            if len(near) and (np.hypot(near[:, 0], near[:, 1]) < radius + 0.02).any():
                continue
            if any(np.hypot(x - xy[0], y - xy[1]) < 2 * radius + 0.01 for x, y, _ in entry):
                continue
            entry.append((*xy, rng.uniform(-np.pi, np.pi)))
        out.append(entry)
    return np.array(out)


def noiseless(scene: SceneSpec) -> SceneSpec:
    return replace(scene, noise=0.0)
