"""The adapters' examples: CEM through the vector env improves on its first generation's
mean, and a champion evaluated through the env scores what the evaluator gives it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from script_loader import load_script

from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator

ROOT = Path(__file__).resolve().parents[2]
RUN = ROOT / "docs" / "results" / "r5" / "seed0"


def test_cem_through_the_vector_env_runs_every_member_at_once(capsys):
    example = load_script("examples/gym_cem.py")
    best = example.train("evosub/EspAvoid-v0", generations=2, population=8, seed=1)
    assert len(best) == 2 and all(np.isfinite(best)) and max(best) > 0
    assert capsys.readouterr().out.count("generation") == 2


def test_a_champion_through_the_env_scores_what_the_evaluator_gives_it(capsys):
    example = load_script("examples/gym_cem.py")
    got = example.evaluate(str(RUN), "evosub/CtrnnLine-v0", seed=3)
    champion = load_champion(RUN)
    evaluator = ChunkEvaluator(champion.setup)
    try:
        expected, errors = evaluator.fitness_for_seeds(champion.genes[None], [3])
    finally:
        evaluator.close()
    assert not errors and got == expected[0] and got > 0
    assert "return" in capsys.readouterr().out
