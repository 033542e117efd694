"""`evosub assess DIR`: a tiny run's champion on fresh episodes — the table, assess.json, the
same numbers every time and whatever the number of episodes, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from evosub.cli import main
from evosub.commands.assess import FIRST_SEED, assess_run
from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator

EVOSUB = [sys.executable, "-m", "evosub.cli"]
# 120 actions of 0.5 s: longer than a battery at full speed lasts (80), so some episodes end
# early, and the assessment must not depend on which share a batch with them
TINY = ["--generations", "1", "--population", "4", "--set", "episode.steps=120",
        "--set", "evolution.trials=1", "--set", "evolution.validation=null", "-q"]


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("assess") / "run"
    assert main(["evolve", "recharge", "--out", str(out), *TINY]) == 0
    return out


def test_assess_prints_a_table_writes_assess_json_and_gives_the_same_numbers_again(run, capsys):
    done = subprocess.run([*EVOSUB, "assess", str(run), "--episodes", "3", "--engine",
                           "kinematic"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("recharge champion (stage recharge, evolved fitness ")
    assert "on 3 fresh episode(s), seeds 1000..1002, kinematic: phi " in lines[0]
    header = next(i for i, line in enumerate(lines) if line.split()[:3] == ["episode", "seed",
                                                                           "epoch"])
    assert lines[header].split()[3:] == ["fitness", "coverage", "cells", "visits", "full",
                                         "on_chg_s", "on_chg"]
    rows = [line.split() for line in lines[header + 1:header + 4]]
    assert [r[:3] for r in rows] == [["0", "1000", "0"], ["1", "1001", "0"], ["2", "1002", "0"]]
    assert lines[header + 4].split()[0] == "mean" and lines[header + 5].split()[0] == "sd"
    assert lines[-1] == f"  wrote {run / 'assess.json'}"

    data = json.loads((run / "assess.json").read_text())
    assert (data["kind"], data["episodes"], data["first_seed"], data["engine"]) == (
        "evosub.assess", 3, FIRST_SEED, "kinematic")
    assert data["behaviour"]["cells_total"] == 30
    per = data["per_episode"]
    assert [e["seed"] for e in per] == [1000, 1001, 1002]
    for e, row in zip(per, rows):
        assert f"{e['fitness']:.4f}" == row[3] and str(e["cells"]) == row[5]
        assert 0 < e["coverage"] <= 1 and e["cells"] == round(e["coverage"] * 30)
        assert 0 <= e["charger_share"] <= 1 and isinstance(e["charger_visits"], int)
    fitness = [e["fitness"] for e in per]
    assert data["summary"]["fitness"] == {"mean": pytest.approx(np.mean(fitness)),
                                          "sd": pytest.approx(np.std(fitness))}

    # the same command again (in process this time): the same table and the same file
    first = (run / "assess.json").read_bytes()
    capsys.readouterr()
    assert main(["assess", str(run), "--episodes", "3", "--engine", "kinematic"]) == 0
    assert capsys.readouterr().out == done.stdout
    assert (run / "assess.json").read_bytes() == first


def test_an_episode_is_the_same_whatever_the_batch_and_scores_as_evolution_does(run):
    three = assess_run(run, episodes=3, engine="kinematic")
    two = assess_run(run, episodes=2, engine="kinematic", first_seed=FIRST_SEED + 1)
    # (in this run seed 1002's battery runs out before the end: alone, its episode stops early)
    alone = assess_run(run, episodes=1, engine="kinematic", first_seed=FIRST_SEED + 2)
    assert two.seeds == (1001, 1002) and alone.seeds == (1002,)
    for part, start in ((two, 1), (alone, 2)):
        np.testing.assert_array_equal(three.fitness[start:start + len(part.seeds)], part.fitness)
        assert three.behaviour is not None and part.behaviour is not None
        for name, values in three.behaviour.table().items():
            np.testing.assert_array_equal(values[start:start + len(part.seeds)],
                                          part.behaviour.table()[name], err_msg=name)
    # one episode at a time through the evaluator evolution uses gives the same fitness
    champion = load_champion(run)
    evaluator = ChunkEvaluator(replace(champion.setup, engine="kinematic", batch=1))
    try:
        scored, errors = evaluator.fitness_for_seeds(np.tile(champion.genes, (3, 1)),
                                                     [1000, 1001, 1002], [0, 0, 0])
    finally:
        evaluator.close()
    assert not errors
    np.testing.assert_array_equal(scored, three.fitness)


def _one_line(done: subprocess.CompletedProcess) -> str:
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1 and "Traceback" not in done.stderr, (
        done.returncode, done.stderr)
    return lines[0]


def test_bad_input_is_one_line_and_exit_status_two(run, tmp_path, capsys):
    # as a user meets it, in a real process (each start loads pybullet: two, side by side) …
    cases = {
        "missing": ([str(tmp_path / "nothing")], f"{tmp_path / 'nothing'}: no such folder"),
        "zero": ([str(run), "--episodes", "0"],
                 "evosub assess: argument --episodes: expected an integer from 1 to"),
        "seed": ([str(run), "--first-seed", "-1"],
                 "evosub assess: argument --first-seed: expected an integer from 0 to"),
    }
    procs = {k: subprocess.Popen([*EVOSUB, "assess", *args], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
             for k, (args, _) in cases.items()}
    for key, proc in procs.items():
        out, err = proc.communicate(timeout=120)
        lines = err.splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and out == "", (key, proc.returncode, err)
        assert lines[0].startswith(cases[key][1]), (key, lines[0])
    # … and the rest through the same entry point in this process
    empty = tmp_path / "empty"
    empty.mkdir()
    for args, message in (
        ([str(run / "spec.yaml")], f"{run / 'spec.yaml'}: not a folder"),
        ([str(empty)], f"{empty}: no spec.yaml: not an evosub run folder"),
        ([str(run), "--engine", "kinematc"], "--engine: unknown engine 'kinematc' (did you "
                                             "mean 'kinematic'?"),
    ):
        assert main(["assess", *args]) == 2
        captured = capsys.readouterr()
        err = captured.err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(message) and captured.out == "", err
    assert not (empty / "assess.json").exists()
