"""The T-junction analysis (the CTRNN paper §4.1): arm detection and the initial-state sweep."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import numpy as np
from script_loader import load_script

from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.cli import main
from evosub.run.champion import load_champion

_example = load_script("examples/tjunction_h2.py")
first_arm, sweep = _example.first_arm, _example.sweep

ROOT = Path(__file__).resolve().parents[2]


def test_first_arm_is_the_side_entered_first_above_the_junction():
    t = np.linspace(0, 1, 50)
    up = np.stack([np.zeros(50), -0.3 + 0.45 * t], axis=1)  # up the stem to y = 0.15
    left = np.concatenate([up, np.stack([-0.3 * t, np.full(50, 0.15)], axis=1)])
    right_then_left = np.concatenate([up, np.stack([0.3 * t, np.full(50, 0.15)], axis=1), left])
    stays = np.concatenate([up, up])
    low_side = np.concatenate([up[:10], np.stack([-0.2 * t, np.full(50, -0.25)], axis=1)])
    paths = [left, right_then_left[:100], stays, low_side]
    xy = np.stack([p[:100] if len(p) >= 100 else np.pad(p, ((0, 100 - len(p)), (0, 0)), "edge")
                   for p in paths], axis=1)
    arms, steps = first_arm(xy)
    assert arms == ["left", "right", "none", "none"]  # below the junction is not an arm
    assert steps[0] == 50 + np.flatnonzero(-0.3 * t < -0.10)[0]
    assert steps[2] == -1


def test_sweep_changes_only_the_initial_state_and_is_deterministic(tmp_path, capsys, monkeypatch):
    started = []
    original = CTRNNGenerator.on_reset

    def spy(self, mask, scope):  # the states every epoch of the sweep starts from
        original(self, mask, scope)
        started.append(self.state.copy())

    monkeypatch.setattr(CTRNNGenerator, "on_reset", spy)
    run = tmp_path / "tmaze"
    code = main(["evolve", "ctrnn_tmaze", "--out", str(run), "--generations", "1",
                 "--population", "6", "--set", "episode.trial_steps=[30, 20, 20, 20, 20]",
                 "--set", "evolution.selection_params={k: 2, copies: 3}"])
    assert code == 0
    champion = load_champion(run)
    values = [-2.5, 0.0, 2.5, -2.5]
    first = sweep(champion, values, neuron=2, steps=60)
    again = sweep(champion, values, neuron=2, steps=60)
    assert [c.value for c in first] == values
    assert first == again  # same seed, same start: a replay, bit for bit
    assert (first[0].arm, first[0].step) == (first[3].arm, first[3].step)  # same value, same run
    start = started[-1]
    assert start[:, 2].tolist() == values  # H2 starts where asked ...
    assert np.all(np.delete(start, 2, axis=1) == 0.0)  # ... every other neuron at 0

    out = tmp_path / "sweep.png"
    argv = sys.argv
    sys.argv = ["tjunction_h2.py", str(run), "--low", "-1", "--high", "1", "--step", "1",
                "--steps", "40", "--out", str(out)]
    try:
        runpy.run_path(str(ROOT / "examples" / "tjunction_h2.py"), run_name="__main__")
    except SystemExit as exc:
        assert exc.code == 0
    finally:
        sys.argv = argv
    printed = capsys.readouterr().out
    assert "neuron 2: initial state" in printed and "+1.00" in printed
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
