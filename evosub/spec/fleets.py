"""Reading fleet world files (``teams:``; :mod:`evosub.worlds.fleet`), by path.

The map is resolved relative to the scene file (:func:`evosub.spec.maps.resolve_map`), and the
checks that need the map are made here, each at its key's line: no robot starts in a wall or
on another robot, no waypoint lies in a wall.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from evosub.errors import Source
from evosub.spec.maps import resolve_map
from evosub.spec.reader import load
from evosub.worlds.fleet import TEAMS, FleetScene
from evosub.worlds.grid import disc_overlaps_solid


def load_fleet(path: str | Path) -> tuple[FleetScene, Source]:
    """Read, resolve and check a fleet world file; every problem is a ``SpecError``."""
    path = Path(path)
    scene, source = load(FleetScene, path)
    scene = replace(scene, map=resolve_map(scene.map, path.parent, source, ("map",)))
    check_fleet(scene, source)
    return scene, source


def check_fleet(scene: FleetScene, source: Source) -> None:
    """Start poses in free space and apart; waypoints in free space."""
    grid = scene.grid.grid
    radius = scene.vehicle.radius

    def hits(xy: tuple[float, float], r: float) -> bool:
        return disc_overlaps_solid(grid.solid, grid.resolution, grid.origin, xy, r)

    placed: list[tuple[tuple, float, float]] = []
    for team in TEAMS:
        for i, (x, y, _) in enumerate(getattr(scene.teams, team).robots):
            key = ("teams", team, "robots", i)
            if hits((x, y), radius):
                raise source.error(key, f"the robot (radius {radius} m) starts inside a wall "
                                        f"at ({x}, {y}) (expected a free cell of the map)")
            for _, ox, oy in placed:
                if np.hypot(x - ox, y - oy) < 2 * radius:
                    raise source.error(key, f"overlaps the robot at ({ox}, {oy}) (expected at "
                                            f"least {2 * radius:g} m between centres)")
            placed.append((key, x, y))
    for i, w in enumerate(scene.waypoints):
        if hits(w.position, 1e-6):
            raise source.error(("waypoints", i, "position"),
                               f"{list(w.position)} is inside a wall (expected a free cell)")
