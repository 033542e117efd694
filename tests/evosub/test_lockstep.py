"""``evosub evolve --seeds … --lockstep``: a sweep's seeds evolved together, every folder the one
its seed evolved alone writes (timing apart) — through stages, validation, a target that drops
a run out, a random world per run and generation, a kill between two runs' checkpoints, and
the resume of one folder alone."""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from run_folder import champion, metrics

from evosub.cli import main

EVOSUB = [sys.executable, "-m", "evosub.cli"]
# two stages (the second from the first's final population), validated on the kinematic engine
TINY = ["--generations", "2", "--population", "4", "--set", "episode.steps=20",
        "--set", "evolution.trials=1", "--set", "evolution.validation.engine=kinematic",
        "--set", "evolution.validation.episodes=1", "--set", "evolution.validation.top=2",
        "--set", "stages=[{name: a, modules: [wander, follow_light]}, "
                 "{name: b, modules: [recharge, avoid], start: population}]"]
SEEDS = (0, 1, 2)
COVERAGE = str(Path(__file__).resolve().parents[2] / "experiments" / "coverage.yaml")
RANDOM = ["--generations", "3", "--population", "4", "--set", "episode.steps=30",
          "--set", "evolution.worlds={names: [coverage_a, coverage_d, coverage_g], "
                   "aggregate: random}"]


def checkpoint(folder: Path) -> tuple[dict, dict[str, np.ndarray]]:
    """The newest checkpoint's optimiser state, validated champion and metrics (timing
    dropped), and its arrays."""
    newest = sorted((folder / "checkpoints").glob("ckpt-*.json"))[-1]
    meta = json.loads(newest.read_text())["meta"]
    meta.pop("elapsed")
    for row in meta["metrics"]:
        row.pop("seconds")
    with np.load(newest.with_suffix(".npz"), allow_pickle=False) as z:
        return meta, {k: z[k] for k in z.files}


def assert_same_run(a: Path, b: Path) -> None:
    assert metrics(a) == metrics(b)
    assert champion(a) == champion(b)
    meta_a, arrays_a = checkpoint(a)
    meta_b, arrays_b = checkpoint(b)
    assert meta_a == meta_b
    assert arrays_a.keys() == arrays_b.keys()
    for key, value in arrays_a.items():
        np.testing.assert_array_equal(value, arrays_b[key], err_msg=key)


@pytest.fixture(scope="module")
def alone(tmp_path_factory) -> Path:
    """The seeds evolved one after the other (the sweep without --lockstep)."""
    out = tmp_path_factory.mktemp("lockstep") / "alone"
    assert main(["evolve", "recharge", "--seeds", "0-2", "--out", str(out), *TINY, "-q"]) == 0
    return out


def test_each_lockstep_folder_is_its_seed_evolved_alone(alone, tmp_path, capsys):
    out = tmp_path / "lockstep"
    assert main(["evolve", "recharge", "--seeds", "0-2", "--out", str(out), "--lockstep",
                 *TINY]) == 0
    err = capsys.readouterr().err
    # one line per generation for the set, not one per seed
    assert "[a] generation 1/2  3 runs  best" in err and "[b] generation 2/2  3 runs" in err
    assert "seed 0: [a]" not in err
    for seed in SEEDS:
        rows = metrics(out / f"seed-{seed}")
        assert [r["stage"] for r in rows] == ["a", "a", "b", "b"]
        assert all(r["validation"] for r in rows)
        assert_same_run(out / f"seed-{seed}", alone / f"seed-{seed}")
    assert metrics(out / "seed-0") != metrics(out / "seed-1")  # the runs differ: seeds do
    assert _summary(out) == _summary(alone)
    # each run's evolve.log holds its own generations' lines, with the numbers it logs alone;
    # the set's lines are in the sweep's lockstep.log
    for seed in SEEDS:
        log = (out / f"seed-{seed}" / "evolve.log").read_text()
        assert "3 runs" not in log
        assert _generations(log) == _generations((alone / f"seed-{seed}" / "evolve.log")
                                                 .read_text())
        assert len(_generations(log)) == 4
    log = (out / "lockstep.log").read_text()
    assert "seeds 0, 1, 2 in lockstep into" in log and "[b] generation 2/2  3 runs" in log
    assert not _generations(log)


def test_the_set_counts_generations_within_each_stage(tmp_path):
    """The progress events of a two-stage set: stage b's generations count from 0, as a run
    alone counts them (they once carried the run-wide count: 'generation 3/2')."""
    from evosub.commands.prepare import prepare_experiment
    from evosub.run.lockstep import evolve_lockstep

    sets = TINY[4:]  # the --set pairs
    overrides = [sets[k + 1] for k in range(0, len(sets), 2)]
    events: list[dict] = []
    jobs = []
    for seed in (0, 1):
        experiment = prepare_experiment("recharge", overrides, seed=seed, generations=2,
                                        population=4)
        jobs.append((tmp_path / f"seed-{seed}", experiment))
    evolve_lockstep(jobs, progress=events.append)
    ticks = {(e["stage"], e["generation"], e["of"]) for e in events
             if e["event"] == "evaluations"}
    assert ticks == {("a", 0, 2), ("a", 1, 2), ("b", 0, 2), ("b", 1, 2)}, ticks
    rows = [(e["stage"], e["generation"]) for e in events if e["event"] == "lockstep"]
    assert rows == [("a", 0), ("a", 1), ("b", 0), ("b", 1)], rows


def _generations(log: str) -> list[tuple[str, ...]]:
    """``(stage, generation, best, mean, best ever)`` of each run generation line of a log."""
    return re.findall(r"\[(\w+)\] generation (\d+/\d+)  best (\S+)  mean (\S+)  "
                      r"best ever (\S+)", log)


def _summary(sweep: Path) -> list[dict]:
    with (sweep / "sweep.csv").open() as f:
        return [{k: v for k, v in row.items() if k != "seconds"} for row in csv.DictReader(f)]


def _target(tmp_path: Path) -> tuple[float, int]:
    """A target the best first generation reaches and no other seed's first generation does,
    and the seed that reaches it."""
    out = tmp_path / "probe"
    assert main(["evolve", COVERAGE, "--seeds", "0-2", "--out", str(out), *RANDOM, "-q"]) == 0
    first = {s: float(metrics(out / f"seed-{s}")[0]["best"]) for s in SEEDS}
    leader = max(SEEDS, key=lambda s: first[s])
    assert sorted(first.values())[-2] < first[leader], "choose other seeds: a tie"
    return first[leader], leader


def test_a_run_reaching_the_target_drops_out_and_random_worlds_are_per_run(tmp_path):
    target, leader = _target(tmp_path)
    runs = {}
    for name, extra in (("alone", []), ("lockstep", ["--lockstep"])):
        out = tmp_path / name
        assert main(["evolve", COVERAGE, "--seeds", "0-2", "--out", str(out), *RANDOM,
                     "--set", f"evolution.target={target!r}", *extra, "-q"]) == 0
        runs[name] = out
    rows = {s: metrics(runs["lockstep"] / f"seed-{s}") for s in SEEDS}
    assert len(rows[leader]) == 1
    assert "target_reached_at" in checkpoint(runs["lockstep"] / f"seed-{leader}")[0]["metrics"][0]
    assert max(len(rows[s]) for s in SEEDS) > 1  # the others went on without it
    assert len({r[0]["world"] for r in rows.values()}) > 1  # one generation, several worlds
    for seed in SEEDS:
        assert_same_run(runs["lockstep"] / f"seed-{seed}", runs["alone"] / f"seed-{seed}")


def _cli(*args: str, fault: str | None = None, count: Path | None = None
         ) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("EVOSUB_FAULT")}
    if fault is not None:
        assert count is not None
        env.update(EVOSUB_FAULT=fault, EVOSUB_FAULT_COUNT=str(count))
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=600,
                          env=env)


def test_a_killed_lockstep_set_resumes_alone_and_together(alone, tmp_path):
    out = tmp_path / "killed"
    command = ["evolve", "recharge", "--seeds", "0-2", "--out", str(out), "--lockstep", *TINY,
               "-q"]
    # killed once seed 1 has written generation 2's checkpoint: seeds 0 and 1 have finished
    # stage a, seed 2 is one generation behind
    killed = _cli(*command, fault="after:ckpt-000002.json@2", count=tmp_path / "count")
    assert killed.returncode == -9, killed.stderr
    done = {s: sorted(p.name for p in (out / f"seed-{s}" / "checkpoints").glob("*.json"))
            for s in SEEDS}
    assert [len(done[s]) for s in SEEDS] == [2, 2, 1]
    # one folder resumes alone …
    assert main(["resume", str(out / "seed-1"), "-q"]) == 0
    assert_same_run(out / "seed-1", alone / "seed-1")
    # … and the same command resumes the set: seed 2 catches up with seed 0 before stage b,
    # the finished seed 1 is only closed again; on two workers, which change no number
    again = _cli(*command, "--workers", "2")
    assert again.returncode == 0, again.stderr
    # each folder's log has its own resumes only (seed 1's: alone, then with the set)
    resumes = {s: re.findall(r"resuming from (ckpt-\d+)\.json",
                             (out / f"seed-{s}" / "evolve.log").read_text()) for s in SEEDS}
    assert resumes == {0: ["ckpt-000002"], 1: ["ckpt-000002", "ckpt-000004"],
                       2: ["ckpt-000001"]}
    assert "resuming from" not in (out / "lockstep.log").read_text()
    for seed in SEEDS:
        assert_same_run(out / f"seed-{seed}", alone / f"seed-{seed}")
    assert (out / "seed-2" / "finished.json").is_file()
    assert json.loads((out / "sweep.json").read_text())["finished"].keys() == {"0", "1", "2"}


@pytest.mark.parametrize(("args", "message"), [
    (["evolve", "recharge", "--lockstep"],
     "--lockstep: evolves several seeds together (expected --seeds, e.g. --seeds 0-9)"),
    (["evolve", "predator_prey_genetic", "--seeds", "0-1", "--lockstep"],
     "is a co-evolution experiment, which has its own loop"),
])
def test_what_cannot_run_in_lockstep_is_one_line(tmp_path, args, message):
    result = _cli(*args, "--out", str(tmp_path / "x"))
    assert result.returncode == 2
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
