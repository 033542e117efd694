"""Names and folders a newcomer gets wrong, as a real process reports them: one stderr line that
says what was expected (and the closest name), exit status 2, nothing written."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

EVOSUB = [sys.executable, "-m", "evosub.cli"]
ROOT = Path(__file__).resolve().parents[2]


def fails(*args: str, cwd: Path | None = None) -> str:
    """The one stderr line of a command that must fail with exit status 2."""
    done = subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=180,
                          cwd=cwd)
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1, (done.returncode, done.stderr)
    return lines[0]


def test_a_mistyped_stock_name_gets_the_closest_one():
    line = fails("validate", "rechrge")
    assert line.startswith("rechrge: no such file or stock name (did you mean 'recharge'")
    assert "stock robot models: khepera" in line and ":1:" not in line
    assert "did you mean 'ctrnn_tmaze'" in fails("replay", "ctrnn_tmze", "--out", "x")


@pytest.mark.parametrize("command", ["replay", "export", "graph"])
def test_a_missing_run_folder_is_named_as_such(tmp_path, command):
    (tmp_path / "runs" / "collect").mkdir(parents=True)
    line = fails(command, "runs/colect", cwd=tmp_path)
    assert line.startswith("runs/colect: no such run folder (did you mean 'runs/collect'?)")
    assert "--out is required" not in line and "Is a directory" not in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]


def test_a_misspelt_module_in_a_stage_and_a_link(tmp_path):
    text = (ROOT / "experiments" / "recharge.yaml").read_text()
    stage = tmp_path / "stage.yaml"
    stage.write_text(text.replace("modules: [wander, follow_light,", "modules: [wandr, "
                                                                    "follow_light,"))
    line = fails("validate", str(stage))
    assert "stages[0].modules[0]: unknown module 'wandr' (did you mean 'wander'?" in line
    assert line.startswith(f"{stage}:")
    link = tmp_path / "link.yaml"
    link.write_text(text.replace("{from: avoid, to: wander}", "{from: avoid, to: wandr}"))
    line = fails("validate", str(link))
    assert "links[3].to: link to unknown module 'wandr' (did you mean 'wander'?" in line


def test_stage_flag_names_the_command_line_and_the_file_s_stages(tmp_path):
    line = fails("evolve", "collect", "--stage", "colect", "--out", str(tmp_path / "x"))
    assert line == ("--stage: 'colect' is not a stage of collect.yaml (did you mean 'collect'? "
                    "expected one of: recharge, collect)")


def test_flags_that_do_not_apply_are_errors(tmp_path):
    line = fails("evolve", "esp_avoid", "--population", "5", "--out", str(tmp_path / "esp"))
    assert line.startswith("--population: esp_avoid.yaml evolves with ESP")
    assert "evolution.esp.population" in line
    line = fails("replay", "recharge", "--epoch", "2", "--out", str(tmp_path / "r"))
    assert line == "--epoch: recharge.yaml has 1 epoch(s) per episode (expected 0 to 0, got 2)"
    assert not (tmp_path / "esp").exists() and not (tmp_path / "r").exists()


def test_validate_takes_stock_names_and_robot_models():
    for name, kind in (("recharge", "experiment"), ("tmaze", "world"),
                       ("khepera", "robot model"),
                       (str(ROOT / "robots" / "models" / "type1.yaml"), "robot model")):
        done = subprocess.run([*EVOSUB, "validate", name], capture_output=True, text=True,
                              timeout=180)
        assert (done.returncode, done.stdout) == (0, f"ok ({kind})\n"), done.stderr


def test_what_is_wrong_inside_an_inline_model_and_a_champion_too_deep_say_what_was_expected(
        tmp_path):
    """Issue 16's red team: a negative radius in an inline robot model was reported as
    "expected a string or a mapping" (it is a mapping: what is wrong is inside it), and a
    champion.json nested 200,000 deep said what it was not, not what was expected."""
    model = yaml.safe_load((ROOT / "robots/models/khepera.yaml").read_text())
    model["radius"] = -1
    scene = (ROOT / "worlds/scenes/recharge.yaml").read_text()
    assert "  - model: khepera_calibrated\n" in scene
    path = tmp_path / "scene.yaml"
    path.write_text(scene.replace("  - model: khepera_calibrated\n",
                                  f"  - model: {json.dumps(model)}\n"))
    line = fails("validate", str(path))
    assert line.startswith(f"{path}:") and ": robots[0].model.radius: " in line, line
    assert "(expected a positive number)" in line, line
    run = tmp_path / "run"
    run.mkdir()
    (run / "champion.json").write_text("[" * 200_000 + "]" * 200_000)
    line = fails("export", str(run))
    assert line.startswith(f"{run / 'champion.json'}: nested too deeply") and "expected" in line
