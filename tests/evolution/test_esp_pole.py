"""ESP and the GA each solve single pole balancing within a stated budget.

Task: single pole with velocities (``evosub.worlds.pole.single_pole``), solved = 1,000 actions
(20 s simulated) from the 4.5° start. Network: ``ESPGenerator`` with 5 tanh hidden neurons and
one tanh ``force`` output; weights in [−10, 10] (the pole's scaled inputs need gains above
the ESP robots paper's ±1 cap). Budget asserted: 3,000 evaluations per run, seeds 0–2 each. Measured
with these settings over seeds 0–9: ESP 7–1,234 evaluations (median 115), GA 12–1,904
(median 191).
"""

from __future__ import annotations

import numpy as np
import pytest
from pole_helpers import evaluate_generator

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.evolution import ESP, GeneticAlgorithm
from evosub.genomes import GenomeLayout, Segment
from evosub.worlds.pole import PoleConfig, single_pole

BUDGET = 3_000
STEPS = 1_000


def network(cfg: PoleConfig) -> ESPGenerator:
    return ESPGenerator(inputs=["pole"], channel_widths={"pole": cfg.n_obs}, n_hidden=5,
                        heads=[{"name": "force", "size": 1}], n_memory=0,
                        hidden_activation="tanh", output_activation="tanh", wheels=None,
                        motor_response=1.0, weight_range=(-10, 10))


def first_solution(fitness: np.ndarray, before: int) -> int | None:
    hit = np.flatnonzero(fitness >= STEPS)
    return None if hit.size == 0 else before + int(hit[0]) + 1


def esp_evaluations(seed: int) -> int | None:
    cfg = single_pole()
    gen = network(cfg)
    esp = ESP(gen.esp_segments(), 20, seed, trials=10, mutation_noise="cauchy",
              mutation_scale=0.3, mutation_rate=0.1, weight_cap=10.0, init_scale=1.0)
    while esp.total_evaluations < BUDGET:
        nets = esp.ask()
        f = evaluate_generator(cfg, gen, nets, STEPS)
        done = first_solution(f, esp.total_evaluations)
        if done is not None:
            return done
        esp.tell(f)
    return None


def ga_evaluations(seed: int) -> int | None:
    cfg = single_pole()
    gen = network(cfg)
    layout = GenomeLayout((Segment("w", "real", gen.n_params, 0, -10.0, 10.0),))
    ga = GeneticAlgorithm(layout, 50, seed, selection="truncation",
                          selection_params={"k": 10, "copies": 5}, elitism=1,
                          crossover="single_point", crossover_prob=0.5,
                          mutations=[{"kind": "gaussian", "rate": 0.1, "sigma": 0.05}])
    while ga.total_evaluations < BUDGET:
        genes = ga.ask()
        f = evaluate_generator(cfg, gen, layout.decode(genes)["w"], STEPS)
        done = first_solution(f, ga.total_evaluations)
        if done is not None:
            return done
        ga.tell(f)
    return None


@pytest.mark.parametrize("seed", range(3))
def test_esp_solves_single_pole_within_budget(seed):
    n = esp_evaluations(seed)
    assert n is not None and n <= BUDGET


@pytest.mark.parametrize("seed", range(3))
def test_ga_solves_single_pole_within_budget(seed):
    n = ga_evaluations(seed)
    assert n is not None and n <= BUDGET
