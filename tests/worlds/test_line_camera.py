"""The CTRNN paper's set-up: a robot on a line, a linear camera, trials within an episode."""

from __future__ import annotations

import numpy as np
import pytest

from evosub import load_world


def test_line_robot_keeps_its_line_and_heading_whatever_the_wheels():
    with load_world("line", 1) as world:
        world.reset([0])
        for wheels in ([0.5, -0.5], [1.0, 0.2], [-0.3, -0.5]):
            x0 = world.poses()[0, 0, 0]
            for _ in range(5):  # 0.5 s
                world.step({"wheels": np.array([[wheels]])})
            x, y, heading = world.poses()[0, 0]
            assert abs(y) < 1e-4 and abs(heading) < 1e-4
            # one motor drives both wheels: the robot moves at the mean command
            assert x - x0 == pytest.approx(0.08 * np.mean(wheels) * 0.5, abs=1e-3)


def test_camera_sees_the_black_stripe_in_its_middle_sector_and_more_of_it_when_near():
    with load_world("line", 1) as world:
        far = world.reset([0])["camera"][0, 0]
        for _ in range(40):
            near = world.step({"wheels": np.array([[[1.0, 1.0]]])})["camera"][0, 0]
    assert far.shape == (3,)
    assert far[1] < far[0] - 0.4 and far[1] < far[2] - 0.4  # white walls, black stripe
    assert near[1] < 0.1 and near[0] < far[0] - 0.2  # nearer, the stripe fills more pixels


def test_camera_sees_a_light_bulb(scene_file):
    from evosub.spec.scenes import load_scene
    from evosub.worlds.bullet import BulletWorld

    text = """
    name: bulb
    arena: {size: [1.0, 1.0], colour: [0.3, 0.3, 0.3]}
    lights: [{position: [0.3, 0.0, 0.012]}]
    robots:
      - model: khepera
        pose: [0.0, 0.0, 0]
        camera: {pixels: 30, fov: 30, sectors: 3, bulb_radius: 0.02}
    """
    scene, _, _ = load_scene(scene_file(text))
    with BulletWorld(scene, 1) as world:
        camera = world.reset([0])["camera"][0, 0]
    assert camera[1] > camera[0] + 0.3 and camera[0] == pytest.approx(0.3, abs=1e-6)


def test_partial_reset_replaces_only_the_masked_entries():
    with load_world("line", 3) as world:
        world.reset([1, 2, 3])
        for _ in range(10):
            world.step({"wheels": np.full((3, 1, 2), 0.7)})
        moved = world.poses()
        world.reset([7, 8, 9], mask=np.array([False, True, False]))
        after = world.poses()
        with load_world("line", 1) as alone:
            alone.reset([8])
            fresh = alone.poses()[0]
    assert np.array_equal(after[[0, 2]], moved[[0, 2]])
    assert np.array_equal(after[1], fresh)  # entry 1 starts like seed 8 anywhere


def test_switching_the_reward_zone_moves_where_the_floor_sensor_reads_one():
    with load_world("line", 2) as world:
        world.reset([0, 0])
        world._clients[0].bodies[0].set_pose(0.34, 0.0, 0.0)  # test-only teleports
        world._clients[1].bodies[0].set_pose(0.34, 0.0, 0.0)
        world.set_zone_enabled("reward_right", np.array([True, False]))
        floor = world.step({"wheels": np.zeros((2, 1, 2))})["floor"][:, 0, 0]
        events = world.events()
    assert floor[0] > 0.9 and floor[1] < 0.1  # 5 % noise on the floor sensor
    assert events["on_reward"][:, 0].tolist() == [True, False]
