"""The predator–prey world of the evolution-and-learning chapter §1.4, in both engines: the scene,
the prey's doubled speed, the `contact` event against hand-placed robots, the predator's camera
seeing the prey."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from kinematic_helpers import noiseless, place_kinematic, place_pybullet

from evosub.spec.scenes import load_scene
from evosub.worlds.bullet import BulletWorld
from evosub.worlds.contact import TOLERANCE, robot_contact
from evosub.worlds.kinematic import KinematicWorld

ENGINES = {"pybullet": BulletWorld, "kinematic": KinematicWorld}
PLACE = {"pybullet": place_pybullet, "kinematic": place_kinematic}
R = 0.0275  # Khepera radius


@pytest.fixture(scope="module")
def scene():
    return noiseless(load_scene("predator_prey")[0])


def test_scene_is_the_chapters_arena(scene):
    predator, prey = (r.model for r in scene.robots)
    assert prey.max_speed == 2 * predator.max_speed
    assert predator.ir.range == prey.ir.range == 0.03
    cam = scene.robots[0].camera
    assert cam is not None and scene.robots[1].camera is None
    assert (cam.pixels, cam.sectors, cam.fov) == (35, 5, 36.0)
    assert np.diff(cam.sector_starts()).tolist() == [7, 7, 7, 7]
    inside = scene.arena.size[0] - scene.arena.wall_thickness
    assert inside == pytest.approx(0.47) and scene.arena.colour == (1.0, 1.0, 1.0)
    assert scene.control_dt == 0.1
    # fig. 1.12: prey in the left half, predator in the right half, orientations random
    assert scene.robots[1].pose[0] < 0 < scene.robots[0].pose[0]
    assert all(r.randomise.heading == 180 for r in scene.robots)
    res = subprocess.run([sys.executable, "-m", "evosub.cli", "validate", "predator_prey"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.startswith("ok"), res.stdout + res.stderr


@pytest.mark.parametrize("engine", ENGINES)
def test_prey_runs_twice_as_fast_as_the_predator(scene, engine):
    with ENGINES[engine](scene, 1) as world:
        world.reset([0])
        # both in open floor, facing +y, apart: 5 steps at full speed stay clear of everything
        PLACE[engine](world, np.array([[[0.1, -0.15, np.pi / 2], [-0.1, -0.15, np.pi / 2]]]))
        start = world.poses()[0, :, :2].copy()
        for _ in range(5):
            world.step({"wheels": np.ones((1, 2, 2))})
        run = np.linalg.norm(world.poses()[0, :, :2] - start, axis=1)
    assert run[0] == pytest.approx(5 * 0.1 * 0.08, rel=1e-3)
    assert run[1] == pytest.approx(2 * run[0], rel=1e-3)


@pytest.mark.parametrize("engine", ENGINES)
def test_contact_event_against_hand_placed_robots(scene, engine):
    gaps = [0.0, 0.5 * TOLERANCE, 3 * TOLERANCE, 0.1]
    poses = np.array([[[g / 2 + R, 0.0, 0.0], [-g / 2 - R, 0.0, 1.0]] for g in gaps])
    with ENGINES[engine](scene, len(gaps)) as world:
        world.reset(list(range(len(gaps))))
        PLACE[engine](world, poses)
        contact = world.events()["contact"]
        assert contact.shape == (len(gaps), 2) and contact.dtype == bool
        np.testing.assert_array_equal(contact, [[1, 1], [1, 1], [0, 0], [0, 0]])
        # a wall is no robot: pressed against a wall, collision but no contact
        PLACE[engine](world, np.array([[[0.235 - R, 0.0, 0.0], [-0.1, 0.0, 0.0]]] * len(gaps)))
        world.step({"wheels": np.tile([[[1.0, 1.0], [0.0, 0.0]]], (len(gaps), 1, 1))})
        assert world.events()["collision"][:, 0].all()
        assert not world.events()["contact"].any()


@pytest.mark.parametrize("engine", ENGINES)
def test_robots_driven_into_each_other_touch_in_both_engines(scene, engine):
    """Head-on at full speed: the engines stop them against each other, and `contact` holds."""
    with ENGINES[engine](scene, 1) as world:
        world.reset([0])
        PLACE[engine](world, np.array([[[0.06, 0.0, np.pi], [-0.06, 0.0, 0.0]]]))
        seen = []
        for _ in range(8):
            world.step({"wheels": np.ones((1, 2, 2))})
            seen.append(world.events()["contact"][0].copy())
        d = np.linalg.norm(np.diff(world.poses()[0, :, :2], axis=0))
    assert not seen[0].any()  # 12 cm apart, closing at 2.4 cm a step: no contact yet
    assert np.all(seen[-3:])  # then pressed together
    # the kinematic engine never lets discs overlap; pybullet's solver lets two servos pushing
    # head-on sink into each other (measured: 3 mm), which the rule counts as touching too
    overlap = 0.0 if engine == "kinematic" else 0.005
    assert 2 * R - overlap - 1e-9 <= d <= 2 * R + TOLERANCE


def bearing_poses(degrees: list[float], distance: float = 0.3) -> np.ndarray:
    """The predator at (0.15, 0) facing −x; the prey ``distance`` away at each bearing."""
    out = []
    for deg in degrees:
        b = np.pi + np.radians(deg)  # the predator's heading is pi; bearings counter-clockwise
        out.append([[0.15, 0.0, np.pi],
                    [0.15 + distance * np.cos(b), distance * np.sin(b), 0.0]])
    return np.array(out)


@pytest.mark.parametrize("engine", ENGINES)
def test_the_predators_camera_sees_the_prey_black_on_white_walls(scene, engine):
    sectors = [14.4, 7.2, 0.0, -7.2, -14.4]  # the five sectors' centres, left to right
    poses = bearing_poses([*sectors, 60.0])  # and one out of sight
    with ENGINES[engine](scene, len(poses)) as world:
        world.reset(list(range(len(poses))))
        cam = PLACE[engine](world, poses)["camera"]
    predator, prey = cam[:, 0], cam[:, 1]
    np.testing.assert_array_equal(prey, 0.0)  # no camera on the prey
    np.testing.assert_array_equal(np.argmin(predator[:5], axis=1), range(5))
    assert predator[np.arange(5), range(5)].max() < 0.2  # the prey's sector is dark
    np.testing.assert_allclose(predator[5], 1.0)  # out of sight: white walls only
    # the prey 10.5 deg wide at 30 cm: two sectors away from it see only walls
    for k in range(5):
        far = [j for j in range(5) if abs(j - k) >= 2]
        np.testing.assert_allclose(predator[k, far], 1.0)


def test_contact_rule_is_symmetric_and_ignores_a_robot_alone():
    xy = np.array([[[0.0, 0.0], [0.05, 0.0], [0.5, 0.5]]])
    radii = np.array([0.0275, 0.0275, 0.0275])
    np.testing.assert_array_equal(robot_contact(xy, radii), [[True, True, False]])
    assert not robot_contact(xy[:, :1], radii[:1]).any()


EXPERIMENT = """name: pp
world: {scene}
episode: {{engine: kinematic, steps: 500, control_dt: 0.1}}
architecture:
  modules:
    - name: predator
      type: module
      activation: {{inputs: [], recurrent: false, params: [10.0], evolve: false}}
      config:
        generator:
          class: recurrent_perceptron
          config:
            inputs: [camera, ir]
            channel_widths: {{camera: 5}}
            invert: [camera]
            synapses: {synapses}
task: {{name: pursuit}}
evolution: {{population: 4, generations: 1, genome: {{encoding: binary, bits: 8}}}}
"""


def test_the_predators_network_validates_against_the_scene_and_a_bad_condition_is_one_line(
    tmp_path,
):
    scene = load_scene("predator_prey")[2].file
    for synapses, code in (("hebb", 0), ("plastic", 2)):
        path = tmp_path / f"{synapses}.yaml"
        path.write_text(EXPERIMENT.format(scene=scene, synapses=synapses))
        res = subprocess.run([sys.executable, "-m", "evosub.cli", "validate", str(path)],
                             capture_output=True, text=True, timeout=120)
        assert res.returncode == code, res.stdout + res.stderr
    lines = (res.stdout + res.stderr).strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}:9: architecture.modules[0].config")
    assert "synapses must be one of genetic, noise, hebb" in lines[0]


@pytest.mark.parametrize("engine", ENGINES)
def test_each_robot_is_a_solid_the_others_ir_sees(scene, engine):
    """The prey faces the predator 15 mm away, half its 3 cm IR range: its two front sensors
    read about 0.5 (the linear response at the nearest of their rays), the rear ones nothing."""
    gap = 0.015
    with ENGINES[engine](scene, 1) as world:
        world.reset([0])
        ir = PLACE[engine](world, np.array([[[0.0, 0.0, 0.0], [-2 * R - gap, 0.0, 0.0]]]))["ir"]
    prey = ir[0, 1]
    assert prey[2] == pytest.approx(prey[3], abs=1e-4)  # pybullet: its cylinder ray test (GJK)
    assert 0.45 <= prey[2] <= 0.5 + 1e-9
    np.testing.assert_array_equal(prey[[0, 5, 6, 7]], 0.0)
    predator = ir[0, 0]
    np.testing.assert_array_equal(predator[[2, 3]], 0.0)  # the prey is behind the predator
    assert predator[6] > 0.3 and predator[7] > 0.3
