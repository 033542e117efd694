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
    """``(batch, 1, 3)`` poses of robot 0 clear of walls, obstacles and each entry's objects
    (and of ``others (batch, M, 2)``, the other robots' centres, by 2 cm)."""
    radius = scene.robots[0].model.radius  # type: ignore[union-attr]
    points = np.array([p for seg in scene.arena.segments() for p in seg])
    lo, hi = points.min(0), points.max(0)
    out = []
    while len(out) < batch:
        xy = rng.uniform(lo, hi)
        if overlaps_fixed(scene, xy[None], radius + clearance)[0]:
            continue
        near = objects[len(out), :, :2] - xy
        if len(near) and (np.hypot(near[:, 0], near[:, 1]) < radius + 0.02).any():
            continue
        if others is not None and (
            np.hypot(*(others[len(out)] - xy).T) < 2 * radius + 0.02
        ).any():
            continue
        out.append((*xy, rng.uniform(-np.pi, np.pi)))
    return np.array(out)[:, None, :]


def noiseless(scene: SceneSpec) -> SceneSpec:
    return replace(scene, noise=0.0)
