"""The gripper module: barrier, grasp, carry, release (a scripted pick-and-place)."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.spec.scenes import load_scene
from evosub.worlds.bullet import BulletWorld

SCENE = """
name: grip
arena: {{size: [0.6, 0.45], wall_height: {wall}}}
objects:
  - {{position: [0.0, 0.0], diameter: 0.01}}
robots:
  - model: khepera
    pose: [-0.0345, 0.0, 0]
    gripper: {{}}
control_dt: 0.1
physics_dt: 0.01
"""


@pytest.fixture
def world(scene_file, request):
    scene, _, _ = load_scene(scene_file(SCENE.format(wall=getattr(request, "param", 0.025))))
    with BulletWorld(scene, 1) as w:
        w.reset([0])
        yield w


def act(world: BulletWorld, wheels, gripper, steps: int) -> dict[str, np.ndarray]:
    cmd = {"wheels": np.array([[wheels]], float), "gripper": np.array([[gripper]], float)}
    obs = {}
    for _ in range(steps):
        obs = world.step(cmd)
    return obs


def pick(world: BulletWorld) -> None:
    """The evolution-and-learning chapter's grasp: lower the arm, back until the barrier is on,
    close, lift."""
    obs = act(world, [0, 0], [1, 0], 11)
    assert obs["gripper_state"][0, 0, 0] == pytest.approx(1.0) and obs["barrier"][0, 0, 0] == 0
    for _ in range(30):
        obs = act(world, [-0.2, -0.2], [1, 0], 1)
        if obs["barrier"][0, 0, 0]:
            break
    assert obs["barrier"][0, 0, 0] == 1.0, "backing up never brought the object between the fingers"
    act(world, [0, 0], [1, 1], 6)
    assert world.events()["holding"][0, 0] == 0
    act(world, [0, 0], [0, 1], 12)


def test_pick_up_carry_and_release_outside_the_arena(world):
    pick(world)
    assert world.object_positions()[0, 0, 2] > 0.04  # lifted above the 25 mm wall
    obs = act(world, [0.6, 0.6], [0, 1], 100)  # drive to the east wall, carrying it
    assert world.events()["holding"][0, 0] == 0 and obs["barrier"][0, 0, 0] == 1.0
    assert world.poses()[0, 0, 0] > 0.3 - 0.005 - 0.0275 - 0.002  # rim at the wall
    act(world, [0, 0], [0, 0], 10)  # open the fingers
    events = world.events()
    assert events["holding"][0, 0] == -1
    x, y, z = world.object_positions()[0, 0]
    assert x > 0.3 and z == pytest.approx(0.01, abs=1e-3)  # outside, resting on the floor
    act(world, [-0.5, -0.5], [0, 0], 10)  # it stays where it was dropped
    assert world.object_positions()[0, 0, 0] == pytest.approx(x, abs=1e-3)


@pytest.mark.parametrize("world", [0.08], indirect=True)
def test_a_carried_object_still_collides(world):
    pick(world)
    released = False
    for _ in range(100):  # toward an 8 cm wall the object cannot pass over
        act(world, [0.6, 0.6], [0, 1], 1)
        released |= bool(world.events()["released"][0, 0])
    x, _, z = world.object_positions()[0, 0]
    # the wall stopped the object: it was knocked out of the gripper and lies
    # at the foot of the wall, inside the arena
    assert released and world.events()["holding"][0, 0] == -1
    assert 0.27 < x < 0.295 and z == pytest.approx(0.01, abs=1e-3)


def test_barrier_sees_objects_but_not_walls(scene_file):
    text = SCENE.format(wall=0.025).replace("pose: [-0.0345, 0.0, 0]", "pose: [0.26, 0.1, 0]")
    scene, _, _ = load_scene(scene_file(text))
    with BulletWorld(scene, 1) as world:
        world.reset([0])
        obs = act(world, [0.3, 0.3], [1, 0], 30)  # arm down, pressing on the wall
        assert obs["ir"][0, 0, 2:4].min() > 0.9
        assert obs["barrier"][0, 0, 0] == 0.0
        act(world, [0, 0], [1, 1], 6)  # closing on the wall grasps nothing
        assert world.events()["holding"][0, 0] == -1


def test_gripper_commands_need_a_gripper(scene_file):
    text = SCENE.format(wall=0.025).replace("    gripper: {}\n", "")
    scene, _, _ = load_scene(scene_file(text))
    with BulletWorld(scene, 1) as world:
        world.reset([0])
        assert "barrier" not in world.channels
        with pytest.raises(KeyError, match="gripper"):
            act(world, [0, 0], [1, 0], 1)
