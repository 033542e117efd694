"""Action sequences of every stock module on a fixed random input stream.

Recorded with the code *before* the stock modules became presets (see
``tests/behaviours/fixtures/README.md``) and replayed by ``test_bh_pinned.py``: the
same genes and inputs must give bit-identical activations, commands and signals.
Only API that both the old classes and the presets offer is used here:
``STOCK_MODULES[name](**config)``, ``reset``, ``step``.
"""

from __future__ import annotations

import numpy as np

from evosub.arbitration.controller_json import LEGACY_CONFIG
from evosub.behaviours import STOCK_MODULES

P = 3
STEPS = 160

COLLECT = {
    "identify": {"near": 0.8, "speed": 0.3, "back_speed": 0.1, "lower_steps": 4, "probe_steps": 6},
    "grasp": {"near": 0.8, "speed": 0.3, "back_speed": 0.1, "back_steps": 8, "move_steps": 4},
    "release": {"near": 0.95, "speed": 0.3, "back_speed": 0.3, "move_steps": 4},
}

CASES: dict[str, list[dict]] = {
    "wander": [{}, {"speed": 0.7}, {"adaptive": True}, {"adaptive": True, "noise": 0.1,
                                                       "learning": "auto"}],
    "follow_light": [{}, {"speed": 0.4, "gain": 2.0}],
    "recharge": [{}, {"latch": False}, {"drives": ["wheels"], "full": 0.8, "latch_level": 0.7}],
    "avoid": [{}, {"learning": "auto", "resume_below": 0.3, "pause_above": 0.6},
              {"proximity": "sum", "beta": 2.0, "window": 10}],
    "identify": [{}, COLLECT["identify"], {"idle_when_done": False, "learning": "off"}],
    "grasp": [{}, COLLECT["grasp"], {"latch": False, "threshold": 0.3}],
    "release": [{}, COLLECT["release"], {"latch_level": 0.6, "retreat_steps": 2}],
}

WIDTHS = {"ir": 8, "light": 8, "floor": 1, "battery": 1, "barrier": 1, "gripper_state": 2,
          "identify.object_class": 2}
BINARY = {"floor", "barrier"}


def input_stream(seed: int, widths: dict[str, int], p: int = P, steps: int = STEPS):
    """Sticky random channels: each entry changes a channel with probability 0.3 a step."""
    rng = np.random.default_rng(seed)

    def draw(name: str, w: int) -> np.ndarray:
        if name in BINARY:
            return (rng.random((p, w)) < 0.4).astype(float)
        if name == "ir":
            return rng.random((p, w)) ** 3
        return rng.random((p, w))

    now = {k: draw(k, w) for k, w in widths.items()}
    out = []
    for _ in range(steps):
        for k, w in widths.items():
            change = rng.random((p, 1)) < 0.3
            now[k] = np.where(change, draw(k, w), now[k])
        out.append({k: v.copy() for k, v in now.items()})
    return out


def activation_genes(module, seed: int) -> np.ndarray:
    """Entry 0: the suggested genes (if they fit); 1: random; 2: always on."""
    n = module.n_params
    rng = np.random.default_rng(seed)
    suggested = np.asarray(STOCK_MODULES[module_type(module)].suggested_activation_params())
    first = suggested if suggested.size == n else rng.normal(size=n)
    on = np.r_[np.zeros(n - 1), 10.0]
    return np.stack([first, 3.0 * rng.normal(size=n), on])


def module_type(module) -> str:
    return module.name


def record_module(name: str, case: int) -> dict[str, np.ndarray]:
    """Levels, commands and signals ``(STEPS, P, w)`` of one configured stock module."""
    # the stock modules as they were when recorded (a version-1 controller file's meaning)
    config = {**LEGACY_CONFIG.get(name, {}), **CASES[name][case]}
    module = STOCK_MODULES[name](**config)
    module.set_params(activation_genes(module, 100 + case))
    module.reset(P, [np.random.default_rng(s) for s in (11, 12, 13)])
    rows: dict[str, list[np.ndarray]] = {}
    for obs in input_stream(7 + case, WIDTHS):
        level, commands, signals = module.step(obs)
        rows.setdefault("level", []).append(level.copy())
        for k, v in {**commands, **signals}.items():
            rows.setdefault(k, []).append(v.copy())
    return {k: np.stack(v) for k, v in rows.items()}


def record_all() -> dict[str, np.ndarray]:
    out = {}
    for name, cases in CASES.items():
        for i in range(len(cases)):
            for key, arr in record_module(name, i).items():
                out[f"{name}/{i}/{key}"] = arr
    return out
