"""The Khepera body in pybullet: kinematics, walls, sensors, battery."""

from __future__ import annotations

import numpy as np
import pytest

from evosub import load_world
from evosub.spec.scenes import load_scene
from evosub.worlds.bullet import BulletWorld

OPEN = """
name: open
arena: {size: [2.0, 2.0]}
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
"""


def world_from(scene_file, text: str, batch: int = 1) -> BulletWorld:
    scene, _, _ = load_scene(scene_file(text))
    return BulletWorld(scene, batch)


def run(world: BulletWorld, wheels, steps: int) -> dict[str, np.ndarray]:
    cmd = np.broadcast_to(np.asarray(wheels, float), (world.batch, world.n_robots, 2))
    obs = {}
    for _ in range(steps):
        obs = world.step({"wheels": cmd})
    return obs


def test_straight_at_equal_wheel_speeds_at_the_declared_speed(scene_file):
    with world_from(scene_file, OPEN) as world:
        world.reset([0])
        run(world, [0.5, 0.5], 20)  # 2 s at half of 80 mm/s
        x, y, heading = world.poses()[0, 0]
    assert x == pytest.approx(0.5 * 0.08 * 2.0, rel=0.02)
    assert abs(y) < 1e-4 and abs(heading) < 1e-3


def test_turning_on_the_spot_at_opposite_speeds(scene_file):
    with world_from(scene_file, OPEN) as world:
        world.reset([0])
        run(world, [-0.5, 0.5], 10)  # 1 s
        x, y, heading = world.poses()[0, 0]
    yaw_rate = (0.04 - -0.04) / 0.053  # (v_right - v_left) / axis
    assert np.hypot(x, y) < 1e-3
    assert heading == pytest.approx(yaw_rate * 1.0, rel=0.03)


@pytest.mark.parametrize("approach_deg", [0, 30, 60, 89])
def test_no_tunnelling_into_walls_at_full_speed(scene_file, approach_deg):
    text = f"""
    name: box
    arena: {{size: [0.4, 0.4]}}
    robots:
      - model: khepera
        pose: [0.0, 0.0, {approach_deg}]
    control_dt: 0.1
    physics_dt: 0.05
    """
    inner_face = 0.2 - 0.005  # half the arena minus half the wall thickness
    with world_from(scene_file, text) as world:
        world.reset([0])
        deepest = 0.0
        for _ in range(100):  # 10 s pressing into the walls at full speed
            run(world, [1.0, 1.0], 1)
            x, y, _ = world.poses()[0, 0]
            deepest = max(deepest, abs(x), abs(y))
        resting = np.abs(world.poses()[0, 0, :2]).max()
    # Bullet lets a fast oblique approach sink up to half a physics step's travel
    # (4 mm here) before pushing the robot back out; it never gets through…
    assert deepest - (inner_face - 0.0275) < 0.0025
    # …and pressed against the wall it rests with its rim within 1 mm of the face.
    assert abs(resting - (inner_face - 0.0275)) < 1e-3


def test_ir_zero_out_of_range_and_rising_toward_a_wall(scene_file):
    readings = []
    gaps = [0.10, 0.045, 0.035, 0.025, 0.015, 0.005]
    for gap in gaps:
        x = 0.195 - 0.0275 - gap  # the wall's inner face is at x = 0.195
        text = f"""
        name: wall
        arena: {{size: [0.4, 0.4]}}
        robots:
          - model: khepera
            pose: [{x}, 0.0, 0]
        """
        with world_from(scene_file, text) as world:
            obs = world.reset([0])
        readings.append(obs["ir"][0, 0])
    front = np.array([r[2:4].max() for r in readings])
    assert front[0] == 0.0 and front[1] == 0.0
    assert np.all(np.diff(front[1:]) > 0), front
    assert front[-1] == pytest.approx(1 - 0.005 / 0.045, abs=0.02)
    assert readings[-1][6:].max() == 0.0  # the rear sensors see nothing


LIGHT = """
name: light
arena: {{size: [1.0, 1.0]}}
lights: [{{position: [{lx}, {ly}, 0.03]}}]
{walls}
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
"""


def test_light_highest_on_the_side_facing_the_light(scene_file):
    with world_from(scene_file, LIGHT.format(lx=0.2, ly=0.0, walls="")) as world:
        ahead = world.reset([0])["light"][0, 0]
    with world_from(scene_file, LIGHT.format(lx=0.0, ly=0.2, walls="")) as world:
        left = world.reset([0])["light"][0, 0]
    assert ahead[2:4].min() > max(ahead[[0, 5, 6, 7]].max(), 0.1)
    assert ahead[6:].max() == 0.0  # behind the rear sensors' field of view
    assert left.argmax() == 0 and left[0] > left[5]


def test_light_occluded_by_a_wall(scene_file):
    wall = "obstacles: [{shape: box, position: [0.1, 0.0], size: [0.01, 0.2], height: 0.1}]"
    with world_from(scene_file, LIGHT.format(lx=0.2, ly=0.0, walls=wall)) as world:
        behind_wall = world.reset([0])["light"][0, 0]
    assert behind_wall.max() == 0.0


def test_battery_drains_while_moving_and_refills_on_the_charger(scene_file):
    with world_from(scene_file, OPEN) as world:
        world.reset([0])
        run(world, [1.0, 1.0], 100)  # 10 s at full speed: 40 s of life
        moving = world.observations()["battery"][0, 0, 0]
        world.reset([0])
        run(world, [0.0, 0.0], 100)  # 10 s standing: 60 s of life
        idle = world.observations()["battery"][0, 0, 0]
    assert moving == pytest.approx(1 - 10 / 40, abs=1e-9)
    assert idle == pytest.approx(1 - 10 / 60, abs=1e-9)

    with load_world("recharge") as world:
        world.reset([0])
        charger = world.scene.zones[0].position
        world._poses[0, 0, :2] = charger  # park on the charger (test-only teleport)
        world._clients[0].bodies[0].set_pose(*charger, 0.0)
        world.set_battery(0.2)
        obs = run(world, [0.0, 0.0], 1)
        assert world.events()["on_charger"][0, 0] and obs["floor"][0, 0, 0] == 1.0
        obs = run(world, [0.0, 0.0], 39)  # 0.8 of a charge takes 4 s: not yet full…
        assert obs["battery"][0, 0, 0] < 1.0
        obs = run(world, [0.0, 0.0], 3)  # …and full within a few more steps
        assert obs["battery"][0, 0, 0] == pytest.approx(1.0)


def test_empty_battery_stops_the_robot(scene_file):
    with world_from(scene_file, OPEN) as world:
        world.reset([0])
        world.set_battery(0.0)
        run(world, [1.0, 1.0], 10)
        assert np.hypot(*world.poses()[0, 0, :2]) < 1e-4
        assert world.events()["battery_empty"][0, 0]


def test_type1_robot_is_data_not_code():
    with load_world("coverage_a") as world:
        world.reset([0])
        assert world.model.name == "type1" and world.model.ir.range == 0.2
        run(world, [1.0, 1.0], 10)  # 1 s at 0.5 m/s along the top of the arena
        x, y, _ = world.poses()[0, 0]
    assert x == pytest.approx(-1.3 + 0.5, rel=0.02) and y == pytest.approx(1.3, abs=1e-3)
