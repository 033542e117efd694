"""A fleet experiment on pybullet where a user would ask for it: ``--set episode.engine=
pybullet`` to evolve (or re-check) on it, ``evosub replay RUN --engine pybullet`` to replay a
run evolved on the kinematic engine; a wrong engine name is one line."""

from __future__ import annotations

import subprocess
import sys

from test_fleet_esp import experiment_file

EVOSUB = [sys.executable, "-m", "evosub.cli"]


def test_a_fleet_run_evolves_and_replays_on_pybullet_from_the_cli(tmp_path):
    path = experiment_file(tmp_path)
    out = tmp_path / "run"
    done = subprocess.run([*EVOSUB, "evolve", str(path), "--out", str(out), "--quiet",
                           "--set", "episode.engine=pybullet"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "engine: pybullet" in (out / "spec.yaml").read_text()
    done = subprocess.run([*EVOSUB, "replay", str(out), "--engine", "pybullet", "--steps",
                           "20", "--out", str(tmp_path / "replay")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "replay" / "trajectories.png").is_file()
    done = subprocess.run([*EVOSUB, "replay", str(out), "--engine", "pybulet"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert "kinematic or pybullet (got 'pybulet')" in done.stderr


def test_an_unknown_fleet_engine_is_one_line_at_its_line(tmp_path):
    path = experiment_file(tmp_path)
    path.write_text(path.read_text().replace("seed: 3}", "seed: 3, engine: bullet}"))
    done = subprocess.run([*EVOSUB, "validate", str(path)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert ":4: episode.engine: got bullet (expected kinematic or pybullet)" in done.stderr
