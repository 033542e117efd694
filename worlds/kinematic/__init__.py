"""The kinematic engine: the World protocol compiled with numba (issue 10).

``KinematicWorld(scene, batch)`` has the public surface of the pybullet engine's
``World`` — the same scenes, robot models, channels, noise and events — and advances
its whole batch in one compiled call per control step, for bulk evolution; pybullet
stays the physics reference that elites are re-checked in.
"""

from __future__ import annotations

from evosub.worlds.kinematic.world import KinematicWorld, load_world

__all__ = ["KinematicWorld", "load_world"]
