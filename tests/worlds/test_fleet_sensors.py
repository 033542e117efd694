"""The fleet world's sensors against hand-placed robots and waypoints: sectors, range, occlusion."""

from __future__ import annotations

import numpy as np
import pytest
from fleet_helpers import fleet, walled

from evosub.worlds.kinematic.fleet_world import FleetWorld

RES = 0.25


@pytest.fixture
def hall(tmp_path):
    """A 40 x 20 m hall (0.25 m cells) with a wall from (20, 0) up to y = 12 m."""
    solid = walled(160, 80)
    solid[80 - 48 :, 80] = True  # image rows count from the top: the lower 12 m of column 80
    return tmp_path, solid


def test_team_and_opponent_sectors_range_and_occlusion(hall):
    folder, solid = hall
    # robot 0 (red) at (5, 10) facing +x. Red robots: in front at 3 m; at 45 degrees left
    # (front and left sectors overlap there) at 2 m. Green robots: behind at 4 m; to the right
    # beyond the hall's range (24 m is out of reach inside this hall, so the range is checked
    # with a second, far one along +x behind the wall); the far one is occluded too.
    d45 = 2.0 / np.sqrt(2.0)
    scene = fleet(folder, solid, RES, f"""
teams:
  red:
    robots: [[5, 10, 0], [8, 10, 0], [{5 + d45}, {10 + d45}, 0]]
  green:
    robots: [[1, 10, 0], [5, 6.5, 0], [30, 5, 0], [30, 15, 0]]
""")
    with FleetWorld(scene, 1) as world:
        obs = world.reset([0])
    # sectors: front, left, back, right
    team = obs["team_robots"][0, 0]
    np.testing.assert_allclose(team, [2.0, 2.0, 24.0, 24.0])
    opp = obs["opponent_robots"][0, 0]
    # behind: (1, 10) at 4 m; right: (5, 6.5) at 3.5 m; (30, 5) is behind the wall;
    # (30, 15) is 25.5 m away: in the clear above the wall but out of the 24 m range
    np.testing.assert_allclose(opp, [24.0, 24.0, 4.0, 3.5])
    # robot 1 (red, at (8, 10) facing +x): robot 0 behind it at 3 m, robot 2 nearer, at
    # 138 degrees (in the back and the left sectors); the green robot at (30, 15) in front:
    # 22.6 m, above the wall's end (line of sight clear)
    near = np.hypot(8 - 5 - d45, d45)
    np.testing.assert_allclose(obs["team_robots"][0, 1], [24.0, near, near, 24.0])
    assert obs["opponent_robots"][0, 1, 0] == pytest.approx(np.hypot(22, 5))
    # the green robot at (30, 5) sees nobody on the other side of the wall (robots 0-4), only
    # its teammate at (30, 15), 10 m to its left
    np.testing.assert_allclose(obs["team_robots"][0, 5], [24.0, 10.0, 24.0, 24.0])
    np.testing.assert_allclose(obs["opponent_robots"][0, 5], 24.0)


def test_waypoint_sensors_by_colour_sector_and_wall(hall):
    folder, solid = hall
    scene = fleet(folder, solid, RES, """
teams:
  red:
    robots: [[5, 10, 90]]
waypoints:
  - {team: red, position: [5, 14]}
  - {team: green, position: [9, 10]}
  - {team: green, position: [1.5, 10]}
  - {team: green, position: [25, 5]}
""")
    with FleetWorld(scene, 1) as world:
        obs = world.reset([0])
    # facing +y: the red waypoint 4 m ahead is a *team* waypoint (its colour); the green ones
    # (the red robot's goals) are to its right at 4 m and to its left at 3.5 m; the one
    # behind the wall is unseen
    np.testing.assert_allclose(obs["team_waypoints"][0, 0], [4.0, 24.0, 24.0, 24.0])
    np.testing.assert_allclose(obs["opponent_waypoints"][0, 0], [24.0, 3.5, 24.0, 4.0])


def test_laser_sees_walls_and_robots_within_its_range(hall):
    folder, solid = hall
    scene = fleet(folder, solid, RES, """
teams:
  red:
    robots: [[17, 6, 0], [17, 8, 0]]
  green:
    robots: [[14, 6, 90]]
""")
    with FleetWorld(scene, 1) as world:
        obs = world.reset([0])
    beams = obs["laser"][0, 0]  # -90 ... +90 degrees in 30 degree steps
    assert beams[3] == pytest.approx(3.0)  # the wall's face at x = 20 m
    assert beams[6] == pytest.approx(2.0 - 0.2)  # robot 1 at 2 m to the left, its edge
    assert beams[0] == pytest.approx(6.0 - RES)  # the floor wall's inner face at y = 0.25 m
    # the green robot looking +y from (14, 6): its right-hand beam (-90) runs +x into robot 0
    assert obs["laser"][0, 2, 0] == pytest.approx(3.0 - 0.2)
    # nothing within 8 m straight ahead of it (the hall's top wall is 13.75 m away)
    assert obs["laser"][0, 2, 3] == 8.0
