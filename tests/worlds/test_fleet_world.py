"""The fleet world's dynamics: motors half-way, crashes that kill, dead robots as obstacles,
waypoints that deactivate once enough robots have reached them, and the World contract."""

from __future__ import annotations

import numpy as np
import pytest
from fleet_helpers import ROOT, commands, fleet, walled

from evosub.spec.fleets import load_fleet
from evosub.worlds.contract import check_world
from evosub.worlds.engines import make_world
from evosub.worlds.kinematic.fleet_world import FleetWorld

RES = 0.25


@pytest.fixture
def room(tmp_path):
    return tmp_path, walled(80, 40)  # 20 x 10 m


def test_motors_move_half_way_to_the_command(room):
    scene = fleet(*room, RES, "teams:\n  red:\n    robots: [[5, 5, 0]]\n")
    with FleetWorld(scene, 1) as world:
        world.reset([0])
        speeds, headings = [], []
        for _ in range(3):  # 0.5 m/s and a 15 degree left turn
            obs = world.step(commands(1, 1, steer=4, throttle=2))
            speeds.append(obs["speed"][0, 0, 0])
            headings.append(world.poses()[0, 0, 2])
    np.testing.assert_allclose(speeds, [0.25, 0.375, 0.4375])
    np.testing.assert_allclose(np.degrees(headings), [7.5, 7.5 + 11.25, 7.5 + 11.25 + 13.125])


def test_the_slower_team_is_capped(room):
    scene = fleet(*room, RES, "teams:\n  red:\n    robots: [[5, 5, 0]]\n"
                              "  green:\n    robots: [[14, 5, 0]]\n    max_speed: 0.4\n")
    with FleetWorld(scene, 1) as world:
        world.reset([0])
        for _ in range(40):  # full throttle, circling left (radius under 2 m)
            obs = world.step(commands(1, 2, steer=4, throttle=2))
    assert world.events()["alive"][0].all()
    assert obs["speed"][0, 0, 0] == pytest.approx(0.5)
    assert obs["speed"][0, 1, 0] == pytest.approx(0.4)


def test_a_dead_robot_stops_and_stays_an_obstacle(room):
    # robot 0 drives into the east wall (x = 19.75 m); robot 1, behind it on the same line,
    # then runs into the wreck; robot 2 creeps along, away from both.
    scene = fleet(*room, RES, "teams:\n  red:\n    robots: [[17, 5, 0], [13, 5, 0]]\n"
                              "  green:\n    robots: [[15, 8, -90]]\n")
    with FleetWorld(scene, 1) as world:
        world.reset([0])
        drive = commands(1, 3, throttle=2)
        drive["throttle"][0, 2] = [1, 0, 0]  # robot 2 creeps at 0.02 m/s ... then stops dead
        first_death, wreck, log = None, None, []
        for t in range(40):
            world.step(drive)
            events = world.events()
            log.append(events["alive"][0].copy())
            if first_death is None and not events["alive"][0, 0]:
                first_death = t
                assert events["collision"][0, 0] and not events["collision"][0, 1]
                wreck = world.poses()[0, 0].copy()
        assert first_death is not None
        np.testing.assert_array_equal(world.poses()[0, 0], wreck)  # never moved again
        assert wreck[0] + 0.2 <= 19.75 + 1e-9  # stopped short of the wall, not in it
        assert not world.events()["alive"][0, 1]  # robot 1 hit the wreck ...
        died = next(t for t, alive in enumerate(log) if not alive[1])
        assert died > first_death
        gap = world.poses()[0, 0, 0] - world.poses()[0, 1, 0]
        hop = 0.5 * 1.0 / world._substeps
        assert 0.4 <= gap < 0.4 + hop  # ... stopped within one hop of touching it
        obs = world.observations()
        assert obs["speed"][0, 0, 0] == 0.0 and obs["speed"][0, 1, 0] == 0.0
    # ... and lasers see wrecks: a fresh robot placed in line with them
    scene2 = fleet(*room, RES, "teams:\n  red:\n    robots: [[17, 5, 0], [13, 5, 0]]\n")
    with FleetWorld(scene2, 1) as world:
        world.reset([0])
        stop_1 = commands(1, 2, throttle=2)
        stop_1["throttle"][0, 1] = [1, 0, 0]
        stop_1["steering"][0, 1] = [0, 0, 1, 0, 0]
        for _ in range(30):
            world.step(stop_1)
        assert not world.events()["alive"][0, 0]
        dead_x = world.poses()[0, 0, 0]
        beam = world.observations()["laser"][0, 1, 3]
        assert beam == pytest.approx(dead_x - world.poses()[0, 1, 0] - 0.2)


def test_a_robot_robot_collision_kills_both(room):
    scene = fleet(*room, RES, "teams:\n  red:\n    robots: [[8, 5, 0]]\n"
                              "  green:\n    robots: [[12, 5, 180]]\n")
    with FleetWorld(scene, 1) as world:
        world.reset([0])
        for _ in range(20):
            world.step(commands(1, 2, throttle=2))
        events = world.events()
        assert not events["alive"][0].any()
        poses = world.poses()[0]
        assert np.hypot(*(poses[0, :2] - poses[1, :2])) >= 0.4 - 1e-9


def test_waypoints_deactivate_when_enough_robots_reached_them(room):
    # a green waypoint (a goal of red robots) needing two red robots; a green robot driving
    # through it does not count; the red robots pass it one after the other.
    scene = fleet(*room, RES, """
teams:
  red:
    robots: [[4, 5, 0], [2, 5, 0]]
  green:
    robots: [[4, 7.5, -90]]
waypoints:
  - {team: green, position: [8, 5], radius: 1.0, needs: 2}
  - {team: red, position: [15, 2], radius: 1.0}
""")
    with FleetWorld(scene, 1) as world:
        obs = world.reset([0])
        assert obs["opponent_waypoints"][0, 0, 0] == pytest.approx(4.0)
        drive = commands(1, 3, throttle=2)
        drive["throttle"][0, 2] = [1, 0, 0]
        history = []
        for _ in range(60):
            obs = world.step(drive)
            state = world.waypoints()
            history.append((state["active"][0, 0], state["visits"][0, 0],
                            world.events()["reached"][0].copy(),
                            world.events()["completed"][0].copy(),
                            obs["opponent_waypoints"][0, 1].min()))
    visits = [h[1] for h in history]
    first = visits.index(1)
    second = visits.index(2)
    assert first < second
    assert history[first][0] and history[first][2].tolist() == [True, False, False]
    assert not history[first][3].any()  # half-satisfied: no completion yet (the paper's X)
    active, _, reached, completed, seen = history[second]
    assert not active and reached.tolist() == [False, True, False]
    assert completed.tolist() == [True, True, False]  # both visitors share the completion
    assert history[second - 1][4] < 24.0 and seen == 24.0  # a dark waypoint is not sensed
    assert not any(h[3].any() for h in history[second + 1 :])


def test_the_office_world_keeps_the_world_contract():
    scene, _ = load_fleet(ROOT / "worlds" / "fleets" / "office_avoid.yaml")
    check_world(lambda batch: make_world(scene, batch, "kinematic"), steps=6)


def test_memory_outputs_come_back_capped(room):
    scene = fleet(*room, RES, "teams:\n  red:\n    robots: [[5, 5, 0]]\n")
    with FleetWorld(scene, 1) as world:
        world.reset([0])
        drive = commands(1, 1, throttle=0)
        drive["memory"][0, 0] = [25.0, -3.5]
        obs = world.step(drive)
    np.testing.assert_array_equal(obs["memory"][0, 0], [10.0, -3.5])
