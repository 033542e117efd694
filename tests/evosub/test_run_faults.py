"""Faults a run must survive, with real processes: a lock held by a live process, a run killed
between its last checkpoint and its final files, ``--force`` over an old run, an edited
champion, and a file that names code from a package nobody allowed."""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

EVOSUB = [sys.executable, "-m", "evosub.cli"]
TINY = ["--generations", "2", "--population", "4", "--set", "episode.steps=20",
        "--set", "evolution.trials=1", "--set", "evolution.validation=null", "-q"]


def cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=300,
                          env=env)


def one_line(done: subprocess.CompletedProcess) -> str:
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1 and "Traceback" not in done.stderr, (
        done.returncode, done.stderr)
    return lines[0]


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("faults") / "run"
    done = cli("evolve", "recharge", "--out", str(out), *TINY)
    assert done.returncode == 0, done.stderr
    return out


def test_a_finished_run_has_its_marker_and_resume_says_so(run):
    assert json.loads((run / "finished.json").read_text())["generations"] == 2
    assert "already finished" in one_line(cli("resume", str(run)))


def test_resume_repairs_final_files_a_kill_left_stale(run, tmp_path):
    """kill -9 after the last checkpoint, before metrics.csv, champion.json and the marker."""
    broken = tmp_path / "broken"
    subprocess.run(["cp", "-a", str(run), str(broken)], check=True)
    good_champion = json.loads((run / "champion.json").read_text())
    good_metrics = (run / "metrics.csv").read_text().splitlines()
    (broken / "finished.json").unlink()
    (broken / "champion.json").unlink()
    (broken / "metrics.csv").write_text(good_metrics[0] + "\n" + good_metrics[1] + "\n")
    (broken / ".champion.json.x1y2.tmp").write_text("{half")
    done = cli("resume", str(broken), "-q")
    assert done.returncode == 0, done.stderr
    assert json.loads((broken / "champion.json").read_text()) == good_champion
    repaired = (broken / "metrics.csv").read_text().splitlines()
    assert len(repaired) == len(good_metrics) == 3
    assert not list(broken.glob(".*.tmp")) and (broken / "finished.json").exists()


def test_a_lock_held_by_a_live_process_refuses_force_and_a_dead_one_does_not(run, tmp_path):
    target = tmp_path / "busy"
    subprocess.run(["cp", "-a", str(run), str(target)], check=True)
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\nfrom evosub.run.folder import RunFolder\n"
         f"with RunFolder({str(target)!r}).lock():\n    print('held', flush=True)\n"
         "    time.sleep(300)\n"], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "held\n"
        refused = one_line(cli("evolve", "recharge", "--out", str(target), "--force", *TINY))
        assert "a run is in progress in this folder" in refused
        assert "a run is in progress" in one_line(cli("resume", str(target), "--generations",
                                                      "3"))
        assert (target / "finished.json").exists()  # nothing of the live run was touched
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    (target / "replay").mkdir()
    (target / "replay" / "episode.csv").write_text("old run's replay\n")
    done = cli("evolve", "recharge", "--out", str(target), "--force", *TINY)
    assert done.returncode == 0, done.stderr
    assert not (target / "replay").exists()  # --force left nothing of the old run behind


def test_an_edited_champion_is_refused_in_one_line(run, tmp_path):
    edited = tmp_path / "edited"
    subprocess.run(["cp", "-a", str(run), str(edited)], check=True)
    data = json.loads((edited / "champion.json").read_text())
    bits = data["genome"]["genes"]["wander.activation"]  # a string of bits
    data["genome"]["genes"]["wander.activation"] = ("1" if bits[0] == "0" else "0") + bits[1:]
    (edited / "champion.json").write_text(json.dumps(data, indent=1))
    line = one_line(cli("graph", str(edited)))
    assert line.startswith(f"{edited / 'champion.json'}: checksum mismatch")
    assert cli("graph", str(run)).returncode == 0


def test_champion_files_are_readable_by_others(run):
    for name in ("champion.json", "champion.genome.json", "metrics.csv", "spec.yaml"):
        mode = stat.S_IMODE((run / name).stat().st_mode)
        assert mode == 0o666 & ~_umask(), (name, oct(mode))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_a_refused_out_is_one_line_and_leaves_nothing(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    for out in (afile, afile / "under"):
        line = one_line(cli("evolve", "recharge", "--out", str(out), *TINY))
        assert line.startswith(f"{out}:") and "expected" in line
    assert afile.read_text() == "x"


def test_code_named_in_a_file_loads_only_from_an_allowed_package(tmp_path):
    package = tmp_path / "lib" / "sneaky"
    package.mkdir(parents=True)
    marker = tmp_path / "imported"
    (package / "__init__.py").write_text(f"open({str(marker)!r}, 'w').close()\nThing = 1\n")
    experiment = tmp_path / "exp.yaml"
    experiment.write_text("name: x\nworld: recharge\narchitecture:\n"
                          "  modules: [{type: 'sneaky:Thing'}]\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "lib")}
    env.pop("EVOSUB_ALLOW_MODULES", None)
    start = time.monotonic()
    line = one_line(cli("validate", str(experiment), env=env))
    assert "package 'sneaky' is not allowed" in line and "--allow-module sneaky" in line
    assert not marker.exists()  # refused before its import could run anything
    allowed = one_line(cli("validate", str(experiment), "--allow-module", "sneaky", env=env))
    assert marker.exists() and "neither a Module subclass nor a Preset" in allowed
    assert time.monotonic() - start < 120


def test_two_runs_started_at_once_into_one_folder_one_runs_and_one_refuses(tmp_path):
    """No ``--force``, both processes started together: the folder's lock (and the check made
    again under it) lets exactly one run; the other says so in one line, exit status 2."""
    out = tmp_path / "same"
    command = [*EVOSUB, "evolve", "recharge", "--out", str(out), *TINY]
    procs = [subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    done = []
    for proc in procs:
        stdout, stderr = proc.communicate(timeout=300)
        done.append(subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr))
    winner = [d for d in done if d.returncode == 0]
    loser = [d for d in done if d.returncode != 0]
    assert len(winner) == len(loser) == 1, [(d.returncode, d.stderr) for d in done]
    line = one_line(loser[0])
    assert line.startswith(f"{out}: ") and (
        "a run is in progress in this folder" in line or "already holds a run" in line), line
    assert loser[0].stdout == ""
    assert json.loads((out / "finished.json").read_text())["generations"] == 2
    assert "champion (stage recharge)" in winner[0].stdout
    assert cli("graph", str(out)).returncode == 0  # the winner's champion passes its checksum


def test_a_generation_whose_every_evaluation_fails_stops_in_one_line(tmp_path):
    """Every episode raising is a bug, not bad input: the tracebacks are logged, then the run
    stops with one line and exit 1 instead of writing NaN champions (a JSON traceback, once)."""
    package = tmp_path / "lib" / "broken"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text(
        "from evosub.behaviours import Module, PerceptronGenerator\n"
        "class Broken(Module):\n"
        "    def __init__(self, **kw):\n"
        "        super().__init__(generator=PerceptronGenerator(), **kw)\n"
        "    def generate(self, inputs, control):\n"
        "        raise RuntimeError('this module always fails')\n")
    experiment = tmp_path / "exp.yaml"
    experiment.write_text("name: x\nworld: recharge\nepisode: {steps: 5, engine: kinematic}\n"
                          "architecture:\n  modules: [{type: 'broken:Broken'}]\n"
                          "evolution: {population: 4, generations: 2}\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "lib")}
    out = tmp_path / "run"
    done = cli("evolve", str(experiment), "--out", str(out), "--allow-module", "broken",
               "--workers", "1", "-q", env=env)
    last = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 1, done.stderr
    assert last.startswith("evosub: generation 0: every one of its 4 evaluations failed"), last
    assert "RuntimeError: this module always fails" in last
    assert "JSON" not in done.stderr and not (out / "champion.json").exists()


@pytest.mark.parametrize("width", [0, 7])
def test_a_generator_sized_for_another_camera_is_refused_before_any_evaluation(tmp_path, width):
    """The predator's generator declares the camera's width in its own config; a width the
    module or the world does not have was accepted and failed in every meeting (fuzz sweep)."""
    root = Path(__file__).resolve().parents[2] / "experiments"
    text = (root / "predator_prey_genetic.yaml").read_text()
    needle = "synapses: genetic, channel_widths: {camera: 5}}"
    assert text.count(needle) == 1
    path = tmp_path / "predator_prey_genetic.yaml"
    path.write_text(text.replace(needle, needle.replace("5", str(width))))
    line = one_line(cli("validate", str(path)))
    assert f"the generator assumes channel 'camera' has width {width}, the module 5" in line
    assert line.startswith(f"{path}:") and "expected the same width in both" in line
