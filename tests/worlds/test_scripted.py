"""Scripted moving robots and goals (the behaviour-switching paper's world), on both engines."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evosub.spec.scenes import load_scene
from evosub.worlds.engines import make_world
from evosub.worlds.scripted import GRACE_STEPS, ScriptedWorld, bounce_commands, goal_sensors

ENGINES = ["kinematic", "pybullet"]

# A mover crosses in front of the robot, 3 cm from its rim, and bounces off the east wall.
CROSSING = """
name: crossing
arena: {size: [0.60, 0.40]}
robots:
  - model: khepera_ii
    pose: [0.0, -0.10, 90]
  - model: khepera_ii
    pose: [-0.20, -0.0125, 0]
    motion: {rule: bounce, speed: 0.5}
goals:
  - {position: [0.0, -0.04], radius: 0.02}
  - {position: [0.2, 0.1]}
control_dt: 0.1
physics_dt: 0.05
"""


def _world(scene_file, engine: str, text: str = CROSSING, batch: int = 1) -> ScriptedWorld:
    scene, _, _ = load_scene(scene_file(text))
    world = make_world(scene, batch, engine)
    assert isinstance(world, ScriptedWorld)
    return world


def _turn_args(n: int = 1):
    """clearance, speed, turn_step, turn for ``n`` scripted robots."""
    return (np.full(n, 0.05), np.full(n, 0.5), np.full(n, 0.2), np.full(n, 0.5))


def test_a_mover_heading_into_a_wall_turns_to_the_mirrored_heading_and_drives_on():
    bounds = (-0.5, -0.5, 0.5, 0.5)
    pose = np.array([[[0.47, 0.0, math.radians(30)]]])  # 3 cm from the east wall, into it
    state = (np.zeros((1, 1)), np.zeros((1, 1), bool), np.zeros((1, 1), np.int64))
    wheels, target, turning, grace = bounce_commands(pose, np.zeros((1, 1), bool), *state,
                                                     bounds, *_turn_args())
    assert target[0, 0] == pytest.approx(math.radians(150)) and turning[0, 0]
    assert wheels[0, 0, 0] == -wheels[0, 0, 1] and wheels[0, 0, 1] > 0  # spins left, on the spot
    h, steps = pose[0, 0, 2], 1
    while turning[0, 0]:  # spin as a robot would: each step turns by turn_step × fraction
        h += 0.2 * wheels[0, 0, 1] / 0.5
        pose = np.array([[[0.47, 0.0, h]]])
        wheels, target, turning, grace = bounce_commands(
            pose, np.zeros((1, 1), bool), target, turning, grace, bounds, *_turn_args())
        steps += 1
    h += 0.2 * wheels[0, 0, 1] / 0.5  # the step that ends the turn lands on the target
    assert h == pytest.approx(math.radians(150)) and steps == math.ceil(math.radians(120) / 0.2)
    assert grace[0, 0] == GRACE_STEPS
    pose = np.array([[[0.47, 0.0, h]]])
    wheels, *_ = bounce_commands(pose, np.zeros((1, 1), bool), target, turning, grace, bounds,
                                 *_turn_args())
    np.testing.assert_array_equal(wheels[0, 0], [0.5, 0.5])  # heading out: straight on


def test_a_mover_that_touched_something_turns_back_but_not_again_while_it_drives_off():
    bounds = (-0.5, -0.5, 0.5, 0.5)
    pose = np.array([[[0.0, 0.0, 0.0]]])
    touch = np.ones((1, 1), bool)
    _, target, turning, _ = bounce_commands(
        pose, touch, np.zeros((1, 1)), np.zeros((1, 1), bool), np.zeros((1, 1), np.int64),
        bounds, *_turn_args())
    assert turning[0, 0] and abs(target[0, 0]) == pytest.approx(math.pi)
    wheels, _, turning, _ = bounce_commands(
        pose, touch, np.zeros((1, 1)), np.zeros((1, 1), bool),
        np.full((1, 1), GRACE_STEPS), bounds, *_turn_args())
    assert not turning[0, 0] and wheels[0, 0, 0] == wheels[0, 0, 1] == 0.5  # in its grace


@pytest.mark.parametrize("engine", ENGINES)
def test_the_mover_follows_its_own_rule_and_the_robots_ir_sees_it(scene_file, engine):
    with _world(scene_file, engine) as world:
        assert world.n_robots == 1 and world.channels["goal"] == 2
        obs = world.reset([0])
        assert obs["ir"].shape == (1, 1, 8) and obs["ir"][0, 0].max() == 0.0
        front, xs, heads = [], [], []
        for _ in range(200):
            obs = world.step({"wheels": np.zeros((1, 1, 2))})  # the controlled robot stays
            front.append(obs["ir"][0, 0, 1:5].max())
            pose = world.all_poses()[0, 1]
            xs.append(pose[0])
            heads.append(pose[2])
        np.testing.assert_allclose(world.poses()[0, 0], [0.0, -0.10, math.pi / 2], atol=1e-6)
    front, xs = np.array(front), np.array(xs)
    passing = np.abs(xs) < 0.02  # the mover is in front of the robot
    assert front[passing].min() > 0.05 and front[np.abs(xs) > 0.1].max() == 0.0
    assert xs.max() < 0.30 - 0.0275 and xs.max() > 0.20  # it reached the wall and came back
    assert abs(abs(heads[-1]) - math.pi) < 0.05  # mirrored: now heading west
    assert np.diff(xs)[:20].min() > 0  # it moved by itself, east first


@pytest.mark.parametrize("engine", ENGINES)
def test_a_goal_is_reached_once_and_is_gone(scene_file, engine):
    with _world(scene_file, engine, batch=2) as world:
        obs = world.reset([0, 1])
        assert obs["goal"][0, 0].tolist() == [1.0, 1.0]  # straight ahead: both sensors
        reached, left = [], []
        for _ in range(12):
            wheels = np.zeros((2, 1, 2))
            wheels[0] = 0.5  # entry 0 drives to the goal 6 cm ahead; entry 1 stays
            obs = world.step({"wheels": wheels})
            events = world.events()
            reached.append(obs["goal_reached"][:, 0, 0].copy())
            left.append(events["goals_left"][:, 0].copy())
            assert events["collision"].shape == (2, 1)
    reached, left = np.array(reached), np.array(left)
    assert reached[:, 0].sum() == 1 and reached[:, 1].sum() == 0
    assert left[-1].tolist() == [1, 2]
    assert left[int(np.argmax(reached[:, 0])), 0] == 1


def test_the_approach_sensors_point_at_the_nearest_goal_left():
    poses = np.array([[[0.0, 0.0, 0.0]]])
    goals = np.array([[0.1, 0.1], [0.3, -0.3], [1.0, 0.0]])
    ahead = math.radians(10)
    everything = np.ones((1, 3), bool)
    assert goal_sensors(poses, goals, everything, None, ahead)[0, 0].tolist() == [1.0, 0.0]
    no_first = np.array([[False, True, True]])
    assert goal_sensors(poses, goals, no_first, None, ahead)[0, 0].tolist() == [0.0, 1.0]
    only_ahead = np.array([[False, False, True]])
    assert goal_sensors(poses, goals, only_ahead, None, ahead)[0, 0].tolist() == [1.0, 1.0]
    assert goal_sensors(poses, goals, only_ahead, 0.5, ahead)[0, 0].tolist() == [0.0, 0.0]
    none = np.zeros((1, 3), bool)
    assert goal_sensors(poses, goals, none, None, ahead)[0, 0].tolist() == [0.0, 0.0]


def test_a_scripted_first_robot_or_a_mover_without_walls_is_one_line(scene_file):
    from evosub.errors import SpecError

    first = CROSSING.replace("pose: [0.0, -0.10, 90]", "pose: [0.0, -0.10, 90]\n    motion: {}")
    with pytest.raises(SpecError, match="first robot is the controlled one"):
        load_scene(scene_file(first))
    bad = CROSSING.replace("speed: 0.5}", "speed: 1.5}")
    with pytest.raises(SpecError, match=r"scene.yaml:8: robots\[1\]\.motion\.speed: got 1.5"):
        load_scene(scene_file(bad))
    open_floor = CROSSING.replace("arena: {size: [0.60, 0.40]}", "arena: {}")
    with pytest.raises(SpecError, match=r"scene.yaml:8: robots\[1\]\.motion: a scripted robot "
                                        r"bounces off the arena's walls"):
        load_scene(scene_file(open_floor))


TWO_ON_ONE_GOAL = """
name: two_on_one
arena: {size: [0.60, 0.40]}
robots:
  - model: khepera_ii
    pose: [-0.04, 0.0, 90]
  - model: khepera_ii
    pose: [0.04, 0.0, 90]
goals:
  - {position: [0.0, 0.0], radius: 0.05}
  - {position: [0.2, 0.1]}
control_dt: 0.1
physics_dt: 0.05
"""


def test_a_goal_two_robots_reach_at_once_counts_for_the_first_only(scene_file):
    with _world(scene_file, "kinematic", TWO_ON_ONE_GOAL, batch=2) as world:
        world.reset([0, 1])
        world.step({"wheels": np.zeros((2, 2, 2))})
        events = world.events()
        assert events["goals_reached"].tolist() == [[1, 0], [1, 0]]
        assert events["goals_left"].tolist() == [[1, 1], [1, 1]]


def test_a_call_forwarded_to_the_engine_is_seen_by_the_next_events_and_poses(scene_file):
    with _world(scene_file, "kinematic") as world:
        world.reset([0])
        before = world.poses()
        world.step({"wheels": np.ones((1, 1, 2))})
        assert world.poses()[0, 0, 1] > before[0, 0, 1]  # heading 90: it drove north
        assert not world.events()["battery_empty"].any()  # read (and kept) before the call
        world.set_battery(0.0)
        assert world.events()["battery_empty"].all()
