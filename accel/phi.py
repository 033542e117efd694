"""Φ's accounting of one control step, compiled, for the evaluator's batched episodes.

:class:`~evosub.worlds.tasks.phi.PhiTask` is the definition (numpy, so that it scores any
engine's or a real robot's log); at a generation's batch size its step is some twenty numpy
calls on arrays of a few hundred values, each costing its call rather than its arithmetic —
as much as a third of the kinematic world's own step. :class:`CompiledPhi` wraps a plain
``PhiTask`` (the evaluator does, ``evosub.run.evaluate.ChunkEvaluator.task``; subclasses such
as collect keep their own step) so that its step is one compiled call that gives the same
numbers: the same
operations in the same order (``v · (1 − √Δv) · (1 − i)``, added to the running sum; the dead
counter), ``np.maximum``/``np.minimum``'s NaN rule, and IEEE ``sqrt`` and ``abs``, which are
exact in both. Anything else — another task, inputs of another dtype or width — is left to the
task itself.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from evosub.accel.exact import maximum, minimum


@njit(cache=True, error_model="numpy")
def phi_step(wheels: np.ndarray, ir: np.ndarray, empty: np.ndarray, charger: np.ndarray,
             total: np.ndarray, dead: np.ndarray) -> None:
    """``PhiTask.step`` for ``P`` entries: ``total += Φ``, ``dead`` counted, in place.

    ``wheels (P, 2)`` applied commands, ``ir (P, S)`` readings, ``empty`` and ``charger``
    ``(P,)`` bool events; ``total (P,)`` float and ``dead (P,)`` int64 are the task's own.
    """
    for p in range(total.shape[0]):
        left, right = wheels[p, 0], wheels[p, 1]
        v = 0.5 * (abs(left) + abs(right))
        dv = minimum(0.5 * abs(left - right), 1.0)
        top = ir[p, 0]
        for j in range(1, ir.shape[1]):
            top = maximum(top, ir[p, j])
        i = minimum(maximum(top, 0.0), 1.0)
        total[p] = total[p] + v * (1.0 - math.sqrt(dv)) * (1.0 - i)
        dead[p] = dead[p] + 1 if (empty[p] and not charger[p]) else 0


_DTYPES = [np.dtype(np.float64), np.dtype(np.float64), np.dtype(np.bool_), np.dtype(np.bool_),
           np.dtype(np.float64), np.dtype(np.int64)]
"""What :func:`phi_step` takes: wheels, ir, empty, charger, total, dead."""
_ARRAYS = (np.ndarray,) * len(_DTYPES)


class CompiledPhi:
    """A :class:`~evosub.worlds.tasks.phi.PhiTask` whose step is :func:`phi_step`.

    Everything but :meth:`step` is the task's own (``reset``, ``done``, ``fitness``, …), and
    the step writes the task's own running sum and dead counter, so the task scores the
    episode whichever of the two stepped it.
    """

    def __init__(self, task: Any) -> None:
        self.task = task

    def __getattr__(self, name: str) -> Any:
        return getattr(self.task, name)

    def step(self, obs: Mapping[str, np.ndarray], commands: Mapping[str, np.ndarray],
             events: Mapping[str, np.ndarray], objects: np.ndarray | None = None) -> None:
        task = self.task
        total, dead = task._sum, task._dead
        p = total.shape[0]
        wheels, ir = events["wheels"], obs["ir"]
        empty, charger = events["battery_empty"], events["on_charger"]
        arrays = (wheels, ir, empty, charger, total, dead)
        if not (all(map(isinstance, arrays, _ARRAYS))
                and [a.dtype for a in arrays] == _DTYPES
                and wheels.shape == (p, 2) and ir.ndim == 2 and ir.shape[0] == p
                and ir.shape[1] > 0
                and empty.shape == charger.shape == dead.shape == total.shape == (p,)):
            task.step(obs, commands, events, objects)  # not what the kernel is built for
            return
        phi_step(wheels, ir, empty, charger, total, dead)

