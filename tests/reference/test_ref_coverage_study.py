"""R7 (docs/architecture.md, "Reference experiments"):
the generality paper's coverage study, at its full budget.

Slow: run by ``make reference``, never by ``make test``. ``evosub study
experiments/coverage_study_sensed.yaml`` — 8 runs trained in one environment each, 3 trained in
all eight (mean, worst, one at random per generation), 100 individuals × 250 generations each,
on the kinematic engine, every champion then tested in all eight worlds in both engines and on
12 held-out layouts: about 6,250 generations of one world; 67 minutes on this machine (17 Dec).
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


def test_r7_controllers_fit_their_world_and_the_worst_case_generalises() -> None:
    out = ROOT / "coverage_study_sensed"
    run_study(load_study(STUDY), out, prepare_experiment)
    with (out / "table.csv").open() as f:
        rows = list(csv.DictReader(f))
    print((out / "table.md").read_text())
    kin = {r["run"]: r for r in rows if r["engine"] == "kinematic"}
    labels = list("abcdefgh")
    on_diagonal = sum(
        max(labels, key=lambda trained, c=column: float(kin[trained][c])) == column
        for column in labels)
    assert on_diagonal >= 6
    assert float(kin["worst"]["worst"]) > float(kin["mean"]["worst"])
    assert float(kin["worst"]["mean"]) >= float(kin["mean"]["mean"]) - 0.10
    bullet = {r["run"]: r for r in rows if r["engine"] == "pybullet"}
    for run, row in kin.items():
        for world in labels:
            assert abs(float(row[world]) - float(bullet[run][world])) <= 0.15, (run, world)
