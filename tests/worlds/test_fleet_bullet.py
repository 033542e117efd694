"""The fleet world on pybullet agrees with the kinematic engine (docs/fleet.md, "Engines").

Both engines share the start poses, the motor model and the waypoint routine; what differs
is the geometry: grid cells traversed in the kinematic engine, merged boxes, cylinders and
rays in pybullet. Tolerances, and why:

- poses and speeds: 1e-9 m — the motion is the same float64 arithmetic in both, up to the
  last bit of a sine or cosine (numba's libm, numpy's own);
- range beams: 1 mm where they end on a wall (pybullet's ray cast iterates to a tolerance
  that grows with the ray's length, so a beam that hit is cast again over its last 10 cm and
  then agrees to micrometres — but for a ray nearly along a wall, which keeps the first
  cast's reading, ~0.1 mm off); where they end on a robot, within 2 mm of its rim (a ray at a
  cylinder stops up to ~1.3 mm outside it); a beam that grazes a robot's rim within 2 mm is
  not compared (one engine sees the robot, the other the wall behind), at most 2 % of them;
- sector readings: 1e-9 m — the distances are numpy's in both; only whether a line of sight
  is clear comes from pybullet, and that is a yes or no;
- deaths: the same step — the wall boxes' collision margin is 1 µm, so a disc's contact with
  a box agrees with the kinematic engine's disc-and-cell test to about a micrometre (with
  Bullet's default 1 mm margin a corner let a robot through that the grid stopped).
"""

from __future__ import annotations

import numpy as np
import pytest
from fleet_helpers import commands, fleet, walled

from evosub.worlds.contract import check_world
from evosub.worlds.engines import make_world
from evosub.worlds.fleet import ACTUATORS, CHANNELS

RES = 0.25
ENGINES = ("kinematic", "pybullet")
SECTOR_CHANNELS = ("team_robots", "opponent_robots", "team_waypoints", "opponent_waypoints")


def block_room() -> np.ndarray:
    """A 20 x 10 m walled room with a 2 x 2 m block at x 9-11 m, y 4-6 m (rows: top first)."""
    solid = walled(80, 40)
    solid[40 - 24:40 - 16, 36:44] = True
    return solid


TEAMS = ("teams:\n  red:\n    robots: [[5, 5, 0], [15, 5, 180], [3.3, 1.0, 45]]\n"
         "  green:\n    robots: [[10, 8.5, -90], [10, 1.5, 90]]\n"
         "waypoints:\n  - {team: green, position: [17, 5], radius: 1.0}\n"
         "  - {team: red, position: [12.5, 5], radius: 0.5}\n"
         "  - {team: red, position: [2, 8.5], radius: 0.8, needs: 2}\n")


def worlds(scene, batch=1):
    return [make_world(scene, batch, e) for e in ENGINES]


def beam_ends(poses: np.ndarray, laser: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    angle = poses[..., 2:3] + np.radians(np.arange(-90.0, 91.0, 30.0))
    return poses[..., 0:1] + laser * np.cos(angle), poses[..., 1:2] + laser * np.sin(angle)


def rim_gap(ends: tuple[np.ndarray, np.ndarray], poses: np.ndarray) -> np.ndarray:
    """``[p, k, beam, j]``: how far each beam's end is from robot ``j``'s rim (0.2 m)."""
    dx = ends[0][:, :, :, None] - poses[:, None, None, :, 0]
    dy = ends[1][:, :, :, None] - poses[:, None, None, :, 1]
    return np.abs(np.hypot(dx, dy) - 0.2)


def grazing(poses: np.ndarray, tol: float = 2e-3) -> np.ndarray:
    """Which beams pass within ``tol`` of another robot's rim: one engine may see that robot
    and the other the wall behind."""
    angle = poses[..., 2:3] + np.radians(np.arange(-90.0, 91.0, 30.0))
    c, s = np.cos(angle)[..., None], np.sin(angle)[..., None]  # [p, k, beam, 1]
    dx = poses[:, None, None, :, 0] - poses[:, :, None, None, 0]  # [p, k, 1, j]
    dy = poses[:, None, None, :, 1] - poses[:, :, None, None, 1]
    along, perp = dx * c + dy * s, np.abs(dx * s - dy * c)
    return ((along > 0) & (np.abs(perp - 0.2) < tol)).any(axis=3)


def assert_readings_agree(a: dict, b: dict, poses: np.ndarray) -> None:
    """The tolerances of the module docstring."""
    assert a.keys() == b.keys() == CHANNELS.keys()
    ends = beam_ends(poses, a["laser"])
    robot = rim_gap(ends, poses) < 1e-6  # [p, k, beam, j]: the kinematic beam ends on j
    rim = np.where(robot, rim_gap(beam_ends(poses, b["laser"]), poses), 0.0).max(axis=3)
    off = np.where(robot.any(axis=3), rim > 2e-3, np.abs(a["laser"] - b["laser"]) > 1e-3)
    excused = grazing(poses)
    assert excused.mean() <= 0.02
    off &= ~excused
    assert not off.any(), (np.argwhere(off), a["laser"][off], b["laser"][off])
    for name in ("speed", "memory", *SECTOR_CHANNELS):
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-9, err_msg=name)


def test_both_engines_show_the_same_channels_commands_and_events(tmp_path):
    scene = fleet(tmp_path, block_room(), RES, TEAMS)
    kin, bul = worlds(scene, 2)
    with kin, bul:
        assert kin.channels == bul.channels == CHANNELS
        assert kin.actuators == bul.actuators == tuple(ACTUATORS)
        a, b = kin.reset([0, 1]), bul.reset([0, 1])
        assert {k: v.shape for k, v in a.items()} == {k: v.shape for k, v in b.items()}
        assert a["laser"].shape == (2, 5, 7)
        assert kin.events().keys() == bul.events().keys()
        assert kin.waypoints()["active"].shape == bul.waypoints()["active"].shape == (2, 3)


def test_beams_and_sectors_agree_at_fixed_poses(tmp_path):
    scene = fleet(tmp_path, block_room(), RES, TEAMS)
    kin, bul = worlds(scene)
    with kin, bul:
        a, b = kin.reset([0]), bul.reset([0])
    assert_readings_agree(a, b, kin.poses())
    # the block hides red robot 1 (x 15) from red robot 0 (x 5): both engines see no teammate
    # ahead though one is 10 m away; the greens above and below the block are seen
    assert a["team_robots"][0, 0, 0] == b["team_robots"][0, 0, 0] == 24.0
    assert b["opponent_robots"][0, 0, 1] == pytest.approx(np.hypot(5, 3.5))
    # the beams see the walls, the block and robots: straight ahead of robot 0 is the block
    assert b["laser"][0, 0, 3] == pytest.approx(4.0, abs=1e-3)
    assert (b["laser"] < 8.0).sum() > 10
    # the waypoint at x 12.5 is behind the block for robot 0, in sight for robot 1
    assert b["team_waypoints"][0, 0, 0] == 24.0
    assert b["team_waypoints"][0, 1, 0] == pytest.approx(2.5)


def test_readings_agree_from_random_start_poses(tmp_path):
    scene = fleet(tmp_path, block_room(), RES, "randomise: {position: 1.5, heading: 180}\n"
                                              + TEAMS)
    kin, bul = worlds(scene, 6)
    with kin, bul:
        a, b = kin.reset(list(range(6))), bul.reset(list(range(6)))
        np.testing.assert_array_equal(kin.poses(), bul.poses())  # one start-pose drawing
    assert_readings_agree(a, b, kin.poses())


def test_an_open_loop_drive_in_free_space_gives_the_same_trajectory(tmp_path):
    scene = fleet(tmp_path, walled(200, 200), RES,  # 50 x 50 m
                  "teams:\n  red:\n    robots: [[15, 15, 0], [35, 15, 90]]\n"
                  "  green:\n    robots: [[25, 35, -90]]\n")
    rng = np.random.default_rng(7)
    kin, bul = worlds(scene, 2)
    with kin, bul:
        kin.reset([0, 1])
        bul.reset([0, 1])
        start = kin.poses()
        for _ in range(40):
            drive = {name: rng.normal(size=(2, 3, w)) for name, w in ACTUATORS.items()}
            a, b = kin.step(drive), bul.step(drive)
            np.testing.assert_allclose(kin.poses(), bul.poses(), rtol=0, atol=1e-9)
            assert_readings_agree(a, b, kin.poses())
        assert kin.events()["alive"].all() and bul.events()["alive"].all()
        assert np.hypot(*(kin.poses() - start)[..., :2].T).min() > 1.0  # they did move


def death_steps(scene, drive: dict, steps: int) -> list[list[int | None]]:
    """Per engine, the step each robot died at (None: alive at the end)."""
    out = []
    for world in worlds(scene):
        with world:
            world.reset([0])
            died: list[int | None] = [None] * world.n_robots
            for t in range(steps):
                world.step(drive)
                for k in np.flatnonzero(world.events()["collision"][0]).tolist():
                    died[k] = t
            out.append(died)
    return out


def test_a_robot_driven_into_a_wall_dies_at_the_same_step(tmp_path):
    # robot 0 east into the room's wall; robot 1 diagonally onto the block's corner (9, 4)
    scene = fleet(tmp_path, block_room(), RES,
                  "teams:\n  red:\n    robots: [[14, 8, 0], [6, 1.2, 42]]\n")
    kin, bul = death_steps(scene, commands(1, 2, throttle=2), 30)
    assert kin == bul and None not in kin


def test_robots_that_meet_die_together_and_their_wrecks_stay_obstacles(tmp_path):
    # robots 0 and 1 head-on; robot 2, behind robot 1, creeps into robot 1's wreck later
    scene = fleet(tmp_path, walled(80, 40), RES,
                  "teams:\n  red:\n    robots: [[4, 5, 0], [12, 5, 180]]\n"
                  "  green:\n    robots: [[16, 5.3, 180]]\n")
    kin, bul = death_steps(scene, commands(1, 3, throttle=2), 40)
    assert kin == bul
    assert kin[0] == kin[1] is not None and kin[2] is not None and kin[2] > kin[0]


def test_deaths_and_waypoints_agree_over_a_scripted_episode(tmp_path):
    scene = fleet(tmp_path, block_room(), RES, "randomise: {position: 1.0, heading: 60}\n"
                                              + TEAMS)
    kin, bul = worlds(scene, 3)
    rng = np.random.default_rng(3)
    with kin, bul:
        a, b = kin.reset([4, 5, 6]), bul.reset([4, 5, 6])
        reached = 0
        for _ in range(120):  # a wall avoider with a random streak: some die, some reach
            drive = avoid(a, rng)
            a, b = kin.step(drive), bul.step(drive)
            ek, eb = kin.events(), bul.events()
            for name in ek:
                np.testing.assert_array_equal(ek[name], eb[name], err_msg=name)
            for name, value in kin.waypoints().items():
                np.testing.assert_array_equal(value, bul.waypoints()[name], err_msg=name)
            np.testing.assert_allclose(kin.poses(), bul.poses(), rtol=0, atol=1e-9)
            assert_readings_agree(a, b, kin.poses())
            reached += int(ek["reached"].sum())
        alive = kin.events()["alive"]
    assert 0 < alive.sum() < alive.size and reached > 0  # the episode did test both


def avoid(obs: dict, rng: np.random.Generator) -> dict:
    """Turn away from the nearer side, slow down before walls; now and then a random turn."""
    laser = obs["laser"]
    b, r = laser.shape[:2]
    right, left = laser[..., :3].min(axis=2), laser[..., 4:].min(axis=2)
    turn = np.where(right < left, 4, 0)
    turn = np.where(np.minimum(left, right) > 1.0, rng.integers(0, 5, (b, r)), turn)
    gear = np.where(laser[..., 2:5].min(axis=2) > 2.0, 2, 1)
    return {"steering": np.eye(5)[turn], "throttle": np.eye(3)[gear],
            "memory": rng.normal(size=(b, r, 2))}


def test_the_pybullet_fleet_world_keeps_the_world_contract(tmp_path):
    scene = fleet(tmp_path, block_room(), RES, TEAMS)
    check_world(lambda batch: make_world(scene, batch, "pybullet"), steps=6)
