"""Bad scene files are refused with FILE:LINE: key: message, exit status 2."""

from __future__ import annotations

import pytest

from evosub.cli import main
from evosub.spec.reader import SpecError
from evosub.spec.scenes import load_scene

GOOD = """
name: ok
arena:
  size: [0.6, 0.5]
zones:
  - name: charger
    kind: charger
    shape: circle
    position: [0.2, 0.1]
    radius: 0.05
robots:
  - model: khepera
    pose: [0.0, 0.0, 0]
"""

CASES = {
    "unknown key": (
        GOOD.replace("  size: [0.6, 0.5]", "  size: [0.6, 0.5]\n  colour_of: red"),
        4,
        "arena.colour_of",
        "unknown key",
    ),
    "wrong type": (
        GOOD.replace("radius: 0.05", "radius: big"),
        9,
        "zones[0].radius",
        "expected a number",
    ),
    "missing field": (
        GOOD.replace("    pose: [0.0, 0.0, 0]\n", ""),
        11,
        "robots[0].pose",
        "missing required key",
    ),
    "negative radius": (
        GOOD.replace("radius: 0.05", "radius: -0.05"),
        9,
        "zones[0].radius",
        "must be > 0",
    ),
    "inside a wall": (
        GOOD.replace("pose: [0.0, 0.0, 0]", "pose: [0.29, 0.0, 0]"),
        12,
        "robots[0].pose",
        "inside a wall",
    ),
    "wrong list length": (
        GOOD.replace("size: [0.6, 0.5]", "size: [0.6]"),
        3,
        "arena.size",
        "list of 2 values",
    ),
    "unknown robot": (
        GOOD.replace("model: khepera", "model: roomba"),
        11,
        "robots[0].model",
        "no stock robot model",
    ),
    "bad literal": (GOOD.replace("kind: charger", "kind: lava"), 6, "zones[0].kind", "not allowed"),
    "bad yaml": (GOOD.replace("  size: [0.6, 0.5]", "  size: [0.6, 0.5"), 4, "", "invalid YAML"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_error_names_file_line_and_key(scene_file, case):
    text, line, key, words = CASES[case]
    path = scene_file(text)
    with pytest.raises(SpecError) as info:
        load_scene(path)
    err = info.value
    assert (err.file, err.line) == (str(path), line), str(err)
    assert err.key == key and words in err.message, str(err)
    assert str(err).startswith(f"{path}:{line}: ")


def test_validate_says_ok_or_the_line_and_exits_2(scene_file, capsys):
    good = scene_file(GOOD, "good.yaml")
    assert main(["validate", str(good)]) == 0
    assert capsys.readouterr().out.strip() == "ok (world)"
    bad = scene_file(CASES["negative radius"][0], "bad.yaml")
    assert main(["validate", str(bad)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert lines == [
        f"{bad}:9: zones[0].radius: must be > 0, got -0.05 (expected a positive number)"
    ]
    assert "Traceback" not in captured.err


def test_validate_refuses_a_file_of_unknown_kind_and_a_missing_file(scene_file, capsys, tmp_path):
    assert main(["validate", str(scene_file("just: text\n"))]) == 2
    assert "cannot tell what this file is" in capsys.readouterr().err
    assert main(["validate", str(tmp_path / "nope.yaml")]) == 2
    assert "cannot read file" in capsys.readouterr().err


def test_physics_step_too_long_for_the_walls_is_refused(scene_file):
    text = GOOD + "physics_dt: 0.1\ncontrol_dt: 0.1\n"
    with pytest.raises(SpecError) as info:
        load_scene(scene_file(text))
    assert info.value.key == "physics_dt" and info.value.line == 13


@pytest.mark.parametrize("name", ["recharge", "collect", "corridor", "tmaze", "coverage_a"])
def test_every_stock_scene_validates(name, capsys):
    from evosub.spec.scenes import scene_path

    assert main(["validate", str(scene_path(name))]) == 0
