"""R7 (docs/architecture.md, "Reference experiments"):
the generality paper's coverage study, at its full budget.

Slow: run by ``make reference``, never by ``make test``. ``evosub study
experiments/coverage_study_sensed.yaml`` — 8 runs trained in one environment each, 3 trained in
all eight (mean, worst, one at random per generation), 100 individuals × 250 generations each,
on the kinematic engine, every champion then tested in all eight worlds in both engines and on
12 held-out layouts: about 6,250 generations of one world; 67 minutes on this machine alone
(17 Dec), 88 beside two or three other runs (18 Dec).
The study goes to ``$EVOSUB_REFERENCE_DIR/coverage_study_sensed`` (default ``runs/reference/``)
and resumes from there, so an interrupted reference run continues where it stopped.

The study counts a cell as explored once the robot has come within sensing range of it (the
coverage task's ``reach``: the paper's diagonal is out of reach of a robot counting only the
cells its centre entered, docs/results/README.md, R7). The assertions are the paper's findings,
not its numbers:

- Table 3: each environment's best score is mostly on the diagonal — a controller is best in
  the world it was trained in (at least 6 of the 8 columns; the paper: all but d and e);
- §4.2 against §4.3: training on the worst case raises the worst environment's score over
  training on the mean, and the mean costs the worst-case champion little (at most 10 points);
- pybullet confirms the kinematic scores (each within 15 points).

Each finding is its own test, so a run reports which of them reproduce. On 18 Dec the second
fails (a tie at 64 %, the outline's ceiling in the open squares; docs/results/README.md, R7)
and the three others pass.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest

from evosub.commands.prepare import prepare_experiment
from evosub.commands.study import run_study
from evosub.spec.study import load_study

pytestmark = pytest.mark.slow

ROOT = Path(os.environ.get("EVOSUB_REFERENCE_DIR", "runs/reference"))
STUDY = Path(__file__).resolve().parents[2] / "experiments" / "coverage_study_sensed.yaml"


LABELS = list("abcdefgh")


@pytest.fixture(scope="module")
def table() -> dict[str, dict[str, dict[str, str]]]:
    """The study's table, per engine and run: the study runs (or resumes) once for the four
    findings, so each passes or fails on its own."""
    out = ROOT / "coverage_study_sensed"
    run_study(load_study(STUDY), out, prepare_experiment)
    with (out / "table.csv").open() as f:
        rows = list(csv.DictReader(f))
    print((out / "table.md").read_text())
    return {engine: {r["run"]: r for r in rows if r["engine"] == engine}
            for engine in ("kinematic", "pybullet")}


def test_r7_each_world_s_best_controller_was_trained_in_it(table) -> None:
    kin = table["kinematic"]
    on_diagonal = sum(
        max(LABELS, key=lambda trained, c=column: float(kin[trained][c])) == column
        for column in LABELS)
    assert on_diagonal >= 6


def test_r7_training_on_the_worst_case_raises_the_worst_world(table) -> None:
    kin = table["kinematic"]
    assert float(kin["worst"]["worst"]) > float(kin["mean"]["worst"])


def test_r7_the_worst_case_costs_the_mean_little(table) -> None:
    kin = table["kinematic"]
    assert float(kin["worst"]["mean"]) >= float(kin["mean"]["mean"]) - 0.10


def test_r7_pybullet_confirms_the_kinematic_scores(table) -> None:
    kin, bullet = table["kinematic"], table["pybullet"]
    for run, row in kin.items():
        for world in LABELS:
            assert abs(float(row[world]) - float(bullet[run][world])) <= 0.15, (run, world)
