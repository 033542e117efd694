"""evolution.validation: each generation's best re-scored on fixed episodes; the champion is the
best by that score; metrics.csv and checkpoints carry it; resume stays bit-identical."""

from __future__ import annotations

import json

import numpy as np
from run_folder import metrics

from evosub.cli import main
from evosub.genomes import genome_from_dict
from evosub.run.champion import load_champion
from evosub.run.validation import Validator

POLE = ["--generations", "3", "--set", "task.params.max_steps=150",
        "--set", "task.params.initial_angle_spread_deg=3.0",
        "--set", "evolution.target=null",
        "--set", "evolution.validation={top: 4, episodes: 3}"]


def test_the_champion_is_the_best_by_validation_score_and_resume_keeps_it(tmp_path):
    out = tmp_path / "pole"
    assert main(["evolve", "esp_double_pole", "--out", str(out), *POLE]) == 0
    rows = metrics(out)
    assert all("validation" in r and "transfer_gap" in r for r in rows)
    record = json.loads((out / "champion.json").read_text())
    assert "training_fitness" in record and "found_in_generation" in record
    # the champion's recorded fitness is its score on the validation episodes, rescored here
    champion = load_champion(out)
    check = champion.experiment.spec.evolution.validation
    validator = Validator(champion.setup, check, "mean", champion.stage)
    try:
        score, errors = validator.score(champion.genes[None])
    finally:
        validator.close()
    assert not errors and score[0] == record["fitness"]
    # no generation's best scored better on the validation episodes than the champion, and
    # here the training best (150 steps) is not the one kept: it validated worse
    assert record["fitness"] >= max(float(r["validation"]) for r in rows)
    assert record["training_fitness"] < max(float(r["best"]) for r in rows)
    np.testing.assert_array_equal(genome_from_dict(record["genome"]).genes, champion.genes)

    again = tmp_path / "again"
    assert main(["evolve", "esp_double_pole", "--out", str(again), *POLE[:1], "2", *POLE[2:]]) == 0
    assert main(["resume", str(again), "--generations", "3"]) == 0
    assert metrics(again) == rows
    assert json.loads((again / "champion.json").read_text())["genome"] == record["genome"]


def test_validation_every_n_checks_every_nth_generation_and_the_last(tmp_path):
    out = tmp_path / "pole"
    every = ["--set", "evolution.validation={top: 2, episodes: 2, every: 3}"]
    assert main(["evolve", "esp_double_pole", "--out", str(out), "--generations", "5",
                 *POLE[2:-2], *every]) == 0
    rows = metrics(out)
    checked = [int(r["generation"]) for r in rows if r["validation"] not in ("", "nan")]
    assert checked == [0, 3, 4]  # every third, and the stage's last
    record = json.loads((out / "champion.json").read_text())
    assert record["found_in_generation"] in checked
    assert record["fitness"] >= max(float(rows[g]["validation"]) for g in checked)


def test_set_episode_engine_switches_the_engine_evolution_runs_on():
    from evosub.commands.runs import prepare_experiment
    from evosub.run.evaluate import ChunkEvaluator
    from evosub.run.setup import stage_setup
    from evosub.worlds.bullet import BulletWorld
    from evosub.worlds.kinematic import KinematicWorld

    for engine, cls in (("pybullet", BulletWorld), ("kinematic", KinematicWorld)):
        setup = stage_setup(prepare_experiment("recharge", [f"episode.engine={engine}"]), 0)
        evaluator = ChunkEvaluator(setup)
        try:
            world, _ = evaluator._ensure(2)
            assert setup.engine == engine and isinstance(world, cls)
        finally:
            evaluator.close()


def test_the_transfer_gap_compares_both_engines_on_the_same_episodes(tmp_path):
    out = tmp_path / "r"
    assert main(["evolve", "recharge", "--out", str(out), "--generations", "1", "--population",
                 "6", "--set", "episode.steps=30", "-q"]) == 0
    row = metrics(out)[0]
    # the kinematic engine and pybullet agree closely on the recharge arena: same individuals,
    # same episodes, a gap far below the spread of fitness in a generation
    assert abs(float(row["transfer_gap"])) < 0.05 and float(row["validation"]) > 0
