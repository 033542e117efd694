"""`evosub evolve / resume / replay / graph / plot` end to end on a tiny budget."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from run_folder import champion, metrics

from evosub.arbitration import Controller
from evosub.cli import main
from evosub.genomes import load_genome
from evosub.run.folder import METRICS_COLUMNS
from evosub.spec.experiment import experiment_path

TINY = ["--population", "4", "--set", "episode.steps=20", "--set", "evolution.trials=1"]


def evolve(out: Path, generations: int, *extra: str, experiment: str = "recharge") -> int:
    return main(["evolve", experiment, "--out", str(out), "--generations", str(generations),
                 *TINY, *extra])


@pytest.fixture(scope="module")
def four(tmp_path_factory) -> Path:
    """A reference run of 4 generations, evolved with 2 worker processes."""
    out = tmp_path_factory.mktemp("four") / "run"
    assert evolve(out, 4, "--workers", "2") == 0
    return out


def test_evolve_writes_a_complete_run_folder(tmp_path, capsys):
    out = tmp_path / "run"
    assert evolve(out, 2) == 0
    captured = capsys.readouterr()
    progress = [line for line in captured.err.splitlines() if "generation" in line]
    assert len(progress) == 2 and "generation 2/2" in progress[1] and "evals/s" in progress[1]
    for name in ("spec.yaml", "metrics.csv", "champion.json", "fitness.png"):
        assert str(out / name) in captured.out and (out / name).stat().st_size > 0
    assert (out / "fitness.png").read_bytes()[:4] == b"\x89PNG"
    rows = metrics(out, drop_seconds=False)
    # recharge re-checks each generation's best in pybullet (evolution.validation)
    assert list(rows[0]) == [*METRICS_COLUMNS, "validation", "transfer_gap"]
    assert [r["generation"] for r in rows] == ["0", "1"] and rows[1]["total_evaluations"] == "8"
    assert float(rows[1]["best"]) >= float(rows[1]["mean"]) >= 0
    # the resolved spec names every default, including the overrides
    spec = yaml.safe_load((out / "spec.yaml").read_text())
    assert spec["episode"]["steps"] == 20 and spec["evolution"]["population"] == 4
    assert spec["evolution"]["mutations"] == [{"kind": "bit_flip", "rate": 0.01}]
    assert spec["stages"][0] == {
        "name": "recharge", "modules": ["wander", "follow_light", "recharge", "avoid"],
        "world": "recharge", "task": {"name": "phi", "params": {}}, "generations": 2,
        "start": "champion",
    }
    # three checkpoints at most are kept; here two, JSON + NPZ each
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == [
        "ckpt-000001.json", "ckpt-000001.npz", "ckpt-000002.json", "ckpt-000002.npz"]
    # the champion: a genome file and an embeddable controller that acts like the evolved one
    fitness, _, controller = champion(out)
    genome = load_genome(out / "champion.genome.json")
    # the champion: the best of the generations' bests re-scored on the validation episodes
    assert genome.metadata["fitness"] == fitness >= max(float(r["validation"]) for r in rows)
    ctl = Controller.from_dict(controller)
    assert ctl.names == ("wander", "follow_light", "recharge", "avoid")
    ctl.reset(1)
    assert ctl.to_dict() == controller


def test_resume_to_four_generations_equals_a_run_of_four(tmp_path, four, capsys):
    out = tmp_path / "run"
    assert evolve(out, 2) == 0
    assert main(["resume", str(out), "--generations", "4"]) == 0
    assert "generation 3/4" in capsys.readouterr().err
    assert metrics(out) == metrics(four)
    assert champion(out) == champion(four)
    assert (out / "spec.yaml").read_text() == (four / "spec.yaml").read_text()
    last = np.load(out / "checkpoints" / "ckpt-000004.npz", allow_pickle=False)
    ref = np.load(four / "checkpoints" / "ckpt-000004.npz", allow_pickle=False)
    np.testing.assert_array_equal(last["population"], ref["population"])
    assert sorted(p.name for p in (out / "checkpoints").glob("*.json")) == [
        "ckpt-000002.json", "ckpt-000003.json", "ckpt-000004.json"]


def test_a_damaged_newest_checkpoint_is_skipped_and_the_run_still_matches(tmp_path, four, capsys):
    out = tmp_path / "run"
    assert evolve(out, 3) == 0
    newest = out / "checkpoints" / "ckpt-000003.json"
    newest.write_text(newest.read_text()[:-200])  # half-written
    (out / "checkpoints" / "ckpt-000002.npz").write_bytes(b"junk")  # and older arrays damaged
    assert main(["resume", str(out), "--generations", "4"]) == 0
    err = capsys.readouterr().err
    assert "ckpt-000003 is unusable" in err and "ckpt-000002 is unusable" in err
    assert metrics(out) == metrics(four)  # resumed after generation 1, rewrote metrics.csv
    assert champion(out) == champion(four)


def test_every_checkpoint_damaged_is_a_one_line_error(tmp_path, capsys):
    out = tmp_path / "run"
    assert evolve(out, 1) == 0
    capsys.readouterr()
    path = out / "checkpoints" / "ckpt-000001.json"
    data = json.loads(path.read_text())
    data["meta"]["generation_typo"] = 1  # valid JSON, wrong checksum
    path.write_text(json.dumps(data))
    assert main(["resume", str(out), "--generations", "2"]) == 2  # a finished run, continued
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # no warning per damaged file before the error that names them
    assert err[0].startswith(f"{out / 'checkpoints'}: no usable checkpoint: ckpt-000001: "
                             "checksum mismatch")
    assert (out / "finished.json").exists()  # the failed resume left the run as it was


def test_replay_graph_and_plot_of_run_folders(tmp_path, four, capsys):
    assert main(["replay", str(four), "--out", str(tmp_path / "replay")]) == 0
    out = capsys.readouterr().out
    assert "champion (stage recharge" in out and "scores" in out
    for name in ("episode.csv", "trajectory.png", "activity.png"):
        assert (tmp_path / "replay" / name).stat().st_size > 0
    assert len((tmp_path / "replay" / "episode.csv").read_text().splitlines()) == 21
    assert main(["graph", str(four), "-o", str(tmp_path / "g.png")]) == 0
    assert (tmp_path / "g.png").read_bytes()[:4] == b"\x89PNG"
    assert main(["plot", str(four), str(four), "-o", str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    assert "4 generation(s)" in capsys.readouterr().out


def test_two_stages_carry_the_stage_one_champion_into_stage_two(tmp_path):
    out = tmp_path / "run"
    assert evolve(out, 1, experiment="collect") == 0
    rows = metrics(out)
    assert [r["stage"] for r in rows] == ["recharge", "collect"]
    stage_one = np.load(out / "checkpoints" / "ckpt-000001.npz")
    one_champion = stage_one["champion_genes"]
    final = np.load(out / "checkpoints" / "ckpt-000002.npz")["population"]
    genome = load_genome(out / "champion.genome.json")
    n_old = one_champion.size
    assert genome.layout.size > n_old
    assert all(s.frozen for s in genome.layout.segments[:5])  # 4 activations + links
    np.testing.assert_array_equal(genome.genes[:n_old], one_champion)
    np.testing.assert_array_equal(final[:, :n_old], np.tile(one_champion, (4, 1)))


def _error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert err and not any("Traceback" in line for line in err)
    return err[-1]


def test_bad_input_is_one_line_and_exit_status_two(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(experiment_path("recharge").read_text() + "\nevolutoin: {population: 3}\n")
    assert main(["evolve", str(bad), "--out", str(tmp_path / "a")]) == 2
    line = _error_line(capsys)
    assert line.startswith(f"{bad}:") and "evolutoin: unknown key" in line

    assert main(["evolve", "collect", "--out", str(tmp_path / "b"), "--stage", "nope"]) == 2
    line = _error_line(capsys)  # a command-line name: no file line to blame
    assert line == ("--stage: 'nope' is not a stage of collect.yaml "
                    "(expected one of: recharge, collect)")

    assert main(["evolve", "recharge", "--out", str(tmp_path / "c"),
                 "--set", "evolution.populaton=3"]) == 2
    line = _error_line(capsys)
    assert line.startswith("--set evolution.populaton=3: unknown key 'evolution.populaton'")
    assert "population" in line

    assert main(["evolve", "recharge", "--out", str(tmp_path / "d"),
                 "--set", "evolution.population=0"]) == 2
    assert _error_line(capsys) == (
        "--set evolution.population=0: evolution.population: got 0 (expected an integer "
        "from 1 to 10000000)")

    assert main(["evolve", "recharge", "--out", str(tmp_path / "e"),
                 "--set", "stages.0.modules=[wander, nope]"]) == 2
    assert "unknown module 'nope'" in _error_line(capsys)
    for name in "abcde":
        assert not (tmp_path / name).exists()  # nothing was started


def test_evolve_refuses_to_overwrite_a_run_and_resume_needs_one(tmp_path, capsys):
    out = tmp_path / "run"
    assert evolve(out, 1) == 0
    before = (out / "metrics.csv").read_text()
    capsys.readouterr()
    assert evolve(out, 1) == 2
    assert "already holds a run" in _error_line(capsys)
    assert (out / "metrics.csv").read_text() == before
    assert main(["resume", str(tmp_path / "nothing")]) == 2
    assert "not an evosub run folder" in _error_line(capsys)


def test_a_run_killed_with_sigkill_resumes_to_the_same_result(tmp_path, four):
    """kill -9 at an arbitrary moment after the first checkpoint, then resume."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "evosub.cli", "evolve", "recharge", "--out", str(out),
           "--generations", "4", *TINY]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not (out / "checkpoints" / "ckpt-000001.json").exists():
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert main(["resume", str(out)]) == 0
    assert metrics(out) == metrics(four)
    assert champion(out) == champion(four)
    assert not list((out / "checkpoints").glob(".*.tmp"))  # leftovers of the killed write


def test_export_takes_a_run_folder_and_writes_its_champion(four, tmp_path, capsys):
    out = tmp_path / "controller.json"
    assert main(["export", str(four), "-o", str(out)]) == 0
    assert "the run's champion" in capsys.readouterr().out
    exported = json.loads(out.read_text())
    assert exported == json.loads((four / "champion.json").read_text())["controller"]
    assert Controller.from_dict(exported).names == ("wander", "follow_light", "recharge", "avoid")


def test_champion_json_loads_with_numpy_and_networkx_alone(four):
    """What docs/evolution.md promises: ``Controller.from_dict`` on the file as it is, in a
    process where pybullet, matplotlib, yaml and numba cannot be imported."""
    script = (
        "import json, sys\n"
        "for lib in ('pybullet', 'matplotlib', 'yaml', 'numba', 'imageio', 'tqdm'):\n"
        "    sys.modules[lib] = None\n"
        "import numpy as np\n"
        "from evosub.arbitration import Controller\n"
        f"champion = json.load(open({str(four / 'champion.json')!r}))\n"
        "whole = Controller.from_dict(champion)\n"
        "inner = Controller.from_dict(champion['controller'])\n"
        "obs = {'ir': np.full((1, 8), 0.3), 'light': np.zeros((1, 8)), 'floor': np.zeros((1, 1)),\n"
        "       'battery': np.ones((1, 1))}\n"
        "for c in (whole, inner):\n"
        "    c.reset(1, [np.random.default_rng(0)])\n"
        "print([c.step(obs)['wheels'].round(6).tolist() for c in (whole, inner)])\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    first, second = json.loads(done.stdout)
    assert first == second


def test_nothing_in_a_run_folder_is_a_pickle(four):
    """Every file a run writes is text (JSON, YAML, CSV, a log), a PNG, or an NPZ of plain
    arrays that numpy loads with pickles refused: a run folder from someone else runs no code
    when it is read (docs/evolution.md, "A run folder from someone else")."""
    files = [p for p in four.rglob("*") if p.is_file() and p.name != ".lock"]  # flock, empty
    assert (four / ".lock").stat().st_size == 0
    kinds = {p.suffix for p in files}
    assert {".json", ".yaml", ".csv", ".png", ".npz"} <= kinds, kinds
    assert kinds <= {".json", ".yaml", ".csv", ".png", ".npz", ".log"}, kinds
    for path in files:
        head = path.read_bytes()[:2]
        assert not head.startswith(b"\x80"), path  # every pickle protocol from 2 on
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as arrays:
                for name in arrays.files:
                    assert arrays[name].dtype != object, (path, name)
        elif path.suffix in {".json", ".yaml", ".csv", ".log"}:
            path.read_text(encoding="utf-8")
