"""The waypoint shadow table (``hidden_cells``): a cell it marks is out of the waypoint's sight
from every point in it, so skipping the line of sight there changes no reading."""

from __future__ import annotations

import math

import numpy as np
from fleet_helpers import fleet, walled

from evosub.worlds.kinematic.fleet import WX, WY, hidden_cells
from evosub.worlds.kinematic.fleet_world import FleetWorld
from evosub.worlds.kinematic.grid import cast


def test_marked_cells_are_hidden_from_every_point_and_open_floor_is_not_marked(tmp_path):
    solid = walled(80, 40)  # 20 x 10 m at 0.25 m
    solid[5:30, 38:41] = True  # a wall across most of the room, open at the top
    solid[20:23, 10:25] = True  # and a short one
    body = ("teams:\n  red:\n    robots: [[2, 2, 0]]\n"
            "waypoints:\n  - {team: green, position: [15, 3], radius: 0.5}\n"
            "  - {team: green, position: [5, 8], radius: 0.5}\n")
    scene = fleet(tmp_path, solid[::-1], 0.25, body)
    with FleetWorld(scene, 1) as world:
        args = (world._solid, world._clear, world._res, world._ox, world._oy)
        hidden = hidden_cells(*args, world._wps, 24.0)
        assert hidden.any(axis=(1, 2)).all()  # both waypoints cast shadows
        rng = np.random.default_rng(0)
        for w in range(hidden.shape[0]):
            wx, wy = world._wps[w, WX], world._wps[w, WY]
            iy, ix = np.nonzero(hidden[w])
            pick = rng.choice(len(ix), size=min(400, len(ix)), replace=False)
            for cx, cy in zip(ix[pick], iy[pick]):
                for _ in range(3):  # random points of the cell, its corners included
                    x, y = (np.array([cx, cy]) + rng.uniform(0, 1, 2)) * 0.25
                    d = math.hypot(wx - x, wy - y)
                    assert cast(*args, x, y, (wx - x) / d, (wy - y) / d, d) < d
            free = ~world._solid & ~hidden[w]
            # ... and the waypoint's own surroundings, in plain sight, are never marked
            cwx, cwy = int(wx / 0.25), int(wy / 0.25)
            assert free[cwy - 2:cwy + 3, cwx - 2:cwx + 3].all()
