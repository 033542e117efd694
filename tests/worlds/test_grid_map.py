"""ROS map_server maps: a map file loads into the same scene as its hand-written walls, and a bad
map file is one line naming its file, line and key (the real CLI, exit status 2)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from fleet_helpers import walled, write_map

from evosub.spec.scenes import load_scene
from evosub.worlds.engines import make_world
from evosub.worlds.grid import rectangles

EVOSUB = [sys.executable, "-m", "evosub.cli"]
ROBOT = """robots:
  - model: khepera
    pose: [0.055, -0.05, 5.0]
"""


def _room() -> np.ndarray:
    """A 1 x 1 m room of 5 cm pixels: a one-pixel wall all round and a 20 cm block."""
    solid = walled(20, 20)
    solid[8:12, 12:16] = True  # image rows 8-11 = grid rows 8-11 (20 - 12 ... 20 - 8)
    return solid


HAND_WRITTEN = """name: room
arena: {}
obstacles:
  - {shape: box, position: [0.0, -0.475], size: [1.0, 0.05]}
  - {shape: box, position: [-0.475, 0.0], size: [0.05, 0.9]}
  - {shape: box, position: [0.475, 0.0], size: [0.05, 0.9]}
  - {shape: box, position: [0.2, 0.0], size: [0.2, 0.2]}
  - {shape: box, position: [0.0, 0.475], size: [1.0, 0.05]}
""" + ROBOT


def test_rectangles_cover_exactly_the_solid_cells():
    rng = np.random.default_rng(3)
    solid = rng.random((30, 41)) < 0.3
    covered = np.zeros_like(solid, dtype=int)
    for r0, r1, c0, c1 in rectangles(solid):
        covered[r0:r1, c0:c1] += 1
    np.testing.assert_array_equal(covered, solid.astype(int))  # every cell once, no more
    assert len(rectangles(walled(20, 20))) == 4  # a border is four boxes, not 76 cells


@pytest.mark.parametrize("engine", ["kinematic", "pybullet"])
def test_a_ros_map_loads_into_the_same_scene_as_its_hand_written_walls(tmp_path, engine):
    write_map(tmp_path, _room(), 0.05, origin=(-0.5, -0.5))
    (tmp_path / "mapped.yaml").write_text("name: room\narena: {}\nmap: room.yaml\n" + ROBOT)
    (tmp_path / "hand.yaml").write_text(HAND_WRITTEN)
    mapped, _, _ = load_scene(tmp_path / "mapped.yaml")
    hand, _, _ = load_scene(tmp_path / "hand.yaml")
    assert len(mapped.solids) == len(hand.solids) == 5
    for a, b in zip(mapped.solids, hand.solids):  # the same walls, to rounding
        np.testing.assert_allclose([*a.position, *a.size], [*b.position, *b.size], atol=1e-12)
        assert (a.shape, a.height, a.colour) == (b.shape, b.height, b.colour)
    rng = np.random.default_rng(0)
    wheels = rng.uniform(-1, 1, (12, 1, 1, 2))
    readings = []
    for scene in (mapped, hand):
        with make_world(scene, 1, engine) as world:
            run = [world.reset([5])]
            run += [world.step({"wheels": w}) for w in wheels]
            readings.append(run)
    assert readings[0][0]["ir"].max() > 0.05  # the block is in view: the test sees walls
    for a, b in zip(*readings):  # the same readings (the boxes' centres differ by 1e-17 m)
        for key in a:
            np.testing.assert_allclose(a[key], b[key], atol=1e-9, err_msg=key)


BAD = [
    # (what is changed in the map file, the line and key the error must name, words in it)
    ("image: room.pgm", "image: gone.pgm", "room.yaml:1: image:", "does not exist"),
    ("free_thresh: 0.196", "free_thresh: 0.7", "room.yaml:6: free_thresh:",
     "expected free_thresh < occupied_thresh"),
    ("occupied_thresh: 0.65", "occupied_thresh: 1.5", "room.yaml:5: occupied_thresh:",
     "expected in [0, 1]"),
    ("negate: 0", "negate: 0\nresolutoin: 0.05", "room.yaml:5: resolutoin:", "unknown key"),
    ("resolution: 0.05", "resolution: fine", "room.yaml:2: resolution:", "expected a number"),
]


@pytest.mark.parametrize(("old", "new", "where", "what"), BAD, ids=[b[1][:20] for b in BAD])
def test_a_bad_map_file_is_one_line_with_its_line(tmp_path, old, new, where, what):
    path = write_map(tmp_path, _room(), 0.05, origin=(-0.5, -0.5))
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    scene = tmp_path / "scene.yaml"
    scene.write_text("name: room\narena: {}\nmap: room.yaml\n" + ROBOT)
    done = subprocess.run([*EVOSUB, "validate", str(scene)], capture_output=True, text=True,
                          timeout=120)
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert lines[0].startswith(f"{tmp_path / where}"), lines[0]
    assert what in lines[0]


def test_a_missing_map_file_is_named_at_the_scene_s_map_key(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text("name: room\narena: {}\nmap: nowhere.yaml\n" + ROBOT)
    done = subprocess.run([*EVOSUB, "validate", str(scene)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().startswith(f"{scene}:3: map: map file")
    assert "does not exist" in done.stderr and len(done.stderr.splitlines()) == 1
