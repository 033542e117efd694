"""`make bench` runs (a tiny budget): the bare loop and World.step make the same calls."""

from __future__ import annotations

import re

from script_loader import load_script

main = load_script("benchmarks/bench.py").main


def test_bench_prints_both_rates_their_ratio_and_memory(capsys):
    assert main(["--steps", "64", "--repeats", "1", "--resets", "50"]) == 0
    out = capsys.readouterr().out
    rows = re.findall(r"batch\s+(\d+): bare pybullet loop\s+(\d+) steps/s\s+world.step\s+(\d+) "
                      r"steps/s\s+ratio ([\d.]+)", out)
    assert [r[0] for r in rows] == ["1", "32"]
    assert all(float(r[3]) > 0 for r in rows)
    assert "memory: RSS" in out
