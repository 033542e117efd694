"""The compiled Φ accounting is ``PhiTask.step``'s, bit for bit, NaN and all."""

from __future__ import annotations

import numpy as np

from evosub.accel.phi import CompiledPhi
from evosub.worlds.tasks.phi import PhiTask


def test_the_compiled_step_is_the_task_s_step() -> None:
    rng = np.random.default_rng(7)
    p = 64
    plain, task = PhiTask(life=50), PhiTask(life=50)
    fast = CompiledPhi(task)
    for t in (plain, fast):
        t.reset(p)
    for step in range(50):
        wheels = rng.uniform(-1.2, 1.2, (p, 2))
        ir = rng.uniform(-0.1, 1.1, (p, 8))
        if step % 7 == 3:  # NaN, infinities and signed zeros where numpy's rules decide
            wheels[rng.integers(p, size=4), rng.integers(2, size=4)] = np.nan
            ir[rng.integers(p, size=4), rng.integers(8, size=4)] = np.nan
            ir[rng.integers(p, size=2), 0] = np.inf
            wheels[rng.integers(p, size=2)] = -0.0
        events = {"wheels": wheels, "battery_empty": rng.random(p) < 0.3,
                  "on_charger": rng.random(p) < 0.5}
        for t in (plain, fast):
            t.step({"ir": ir}, {}, events)
        assert np.array_equal(plain._sum, task._sum, equal_nan=True)
        assert np.array_equal(plain._dead, task._dead)
        assert np.array_equal(plain.done(), fast.done())
    assert np.isnan(task._sum).any() and np.isfinite(task._sum).any()
    assert np.array_equal(plain.fitness(), fast.fitness(), equal_nan=True)


def test_inputs_it_is_not_built_for_go_to_the_task() -> None:
    plain, task = PhiTask(life=5), PhiTask(life=5)
    fast = CompiledPhi(task)
    for t in (plain, fast):
        t.reset(3)
    events = {"wheels": np.ones((3, 2), dtype=np.float32), "battery_empty": np.zeros(3, bool),
              "on_charger": np.zeros(3, bool)}
    for t in (plain, fast):
        t.step({"ir": np.zeros((3, 8))}, {}, events)
    assert np.array_equal(plain._sum, task._sum)


def test_every_other_kind_of_input_goes_to_the_task_too() -> None:
    """Lists, other dtypes, other shapes: the compiled step must not take them (the kernel
    would read them wrong or not at all); the task's own step gives its numbers or its error."""
    p = 3
    good = {"wheels": np.full((p, 2), 0.5), "battery_empty": np.zeros(p, bool),
            "on_charger": np.zeros(p, bool)}
    cases = [({}, {"ir": np.full((p, 8), 0.2).tolist()}),
             ({"battery_empty": np.zeros(p, dtype=np.int64)}, {}),
             ({"on_charger": [False] * p}, {}),
             ({"wheels": np.full((p, 3), 0.5)}, {}),
             ({"wheels": np.full((p, 2, 1), 0.5)}, {}),
             ({}, {"ir": np.full((p, 0), 0.2)}),
             ({}, {"ir": np.full((1, 8), 0.2)}),
             ({"battery_empty": np.zeros((p, 1), bool)}, {})]
    for events_change, obs_change in cases:
        events = {**good, **events_change}
        obs = {"ir": np.full((p, 8), 0.2), **obs_change}
        plain, task = PhiTask(life=5), PhiTask(life=5)
        fast = CompiledPhi(task)
        outcome = []
        for t in (plain, fast):
            t.reset(p)
            try:
                t.step(obs, {}, events)
                outcome.append(("ok", t._sum.tolist(), t._dead.tolist()))
            except Exception as exc:  # noqa: BLE001 - the same error either way
                outcome.append((type(exc).__name__, str(exc)))
        assert outcome[0] == outcome[1], (events_change, obs_change)
