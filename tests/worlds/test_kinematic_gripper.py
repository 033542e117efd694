"""The gripper in the kinematic engine: the scripted collect of tests/robots/test_gripper.py.

Lower the arm, back until the barrier sees the object, close, lift, drive out over the
low wall, open: the events (``holding``, ``grasped``, ``released``) must mean what they
mean in pybullet — and happen at the same steps of the same script.
"""

from __future__ import annotations

import numpy as np
import pytest

from evosub.spec.scenes import load_scene
from evosub.worlds.bullet import BulletWorld
from evosub.worlds.kinematic import KinematicWorld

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

# (wheels, gripper, steps): the evolution-and-learning chapter's grasp, then carry out and release
SCRIPT = [
    ([0, 0], [1, 0], 11),  # lower the arm
    ([-0.2, -0.2], [1, 0], 8),  # back until the object is between the fingers
    ([0, 0], [1, 1], 6),  # close
    ([0, 0], [0, 1], 12),  # lift
    ([0.6, 0.6], [0, 1], 100),  # drive to the east wall and over it
    ([0, 0], [0, 0], 10),  # open: released outside
    ([-0.5, -0.5], [0, 0], 10),  # back away
]


def play(world, script=SCRIPT):
    """Run the script; per step the events and the barrier."""
    log = []
    world.reset([0])
    for wheels, gripper, steps in script:
        cmd = {"wheels": np.array([[wheels]], float), "gripper": np.array([[gripper]], float)}
        for _ in range(steps):
            obs = world.step(cmd)
            ev = world.events()
            log.append(
                (int(ev["holding"][0, 0]), bool(ev["grasped"][0, 0]), bool(ev["released"][0, 0]),
                 float(obs["barrier"][0, 0, 0]))
            )
    return np.array(log), world.object_positions()[0, 0]


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    path = tmp_path_factory.mktemp("grip") / "grip.yaml"
    path.write_text(SCENE.format(wall=0.025))
    scene, _, _ = load_scene(path)
    with BulletWorld(scene, 1) as ref, KinematicWorld(scene, 1) as kin:
        return play(ref), play(kin)


def test_collect_events_mean_the_same(logs):
    (ref, ref_obj), (kin, kin_obj) = logs
    for log in (ref, kin):
        assert log[:, 1].sum() == 1 and log[:, 2].sum() == 1  # one grasp, one release
        grasp, release = np.flatnonzero(log[:, 1])[0], np.flatnonzero(log[:, 2])[0]
        assert (log[grasp:release, 0] == 0).all() and (log[release:, 0] == -1).all()
        assert (log[:grasp, 0] == -1).all() and (log[grasp:release, 3] == 1).all()
    # the same steps: the barrier comes on, the grasp and the release happen together
    np.testing.assert_array_equal(kin[:, :3], ref[:, :3])
    np.testing.assert_array_equal(kin[:, 3], ref[:, 3])


def test_released_outside_the_arena_resting_on_the_floor(logs):
    (_, ref_obj), (_, kin_obj) = logs
    for x, _, z in (ref_obj, kin_obj):
        assert x > 0.3 and z == pytest.approx(0.01, abs=1e-3)
    assert kin_obj[0] == pytest.approx(ref_obj[0], abs=0.003)


def test_a_carried_object_still_collides(scene_file):
    scene, _, _ = load_scene(scene_file(SCENE.format(wall=0.08)))
    script = SCRIPT[:4] + [([0.6, 0.6], [0, 1], 100)]
    with KinematicWorld(scene, 1) as world:
        log, (x, _, z) = play(world, script)
    # the 8 cm wall stops the lifted object: knocked out, it lies at the wall's foot
    assert log[:, 2].any() and log[-1, 0] == -1
    assert 0.27 < x < 0.295 and z == pytest.approx(0.01, abs=1e-9)


def test_barrier_sees_objects_but_not_walls(scene_file):
    text = SCENE.format(wall=0.025).replace("pose: [-0.0345, 0.0, 0]", "pose: [0.26, 0.1, 0]")
    scene, _, _ = load_scene(scene_file(text))
    with KinematicWorld(scene, 1) as world:
        script = [([0.3, 0.3], [1, 0], 30), ([0, 0], [1, 1], 6)]
        log, _ = play(world, script)
        assert world.observations()["ir"][0, 0, 2:4].min() > 0.9
    assert (log[:, 3] == 0).all() and (log[:, 0] == -1).all()
