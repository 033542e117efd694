"""The kinematic engine: the World protocol compiled with numba.

``KinematicWorld(scene, batch)`` has the public surface of the pybullet engine's
``BulletWorld`` — the same scenes, robot models, channels, noise and events — and advances
its whole batch in one compiled call per control step, for bulk evolution; pybullet
stays the physics reference that elites are re-checked in.

The compiled functions are cached on disk (``cache=True``: a run does not recompile).
Numba keys each cache entry on its own file only, so an edit to ``geometry.py`` would
leave ``kernel.py``'s cached code, which has ``geometry``'s functions compiled into it,
stale; :func:`~evosub.numba_cache.drop_stale_cache` therefore discards every cache entry of
this package older than its newest source file before anything compiled is imported.
"""

from __future__ import annotations

from pathlib import Path

from evosub.numba_cache import drop_stale_cache

drop_stale_cache(Path(__file__).parent)

from evosub.worlds.kinematic.world import KinematicWorld  # noqa: E402

__all__ = ["KinematicWorld"]
