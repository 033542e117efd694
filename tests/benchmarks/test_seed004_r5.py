"""R5's report script: the memory-or-clock rule, and a report on two tiny runs."""

from __future__ import annotations

import re

import pytest
from script_loader import load_script

from evosub.cli import main as evosub

r5 = load_script("benchmarks/seed004_r5.py")


@pytest.mark.parametrize("left, right, expected", [
    (0.45, 0.40, "memory"),   # scores whichever side the reward starts on
    (0.60, 0.02, "clock"),    # goes right then left whatever the floor says
    (0.02, 0.55, "clock"),
    (0.30, 0.12, "neither"),  # weaker side under half the stronger, but not a clean clock
    (0.05, 0.08, "neither"),  # finds little either way
])
def test_memory_or_clock(left, right, expected):
    assert r5.verdict(left, right) == expected


def test_the_report_draws_the_curves_and_tables_every_run(tmp_path, capsys):
    runs = []
    for seed in (0, 1):
        out = tmp_path / f"seed{seed}"
        assert evosub(["evolve", "ctrnn_line", "--out", str(out), "--seed", str(seed),
                       "--generations", "2", "--population", "6", "-q",
                       "--set", "episode.epochs=1",
                       "--set", "evolution.validation={top: 1, episodes: 1}",
                       "--set", "evolution.selection_params={k: 2, copies: 3}"]) == 0
        runs.append(str(out))
    capsys.readouterr()
    assert r5.main([*runs, "--out", str(tmp_path / "figures"), "--epochs", "1",
                    "--engine", "kinematic"]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "figures" / "r5_fitness.png").stat().st_size > 10_000
    rows = [line for line in out.splitlines() if line.startswith("| seed")]
    assert len(rows) == 2
    for row in rows:
        assert re.search(r"\| (memory|clock|neither) \|", row), row
    assert "last generation over 2 runs" in out
