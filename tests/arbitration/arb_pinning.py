"""Action sequences of the experiments' controllers, loaded from JSON written before the
stock modules became presets (``tests/arbitration/fixtures/``), on a fixed input stream.

``test_arb_pinned.py`` replays them: loading the old files with the new code must give
bit-identical commands, winners, activations and signals.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from evosub.arbitration import Controller

FIXTURES = Path(__file__).parent / "fixtures"
FILES = ("recharge", "collect", "collect_evolved", "esp_avoid", "ctrnn_tmaze")
P = 2
STEPS = 200
BINARY = {"floor", "barrier"}


def load(name: str) -> Controller:
    return Controller.from_dict(json.loads((FIXTURES / f"{name}.json").read_text()))


def input_stream(seed: int, widths: dict[str, int], p: int = P, steps: int = STEPS):
    rng = np.random.default_rng(seed)

    def draw(name: str, w: int) -> np.ndarray:
        if name in BINARY:
            return (rng.random((p, w)) < 0.4).astype(float)
        if name == "ir":
            return rng.random((p, w)) ** 3
        return rng.random((p, w))

    now = {k: draw(k, w) for k, w in sorted(widths.items())}
    out = []
    for _ in range(steps):
        for k, w in sorted(widths.items()):
            change = rng.random((p, 1)) < 0.3
            now[k] = np.where(change, draw(k, w), now[k])
        out.append({k: v.copy() for k, v in now.items()})
    return out


def record_controller(name: str) -> dict[str, np.ndarray]:
    ctl = load(name)
    ctl.reset(P, [np.random.default_rng(s) for s in (21, 22)])
    rows: dict[str, list[np.ndarray]] = {}
    for obs in input_stream(5, dict(ctl.sensors)):
        commands = ctl.step(obs)
        info = ctl.info
        assert info is not None
        items = {**commands, "winners": info.winners, "activations": info.activations,
                 **{f"signal:{k}": v for k, v in info.signals.items()}}
        for k, v in items.items():
            rows.setdefault(k, []).append(np.array(v, copy=True))
    return {k: np.stack(v) for k, v in rows.items()}


def record_all() -> dict[str, np.ndarray]:
    return {f"{n}/{k}": v for n in FILES for k, v in record_controller(n).items()}
