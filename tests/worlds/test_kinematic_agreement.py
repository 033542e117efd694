"""The kinematic engine agrees with the pybullet engine: channels, sensors, motion, noise.

Tolerances, and why (measured on every shipped scene, 48 random poses each):

- IR on walls and boxes' faces: the same hit fractions to 1e-9 (pybullet's box ray
  test is exact; both engines cast the same rays). Near box corners and on cylinders
  pybullet differs: its boxes have 1 mm rounded edges (the collision margin) and its
  cylinder ray test (GJK) makes cylinders up to ~1 mm fatter at grazing incidence, so
  a grazing ray may hit in one engine and miss in the other. In every scene at least
  90 % of IR readings agree to 1e-6 and 95 % to 0.005, the mean difference is below
  0.002; an arena's closed outline alone (no corner a ray can graze) agrees to 1e-9
  everywhere — wall segments inside it have free ends, box corners like any box's. (Poses keep
  2 cm from movable
  objects: pybullet hits a 25 mm object up to 1 mm off its rim, which can turn a miss
  into a reading.) The largest difference depends on the response: with the linear
  formula none exceeds 0.1 (4.5 mm of the 45 mm range); the calibrated Khepera's table
  (``khepera_calibrated``) falls by ~0.09 a millimetre between 20 and 30 mm, so the same
  grazing hits differ by up to 0.28 (cluttered; 0.26 discrim, 0.10 collect_large, the
  rest below 0.05).
- light, floor, camera: 1e-9 (the same formulas on the same geometry; the camera on
  the line scene, where its pixels see walls and the stripe face-on).
- motion in free space: 10 s of random open-loop commands end within 1e-6 m and 1e-6
  rad of pybullet's trajectory (both are the same Euler update; measured 1e-17).
- noise: the same seeds give the same noise values (numpy's PCG64 runs in the kernel).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from kinematic_helpers import free_poses, noiseless, place_kinematic, place_pybullet

from evosub.robots.model import RobotModel
from evosub.spec.reader import load
from evosub.spec.scenes import load_scene, stock_scenes
from evosub.spec.stock import stock_path
from evosub.worlds.bullet import BulletWorld
from evosub.worlds.kinematic import KinematicWorld
from evosub.worlds.protocol import World as WorldProtocol

SCENES = stock_scenes()
BATCH = 48


@pytest.mark.parametrize("name", SCENES)
def test_same_channels_actuators_and_shapes(name):
    scene, _, _ = load_scene(name)
    with BulletWorld(scene, 2) as ref, KinematicWorld(scene, 2) as kin:
        assert kin.channels == ref.channels
        assert kin.actuators == ref.actuators
        a, b = ref.reset([3, 4]), kin.reset([3, 4])
        assert list(a) == list(b)
        for key in a:
            assert a[key].shape == b[key].shape and b[key].dtype == a[key].dtype
        ea, eb = ref.events(), kin.events()
        assert list(ea) == list(eb)
        for key in ea:
            assert ea[key].shape == eb[key].shape and ea[key].dtype == eb[key].dtype, key
        assert kin.object_positions().shape == ref.object_positions().shape


def calibrated_ir(scene):
    """The scene with every robot the Khepera of the calibrated IR response."""
    model = load(RobotModel, stock_path("robot model", "khepera_calibrated"))[0]
    return replace(scene, robots=tuple(replace(r, model=model) for r in scene.robots))


@pytest.mark.parametrize("response", ["linear", "calibrated"])
@pytest.mark.parametrize("name", SCENES)
def test_readings_at_fixed_poses(name, response):
    scene = noiseless(load_scene(name)[0])
    if response == "calibrated":
        scene = calibrated_ir(scene)
    rng = np.random.default_rng(len(name))
    with BulletWorld(scene, BATCH) as ref, KinematicWorld(scene, BATCH) as kin:
        ref.reset(list(range(BATCH)))
        kin.reset(list(range(BATCH)))
        np.testing.assert_array_equal(kin.object_positions(), ref.object_positions())
        np.testing.assert_array_equal(kin.poses(), ref.poses())
        poses = free_poses(scene, kin.object_positions(), BATCH, rng,
                           others=kin.poses()[:, 1:, :2])
        if scene.robots[0].constraint == "line":
            poses[..., 1:] = 0.0
        poses = np.concatenate([poses, kin.poses()[:, 1:]], axis=1)  # the others stay put
        a, b = place_pybullet(ref, poses), place_kinematic(kin, poses)
    ir = np.abs(a["ir"] - b["ir"])
    if not (scene.obstacles or scene.objects or scene.arena.walls or len(scene.robots) > 1):
        assert ir.max() < 1e-9
    assert (ir < 1e-6).mean() >= 0.9 and (ir < 0.005).mean() >= 0.95, ir.mean()
    assert ir.max() < (0.1 if response == "linear" else 0.3) and ir.mean() < 0.002, (
        ir.max(), ir.mean())
    for key in a:
        if key == "camera" and len(scene.robots) > 1:
            # another robot is a cylinder: a pixel grazing its rim may hit it in one engine
            # only (pybullet's cylinders are up to ~1 mm fatter at grazing incidence, as for IR)
            cam = scene.robots[0].camera
            pixel = 1 / (cam.pixels // cam.sectors)
            diff = np.abs(b[key] - a[key])
            assert diff.max() <= pixel + 1e-9 and (diff < 1e-9).mean() > 0.95, diff.max()
        elif key != "ir":
            np.testing.assert_allclose(b[key], a[key], atol=1e-9, rtol=0, err_msg=key)


def test_camera_sees_what_pybullet_sees_from_anywhere(scene_file):
    scene = noiseless(load_scene(scene_file(LINE_FREE))[0])
    rng = np.random.default_rng(1)
    with BulletWorld(scene, BATCH) as ref, KinematicWorld(scene, BATCH) as kin:
        ref.reset(list(range(BATCH)))
        kin.reset(list(range(BATCH)))
        poses = free_poses(scene, kin.object_positions(), BATCH, rng)
        a, b = place_pybullet(ref, poses), place_kinematic(kin, poses)
    diff = np.abs(a["camera"] - b["camera"])
    # a pixel is 1/21 of a sector: at most one pixel grazing the stripe's edge may differ
    assert diff.max() <= 1 / 21 + 1e-9 and (diff < 1e-9).mean() > 0.95
    assert np.ptp(b["camera"]) > 0.5  # the views differ: the check is not vacuous


# The line scene with a free robot (turning), so the camera looks all around.
LINE_FREE = """
name: line_free
arena: {size: [0.80, 0.30], colour: [1.0, 1.0, 1.0]}
obstacles:
  - {shape: box, position: [0.392, 0.0], size: [0.01, 0.06], colour: [0.0, 0.0, 0.0]}
  - {shape: cylinder, position: [0.0, 0.08], radius: 0.02, colour: [0.3, 0.3, 0.3]}
lights:
  - position: [-0.37, 0.0, 0.04]
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
    camera: {pixels: 64, fov: 36, sectors: 3}
"""


OPEN = """
name: open
arena: {size: [4.0, 4.0]}
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
"""


def test_open_loop_trajectory_matches_pybullet(scene_file):
    scene, _, _ = load_scene(scene_file(OPEN))
    commands = np.random.default_rng(7).uniform(-1, 1, size=(100, 1, 1, 2))
    with BulletWorld(scene, 1) as ref, KinematicWorld(scene, 1) as kin:
        ref.reset([0])
        kin.reset([0])
        worst = 0.0
        for cmd in commands:  # 10 s at 0.1 s steps
            ref.step({"wheels": cmd})
            kin.step({"wheels": cmd})
            d = ref.poses() - kin.poses()
            worst = max(worst, float(np.hypot(d[..., 0], d[..., 1]).max()))
        heading = np.angle(np.exp(1j * (ref.poses()[..., 2] - kin.poses()[..., 2])))
    assert worst < 1e-6 and np.abs(heading).max() < 1e-6


def test_battery_and_events_match_pybullet():
    scene, _, _ = load_scene("recharge")
    rng = np.random.default_rng(3)
    with BulletWorld(scene, 2) as ref, KinematicWorld(scene, 2) as kin:
        ref.reset([5, 6])
        kin.reset([5, 6])
        for _ in range(30):
            cmd = {"wheels": rng.uniform(-1, 1, size=(2, 1, 2))}
            a, b = ref.step(cmd), kin.step(cmd)
        np.testing.assert_array_equal(a["battery"], b["battery"])
        for key in ("zone", "on_charger", "battery_empty", "wheels"):
            np.testing.assert_array_equal(ref.events()[key], kin.events()[key])


@pytest.mark.parametrize("name", ["tmaze", "line"])
def test_same_noise_stream_as_pybullet(name):
    """With noise on, the same seeds draw the very same noise values in both engines."""
    scene, _, _ = load_scene(name)
    seeds = [11, 12, 13]
    with BulletWorld(scene, 3) as ref, KinematicWorld(scene, 3) as kin:
        a, b = ref.reset(seeds), kin.reset(seeds)
        for _ in range(3):
            for key in a:
                np.testing.assert_allclose(b[key], a[key], atol=1e-9, rtol=0, err_msg=key)
            cmd = {"wheels": np.zeros((3, 1, 2))}
            a, b = ref.step(cmd), kin.step(cmd)


def test_implements_the_world_protocol():
    with KinematicWorld(load_scene("discrim")[0], 1) as world:
        assert isinstance(world, WorldProtocol)


def test_switching_zones_as_pybullet_does():
    scene, _, _ = load_scene("line")
    with BulletWorld(scene, 2) as ref, KinematicWorld(scene, 2) as kin:
        for world in (ref, kin):
            world.reset([1, 2])
            for _ in range(15):
                world.step({"wheels": np.full((2, 1, 2), 1.0)})  # toward the right end
            world.set_zone_enabled("reward_right", np.array([True, False]))
        for key in ("floor", "camera", "ir"):
            np.testing.assert_allclose(
                kin.observations()[key], ref.observations()[key], atol=1e-9, err_msg=key
            )
        for key in ("zone", "on_reward"):
            np.testing.assert_array_equal(kin.events()[key], ref.events()[key])
