"""`evosub evolve / resume / replay` with ``optimiser: esp``, robot and pole, on tiny budgets."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from run_folder import champion, metrics

from evosub.arbitration import Controller
from evosub.cli import main
from evosub.genomes import load_genome

TINY_ESP = ["--set", "evolution.esp.population=4", "--set", "evolution.esp.trials=2",
            "--set", "evolution.esp.outsiders=1", "--set", "episode.steps=15"]
POLE = ["--set", "task.params.max_steps=150", "--set", "evolution.target=150"]


@pytest.fixture(scope="module")
def avoid_four(tmp_path_factory) -> Path:
    """esp_avoid evolved for 4 generations by 2 worker processes."""
    out = tmp_path_factory.mktemp("esp") / "run"
    assert main(["evolve", "esp_avoid", "--out", str(out), "--generations", "4",
                 "--workers", "2", *TINY_ESP]) == 0
    return out


def test_esp_avoid_run_folder_is_complete(avoid_four):
    rows = metrics(avoid_four)
    assert [r["generation"] for r in rows] == ["0", "1", "2", "3"]
    assert [r["evaluations"] for r in rows] == ["8"] * 4 and rows[-1]["total_evaluations"] == "32"
    spec = yaml.safe_load((avoid_four / "spec.yaml").read_text())
    assert spec["evolution"]["optimiser"] == "esp"
    assert spec["evolution"]["esp"]["population"] == 4 and spec["evolution"]["esp"]["trials"] == 2
    fitness, _, controller = champion(avoid_four)
    # the champion is the best of the generations' bests re-scored in pybullet
    assert fitness >= max(float(r["validation"]) for r in rows)
    # no activation genes (evolve: false): the genome is the ESP network, one segment per
    # sub-population, and the embeddable controller carries exactly those weights
    genome = load_genome(avoid_four / "champion.genome.json")
    assert genome.layout.names == tuple(f"brain.generator.{b}" for b in
                                        ("h0", "h1", "h2", "h3", "h4", "h5", "bias"))
    genes = genome.genes
    assert genes.shape == (6 * 21 + 10,)
    ctl = Controller.from_dict(controller)
    assert ctl.names == ("brain",)
    np.testing.assert_array_equal(ctl.modules[0].generator.params[0], genes)
    assert (avoid_four / "fitness.png").read_bytes()[:4] == b"\x89PNG"
    ckpt = json.loads((avoid_four / "checkpoints" / "ckpt-000004.json").read_text())
    assert ckpt["meta"]["ga"]["kind"] == "evosub.ESPOptimiser"


def test_esp_resume_from_two_to_four_equals_four_and_one_worker_equals_two(tmp_path, avoid_four):
    out = tmp_path / "run"
    assert main(["evolve", "esp_avoid", "--out", str(out), "--generations", "2",
                 *TINY_ESP]) == 0
    assert main(["resume", str(out), "--generations", "4"]) == 0
    assert metrics(out) == metrics(avoid_four)
    assert champion(out) == champion(avoid_four)
    assert (out / "spec.yaml").read_text() == (avoid_four / "spec.yaml").read_text()
    mine = np.load(out / "checkpoints" / "ckpt-000004.npz", allow_pickle=False)
    ref = np.load(avoid_four / "checkpoints" / "ckpt-000004.npz", allow_pickle=False)
    assert sorted(mine.files) == sorted(ref.files) and "esp/0/subpop.0" in mine.files
    for key in ref.files:
        np.testing.assert_array_equal(mine[key], ref[key])


def test_pole_run_stops_at_the_target_and_reports_its_evaluation(tmp_path, capsys):
    outs = []
    for workers in ("1", "2"):
        out = tmp_path / f"pole{workers}"
        assert main(["evolve", "esp_double_pole", "--out", str(out), "--workers", workers,
                     *POLE]) == 0
        outs.append(out)
        printed = capsys.readouterr().out
        reached = int(printed.split("target reached after ")[1].split()[0])
        rows = metrics(out)
        assert float(rows[-1]["best"]) == 150 and all(float(r["best"]) < 150 for r in rows[:-1])
        before = int(rows[-2]["total_evaluations"]) if len(rows) > 1 else 0
        assert before < reached <= int(rows[-1]["total_evaluations"])
    assert metrics(outs[0]) == metrics(outs[1]) and champion(outs[0]) == champion(outs[1])
    # a solved run stays solved on resume, and replay balances the champion for the full time
    assert main(["resume", str(outs[0]), "--generations", "500"]) == 0
    assert metrics(outs[0]) == metrics(outs[1])
    capsys.readouterr()
    assert main(["replay", str(outs[0])]) == 0
    assert "scores 150.0000 (double_pole, 150 steps at most)" in capsys.readouterr().out
    assert main(["graph", str(outs[0])]) == 0  # a pole run's graph: one module, no links
    assert (outs[0] / "graph.png").stat().st_size > 0
    assert main(["validate", str(outs[0] / "spec.yaml")]) == 0
