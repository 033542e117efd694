"""Kinematic contacts: no penetration at any speed, sliding, blocking, pushing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evosub.spec.scenes import load_scene
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.scene import overlaps_fixed

SLACK = 1e-6  # m: what "inside" means here (the engine resolves to 1e-9)


def run(world: KinematicWorld, wheels, steps: int) -> None:
    cmd = {"wheels": np.broadcast_to(np.asarray(wheels, float), (world.batch, world.n_robots, 2))}
    for _ in range(steps):
        world.step(cmd)


def inside_anything(world: KinematicWorld) -> bool:
    """Whether any robot overlaps a wall, an obstacle, a movable object or another robot."""
    scene, poses, objects = world.scene, world.poses(), world.object_positions()
    held = world.events().get("holding", np.full(poses.shape[:2], -1))
    for i in range(world.batch):
        for k, model in enumerate(world.models):
            xy = poses[i, k, :2]
            if overlaps_fixed(scene, xy[None], model.radius - SLACK)[0]:
                return True
            for j, spec in enumerate(scene.objects):
                low = objects[i, j, 2] - spec.height / 2 > 0.031  # lifted over the body
                if j == held[i, k] or low:
                    continue
                if np.hypot(*(objects[i, j, :2] - xy)) < model.radius + spec.diameter / 2 - SLACK:
                    return True
            for q in range(k):
                gap = np.hypot(*(poses[i, q, :2] - xy)) - model.radius - world.models[q].radius
                if gap < -SLACK:
                    return True
    return False


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), name=st.sampled_from(["cluttered", "collect", "discrim"]))
def test_never_inside_a_wall_or_object(seed, name):
    scene, _, _ = load_scene(name)
    rng = np.random.default_rng(seed)
    with KinematicWorld(scene, 4) as world:
        world.reset([seed + i for i in range(4)])
        for _ in range(60):  # random commands, full speed most of the time
            wheels = np.sign(rng.uniform(-1, 1, (4, 1, 2))) * rng.uniform(0.5, 1, (4, 1, 2))
            for _ in range(3):
                world.step({"wheels": wheels})
                assert not inside_anything(world)


BOX = """
name: box
arena: {{size: [0.4, 0.4]}}
robots:
  - model: khepera
    pose: [0.0, 0.0, {heading}]
"""


@pytest.mark.parametrize("approach_deg", [0, 30, 60, 89])
def test_full_speed_into_a_wall_rests_at_its_face(scene_file, approach_deg):
    scene, _, _ = load_scene(scene_file(BOX.format(heading=approach_deg)))
    rest = 0.2 - 0.005 - 0.0275  # inner face minus the radius
    with KinematicWorld(scene, 1) as world:
        world.reset([0])
        deepest = 0.0
        for _ in range(100):
            run(world, [1.0, 1.0], 1)
            deepest = max(deepest, float(np.abs(world.poses()[0, 0, :2]).max()))
        assert world.events()["collision"][0, 0]
    assert deepest <= rest + 1e-9  # never past the face: no "sinking in" as in pybullet


def test_slides_along_a_wall_instead_of_stopping(scene_file):
    scene, _, _ = load_scene(scene_file(BOX.format(heading=30)))
    with KinematicWorld(scene, 1) as world:
        world.reset([0])
        run(world, [1.0, 1.0], 25)  # reaches the east wall
        y0 = world.poses()[0, 0, 1]
        run(world, [1.0, 1.0], 5)
        x, y, _ = world.poses()[0, 0]
    # pressed against the wall, it keeps the sine of its speed along it
    assert y - y0 == pytest.approx(0.08 * np.sin(np.radians(30)) * 0.5, rel=1e-6)
    assert x == pytest.approx(0.2 - 0.005 - 0.0275, abs=1e-9)


TWO = """
name: two
arena: {size: [1.0, 1.0]}
robots:
  - {model: khepera, pose: [-0.1, 0.0, 0]}
  - {model: khepera, pose: [0.1, 0.0, 180]}
"""


def test_robots_block_each_other(scene_file):
    scene, _, _ = load_scene(scene_file(TWO))
    with KinematicWorld(scene, 1) as world:
        world.reset([0])
        run(world, [1.0, 1.0], 40)  # head on, at full speed
        (x0, y0, _), (x1, y1, _) = world.poses()[0]
        assert world.events()["collision"][0].all()
    assert x1 - x0 == pytest.approx(0.055, abs=1e-6)  # touching, not overlapping
    assert x0 == pytest.approx(-x1, abs=1e-9)  # equal servos: neither wins


PUSH = """
name: push
arena: {size: [1.0, 1.0]}
objects: [{position: [0.05, 0.0], diameter: 0.02}]
robots:
  - {model: khepera, pose: [0.0, 0.0, 0]}
physics_dt: 0.01
"""


def test_a_robot_pushes_a_movable_object(scene_file):
    scene, _, _ = load_scene(scene_file(PUSH))
    with KinematicWorld(scene, 1) as world:
        world.reset([0])
        run(world, [0.5, 0.5], 20)  # 2 s at 40 mm/s
        x, y, _ = world.poses()[0, 0]
        ox, oy, oz = world.object_positions()[0, 0]
    assert x == pytest.approx(0.08, abs=1e-6)  # the object did not stop the robot
    assert ox == pytest.approx(x + 0.0275 + 0.01, abs=1e-6) and oy == pytest.approx(0.0)
    assert oz == pytest.approx(0.01)


def test_an_object_against_a_wall_stops_the_robot(scene_file):
    text = PUSH.replace("[0.05, 0.0], diameter: 0.02", "[0.475, 0.0], diameter: 0.02").replace(
        "[0.0, 0.0, 0]", "[0.4, 0.0, 0]"
    )
    scene, _, _ = load_scene(scene_file(text))
    with KinematicWorld(scene, 1) as world:
        world.reset([0])
        run(world, [1.0, 1.0], 20)
        x = world.poses()[0, 0, 0]
        ox = world.object_positions()[0, 0, 0]
    assert ox == pytest.approx(0.5 - 0.005 - 0.01, abs=1e-6)  # at the wall's face
    assert x == pytest.approx(ox - 0.01 - 0.0275, abs=1e-6)  # the robot behind it
