"""ESP (and the GA) on double pole balancing with velocities, beside the published count.

Slow (about 11 minutes on one core): run by ``make reference``, never by ``make test``.

Task: Wieland's double pole with velocities (``evosub.worlds.pole.double_pole``), solved when a
network keeps both poles up for 100,000 actions. Published: ESP 3,800 evaluations on average
(Gomez & Miikkulainen 1999, as tabulated by Stanley & Miikkulainen 2002 beside NEAT's 3,600).

Settings here: ``ESPGenerator`` with 5 tanh hidden neurons, one tanh force output, weights in
[−10, 10]; ESP with 20 members per sub-population × 10 trials (200 networks a generation),
Cauchy mutation (scale 0.3) at 0.1 per allele, the ESP robots paper's breeding otherwise (elitism 1,
roulette pairs, crossover 0.75, 2 outsiders), no burst mutation or restarts. Measured on
seeds 0–9: all solved; 6,201, 4,805, 5,064, 6,685, 12,401, 2,834, 4,828, 10,823, 7,914, 5,013
evaluations — mean 6,657, median 5,633 (1.5–1.75× the published mean), ≈ 11 min on one core.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from pole_helpers import evaluate_generator

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.evolution import ESP
from evosub.worlds.pole import PoleConfig, double_pole

pytestmark = pytest.mark.slow

PUBLISHED_ESP = 3_800
STEPS = 100_000
BUDGET = 40_000


def network(cfg: PoleConfig) -> ESPGenerator:
    return ESPGenerator(inputs=["pole"], channel_widths={"pole": cfg.n_obs}, n_hidden=5,
                        heads=[{"name": "force", "size": 1}], n_memory=0,
                        hidden_activation="tanh", output_activation="tanh", wheels=None,
                        motor_response=1.0, weight_range=(-10, 10))


def esp_evaluations(seed: int) -> int | None:
    cfg = double_pole()
    gen = network(cfg)
    esp = ESP(gen.esp_segments(), 20, seed, trials=10, mutation_noise="cauchy",
              mutation_scale=0.3, mutation_rate=0.1, weight_cap=10.0, init_scale=1.0)
    while esp.total_evaluations < BUDGET:
        nets = esp.ask()
        f = evaluate_generator(cfg, gen, nets, STEPS)
        hit = np.flatnonzero(f >= STEPS)
        if hit.size:
            return esp.total_evaluations + int(hit[0]) + 1
        esp.tell(f)
    return None


def test_esp_double_pole_with_velocities():
    counts, started = [], time.time()
    for seed in range(10):
        counts.append(esp_evaluations(seed))
        print(f"seed {seed}: {counts[-1]} evaluations ({time.time() - started:.0f} s)")
    solved = [c for c in counts if c is not None]
    print(f"ESP double pole with velocities: solved {len(solved)}/10, mean "
          f"{np.mean(solved):.0f}, median {np.median(solved):.0f} evaluations "
          f"(published ESP {PUBLISHED_ESP})")
    assert len(solved) == 10
    assert np.median(solved) <= 3 * PUBLISHED_ESP
