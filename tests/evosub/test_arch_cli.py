"""replay, graph, export and the embedding example, end to end."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from evosub.arbitration import Controller
from evosub.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_replay_writes_csv_with_winners_trajectory_activity_and_gif(tmp_path, capsys):
    out = tmp_path / "replay"
    assert (
        main(["replay", "recharge", "--steps", "40", "--seed", "3", "--gif", "--out", str(out)])
        == 0
    )
    printed = capsys.readouterr().out
    assert "wheels held by" in printed
    # the behaviour meter's lines (worlds/behaviour.py)
    assert "cells of 0.1 m" in printed and "full recharge(s) in " in printed
    for name in ("episode.csv", "trajectory.png", "activity.png", "episode.gif"):
        assert (out / name).stat().st_size > 0 and str(out / name) in printed
    rows = list(csv.DictReader((out / "episode.csv").open()))
    assert len(rows) == 40
    modules = {"wander", "follow_light", "recharge", "avoid"}
    assert {r["winner.wheels"] for r in rows} <= modules | {""}
    assert {f"activation.{m}" for m in modules} <= set(rows[0])
    assert all(0.0 <= float(r["activation.avoid"]) <= 1.0 for r in rows)


def test_replay_is_deterministic(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for out in (a, b):
        assert main(["replay", "collect", "--steps", "30", "--seed", "5", "--out", str(out)]) == 0
    assert (a / "episode.csv").read_text() == (b / "episode.csv").read_text()


def test_graph_draws_the_inhibition_graph(tmp_path, capsys):
    png = tmp_path / "graph.png"
    assert main(["graph", "collect", "-o", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_export_round_trips_and_steps_like_the_original(tmp_path):
    from evosub.spec.experiment import load_experiment

    path = tmp_path / "controller.json"
    assert main(["export", "recharge", "-o", str(path)]) == 0
    experiment = load_experiment("recharge")
    original = experiment.make_controller()
    loaded = Controller.from_dict(json.loads(path.read_text()))
    rng = np.random.default_rng(4)
    for ctl in (original, loaded):
        ctl.reset(1, [np.random.default_rng(0)])
    for _ in range(50):
        obs = {
            "ir": rng.uniform(0, 1, (1, 8)) * (rng.uniform() < 0.5),
            "light": rng.uniform(0, 1, (1, 8)),
            "floor": rng.integers(0, 2, (1, 1)).astype(float),
            "battery": rng.uniform(0, 1, (1, 1)),
        }
        a, b = original.step(obs), loaded.step(obs)
        assert np.array_equal(a["wheels"], b["wheels"])
        assert original.winner_names() == loaded.winner_names()


def test_embedding_example_runs_with_numpy_alone():
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "embed.py")],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    assert "ran 200 steps with numpy alone: True" in done.stdout


def test_embedding_example_takes_a_run_s_champion():
    champion = ROOT / "docs" / "results" / "r5" / "seed0" / "champion.json"
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "embed.py"), str(champion)],
        capture_output=True, text=True, timeout=120, check=True,
    )
    assert "ran 200 steps with numpy alone: True" in done.stdout
    assert "held by brain" in done.stdout  # the champion's one module, not the default file's


def test_shipped_example_controller_is_the_exported_recharge_architecture(tmp_path):
    path = tmp_path / "controller.json"
    assert main(["export", "recharge", "-o", str(path)]) == 0
    shipped = json.loads((ROOT / "examples" / "recharge_controller.json").read_text())
    assert json.loads(path.read_text()) == shipped  # regenerate it after changing the YAML
