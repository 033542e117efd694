"""`evosub evolve --seeds`: one ordinary run per seed, a summary, and resuming a sweep."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest
from run_folder import metrics

from evosub.cli import main
from evosub.commands.sweep import parse_seeds
from evosub.errors import SpecError
from evosub.run import lockstep, loop
from evosub.run.backends import InProcessBackend

TINY = ["--generations", "1", "--population", "4", "--set", "episode.steps=20",
        "--set", "evolution.trials=1", "--set", "evolution.validation.episodes=1"]


def test_seed_lists():
    assert parse_seeds("0-3") == [0, 1, 2, 3]
    assert parse_seeds("5") == [5]
    assert parse_seeds("0,3,7") == [0, 3, 7]
    assert parse_seeds("0-2,1,10") == [0, 1, 2, 10]
    for bad in ("", "a-b", "3-1", "1-", "-2"):
        with pytest.raises(SpecError):
            parse_seeds(bad)


def test_a_sweep_is_one_run_per_seed_and_resumes_where_it_stopped(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["evolve", "recharge", "--seeds", "0-1", "--out", str(out), *TINY]) == 0
    first = capsys.readouterr()
    assert "seed 0 (1/2): evolving into" in first.err and "seed 1: [recharge] generation 1/1" in \
        first.err
    # each seed's folder is the run `evolve --seed S` makes
    single = tmp_path / "single"
    assert main(["evolve", "recharge", "--seed", "1", "--out", str(single), *TINY]) == 0
    assert metrics(out / "seed-1") == metrics(single)
    assert metrics(out / "seed-0") != metrics(single)
    # the progress lines are in each run's log too
    assert "[recharge] generation 1/1" in (out / "seed-0" / "evolve.log").read_text()
    with (out / "sweep.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["seed"] for r in rows] == ["0", "1"]
    best = max(float(r["best"]) for r in metrics(single))
    assert float(rows[1]["best_fitness"]) == pytest.approx(best)
    champion = json.loads((single / "champion.json").read_text())["fitness"]
    assert float(rows[1]["champion_score"]) == pytest.approx(champion)
    table = (out / "sweep.md").read_text()
    assert "| 1 | 1 |" in table and "champion score: median" in table
    assert (out / "fitness.png").read_bytes()[:4] == b"\x89PNG"

    # a longer sweep skips the seeds already finished and evolves only the new one
    done = (out / "seed-0" / "metrics.csv").stat().st_mtime_ns
    capsys.readouterr()
    assert main(["evolve", "recharge", "--seeds", "0-2", "--out", str(out), *TINY]) == 0
    again = capsys.readouterr()
    assert "seed 0 (1/3): finished before, skipped" in again.err
    assert "seed 2 (3/3): evolving into" in again.err
    assert (out / "seed-0" / "metrics.csv").stat().st_mtime_ns == done
    with (out / "sweep.csv").open() as f:
        assert [r["seed"] for r in csv.DictReader(f)] == ["0", "1", "2"]

    # `evosub plot` on the sweep folder draws the median over its seeds
    (out / "fitness.png").unlink()
    assert main(["plot", str(out)]) == 0
    assert "seed 2: 1 generation(s)" in capsys.readouterr().out
    assert (out / "fitness.png").read_bytes()[:4] == b"\x89PNG"


def test_flags_a_sweep_cannot_honour_are_refused(tmp_path, capsys):
    out = tmp_path / "x"
    assert main(["evolve", "recharge", "--seed", "1", "--seeds", "0-1", "--out", str(out)]) == 2
    assert capsys.readouterr().err.strip() == "--seed: give --seed or --seeds, not both"
    assert main(["evolve", "recharge", "--seeds", "0-1", "--force", "--out", str(out)]) == 2
    assert capsys.readouterr().err.startswith("--force: a sweep keeps what it finds")
    assert not out.exists()


def test_a_sweep_will_not_write_into_another_experiment_s_sweep(tmp_path, capsys):
    out = tmp_path / "sweep"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    assert main(["evolve", "recharge", "--seeds", "0", "--out", str(out), *TINY]) == 2
    assert "is not a sweep folder" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize(("extra", "message"), [
    (["--address", "auto"], "--address: only --backend ray joins a cluster"),
    (["--backend", "rya"], "--backend: unknown backend 'rya' (did you mean 'ray'?"),
    (["--backend", "rya", "--lockstep"], "--backend: unknown backend 'rya'"),
])
def test_a_sweep_checks_its_backend_before_writing_anything(tmp_path, extra, message):
    out = tmp_path / "sweep"
    result = subprocess.run([sys.executable, "-m", "evosub.cli", "evolve", "recharge",
                             "--seeds", "0-1", "--out", str(out), *TINY, *extra, "-q"],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 2, result.stderr
    assert result.stderr.startswith(message), result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_every_run_of_a_sweep_evaluates_where_the_command_line_says(tmp_path, monkeypatch):
    """``--backend``/``--address`` reach each run's evaluator, one after the other and in
    lockstep (recorded here, evaluated in process: no cluster to join)."""
    used: list[tuple[int, str, str | None]] = []

    def backend(workers: int, kind: str = "process", address: str | None = None):
        used.append((workers, kind, address))
        return InProcessBackend()

    monkeypatch.setattr(loop, "make_backend", backend)
    monkeypatch.setattr(lockstep, "make_backend", backend)
    ray = ["--backend", "ray", "--address", "auto", "--workers", "3", "-q"]
    assert main(["evolve", "recharge", "--seeds", "0-1", "--out", str(tmp_path / "a"),
                 *TINY, *ray]) == 0
    assert used == [(3, "ray", "auto")] * 2
    assert main(["evolve", "recharge", "--seeds", "0-1", "--out", str(tmp_path / "b"),
                 *TINY, *ray, "--lockstep"]) == 0
    assert used == [(3, "ray", "auto")] * 3
