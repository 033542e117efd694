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
