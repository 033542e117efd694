"""R9's experiment files validate through the real CLI, and a malformed one is one line naming
its line (the behaviour-switching paper's world, generators and tasks)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EVOSUB = [sys.executable, "-m", "evosub.cli"]
ROOT = Path(__file__).resolve().parents[2]
FILES = ["r9_avoid_4", "r9_avoid_10", "r9_switch", "r9_switch_evosub", "r9_qlearning"]


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=180)


def test_every_r9_file_validates():
    for name in FILES:
        done = _run("validate", str(ROOT / "experiments" / f"{name}.yaml"))
        assert done.returncode == 0 and done.stdout.strip() == "ok (experiment)", done.stderr
    for scene in ("switching", "avoid_4", "avoid_10"):
        assert _run("validate", scene).stdout.strip() == "ok (world)"


def _broken(tmp_path: Path, name: str, old: str, new: str) -> str:
    text = (ROOT / "experiments" / f"{name}.yaml").read_text()
    assert old in text
    path = tmp_path / f"{name}.yaml"
    path.write_text(text.replace(old, new, 1))
    done = _run("validate", str(path))
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    return lines[0]


def _line(name: str, needle: str) -> int:
    text = (ROOT / "experiments" / f"{name}.yaml").read_text().splitlines()
    return next(i for i, line in enumerate(text, 1) if needle in line)


@pytest.mark.parametrize(
    ("name", "old", "new", "key", "says"),
    [
        ("r9_switch", "params: {full: 2000.0,", "params: {full: -5.0,", "task",
         "goals.full: got -5.0 (expected > 0)"),
        ("r9_avoid_4", "config: {inputs: [ir], n_hidden: 5}", "config: {inputs: [ir], n_hidden: 0}",
         "architecture.modules[0].config", "n_hidden must be >= 1"),
        ("r9_qlearning", "alpha: 0.3,", "alpha: 3.0,", "architecture.modules[0].config",
         "alpha must be in [0, 1]"),
        ("r9_switch", "generator: {class: switch94}", "generator: {class: switch49}",
         "architecture.modules[0]", "switch94"),
    ],
)
def test_a_malformed_r9_file_is_one_line_with_its_line(tmp_path, name, old, new, key, says):
    line = _broken(tmp_path, name, old, new)
    assert f"{name}.yaml:" in line and says in line, line
    assert f": {key}" in line, line
    number = int(line.split(f"{name}.yaml:")[1].split(":")[0])
    at = _line(name, old)  # the edited line, or the key of the block it is in just above it
    assert at - 5 <= number <= at, line
