"""``CompiledController``: a :class:`~evosub.arbitration.Controller`'s step, compiled.

At a population's batch size (240 entries for a recharge generation) the numpy step costs
its hundreds of numpy calls — each 1.5-3 µs whatever its size — not its arithmetic. This
wrapper steps the same controller with three numba calls and four numpy ones
(:mod:`evosub.accel.kernels`) and gives the same numbers: commands, activations, winners,
signals, and every state it leaves behind.

There is one controller and one copy of its state. The kernels read and write the
controller's own arrays — its modules' levels, control and lock flags and non-finite counts,
its time slices, its last commands and signals, the avoid learner's weights, window, switch and
random stream — and the wrapper hands everything else (``reset``, ``set_parameters``, ``info``,
``nonfinite``, export and import of learned state, …) to the controller itself. So the numpy
:meth:`~evosub.arbitration.Controller.step` can take over at any step, and a run does not
depend on which of the two stepped it (``tests/accel/test_compiled.py`` holds them equal).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from evosub.accel.kernels import A_WHEELS, decide, networks, sample
from evosub.accel.plan import make_plan, unsupported
from evosub.arbitration import Controller, StepInfo


def accelerate(controller: Any) -> Any:
    """``controller`` with the compiled step when :func:`~evosub.accel.plan.unsupported`
    finds nothing against it; otherwise ``controller`` itself (the numpy step)."""
    if unsupported(controller) is not None:
        return controller
    return CompiledController(controller)


class CompiledController:
    """Steps a supported :class:`Controller` with the compiled kernels.

    Args:
        controller: A controller :func:`~evosub.accel.plan.unsupported` accepts.

    Raises:
        ValueError: for a controller it does not accept (naming why).
    """

    def __init__(self, controller: Controller) -> None:
        problem = unsupported(controller)
        if problem is not None:
            raise ValueError(f"the compiled step cannot step this controller: {problem}")
        self.controller = controller
        self.plan = make_plan(controller)
        self._mods = controller.modules
        self._gen = None if self.plan.avoid < 0 else self._mods[self.plan.avoid].generator
        self._sensors = tuple(controller.sensors)
        self._batch = -1
        self._params: list[np.ndarray] = []
        self._links: np.ndarray | None = None
        self._views: dict[str, tuple[np.ndarray, tuple[np.ndarray, ...]]] = {}

    def __getattr__(self, name: str) -> Any:
        return getattr(self.controller, name)

    @property
    def info(self) -> StepInfo | None:
        """The last step's :class:`StepInfo` (the controller's)."""
        return self.controller.info

    def reset(self, mask: np.ndarray | int, rng: Any = None, scope: Any = "episode") -> None:
        """The controller's :meth:`~evosub.arbitration.Controller.reset`."""
        self.controller.reset(mask, rng, scope)

    # ------------------------------------------------------------------ tables
    def _tables(self, p: int) -> None:
        """Activation weights ``(M, P, N)`` and links ``(P, M, M)``, rebuilt when the
        controller's parameters or batch changed (an install: once per chunk)."""
        params = [m.network.params for m in self._mods]
        links = self.controller.links
        if (p == self._batch and links is self._links
                and all(a is b for a, b in zip(params, self._params, strict=True))):
            return
        n_mod, n_max = self.plan.cols.shape
        self._w = np.zeros((n_mod, p, n_max))
        self._w_self = np.zeros((n_mod, p))
        self._bias = np.zeros((n_mod, p))
        for i, (m, w) in enumerate(zip(self._mods, params, strict=True)):
            n = m.network.n_inputs
            self._w[i, :, :n] = w[:, :n]
            self._w_self[i] = w[:, n]
            self._bias[i] = w[:, -1]
        lk = np.broadcast_to(np.asarray(links).astype(bool), (p, n_mod, n_mod))
        self._lk = np.ascontiguousarray(lk & ~np.eye(n_mod, dtype=bool))
        self._batch, self._params, self._links = p, params, links
        self._args = np.empty((n_mod, p))
        self._light = np.zeros((2, p))
        self._logits = np.empty((p, 4))
        self._rows = np.empty(p, dtype=np.int64)
        if self._gen is None:  # the kernels' avoid arguments, never read
            self._none = (np.zeros((0, 4, 9)), np.zeros(0, dtype=np.int64), np.zeros((0, 9)),
                          np.zeros((0, 4)), np.zeros(0), np.zeros(0, dtype=bool),
                          np.zeros((0, 1)), np.zeros(0, dtype=np.int64),
                          np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool),
                          np.zeros(0, dtype=np.uint64), np.zeros(0, dtype=np.uint64),
                          np.zeros((4, 4)), np.zeros((4, 4)))

    def _block(self, key: str, arrays: list[np.ndarray]) -> np.ndarray:
        """``np.stack(arrays)``, or the block they are rows of already (the last step's)."""
        cached = self._views.get(key)
        if cached is not None and all(a is v for a, v in zip(arrays, cached[1], strict=True)):
            return cached[0]
        block = np.stack(arrays)
        self._views[key] = (block, tuple(block))
        return block

    def _adopt(self, key: str, block: np.ndarray) -> tuple[np.ndarray, ...]:
        """Rows of ``block`` as views, remembered so the next step finds them."""
        rows = tuple(block)
        self._views[key] = (block, rows)
        return rows

    # ------------------------------------------------------------------ stepping
    def step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """One control step, the same as the controller's
        :meth:`~evosub.arbitration.Controller.step`."""
        ctl = self.controller
        p = ctl.batch_size
        plan = self.plan
        if p == 0 or any(s not in obs for s in self._sensors):
            return ctl.step(obs)  # its error
        channels = {**obs, **ctl._signals}
        x = np.concatenate([channels[c] for c in plan.channels], axis=1)
        if x.dtype != np.float64 or x.shape != (p, plan.width):
            return ctl.step(obs)  # not what the kernels are built for
        self._tables(p)
        mods = self._mods
        prev = self._block("level", [m.level for m in mods])
        with np.errstate(all="ignore"):
            networks(x, plan.cols, plan.ints, self._w, self._w_self, self._bias, prev,
                     plan.light_cols, plan.vectors, self._args, self._light)
            th = np.tanh(self._args)
            bearing = np.arctan2(self._light[1], self._light[0])
        n_mod, n_res = len(mods), len(ctl.resources)
        levels = np.empty((n_mod, p))
        levels_pm = np.empty((p, n_mod))
        active = np.empty((p, n_mod), dtype=bool)
        suppressed = np.empty((p, n_mod), dtype=bool)
        fresh = np.empty((p, n_res), dtype=np.int64)
        winners = np.empty((p, n_res), dtype=np.int64)
        control = np.empty((n_mod, p), dtype=bool)
        locked = np.empty((n_mod, p), dtype=bool)
        commands = np.empty((n_res, p, 2))
        last = self._block("last", [ctl._last[r] for r in ctl.resources])
        nonfinite = self._block("nonfinite", [m.nonfinite for m in mods])
        for m, counts in zip(mods, self._views["nonfinite"][1], strict=True):
            m.nonfinite = counts  # counted in place, in the block the kernel writes
        prev_control = self._block("control", [m.in_control for m in mods])
        prev_locked = self._block("locked", [m.locked for m in mods])
        slices = ctl._slices
        gen = self._gen
        signal = np.zeros((p, 1))
        if gen is None:
            (weights, action, feats, policy, prox, pending, buf, pos, count, learning,
             keys, counter, r_target, p_target) = self._none
            reinforcement = np.zeros(0)
        else:
            weights, action, feats, policy = gen.weights, gen.action, gen._x, gen._pi
            prox, pending, learning = gen._prox, gen._pending, gen.switch.learning
            buf, pos, count = gen.window.buf, gen.window.pos, gen.window.count
            keys, counter = gen.random.keys, gen.random.counter
            r_target, p_target = gen._reward_target, gen._penalty_target
            reinforcement = np.empty(p)
        n_rows = decide(
            x, th, self._light, bearing, plan.ints, plan.floats, plan.battery_col,
            plan.floor_col, plan.ir_cols, ctl.threshold, self._lk, ctl.drives, plan.hold,
            plan.low, plan.high, prev_control, prev_locked, nonfinite, slices.holder,
            slices.held, last, levels, levels_pm, active, suppressed, fresh, winners, control,
            locked, commands, plan.av, plan.ai, r_target, p_target, weights, action,
            reinforcement, feats, policy, prox, pending, buf, pos, count, learning, counter,
            signal, self._logits, self._rows,
        )
        if n_rows:
            with np.errstate(all="ignore"):
                e = np.exp(self._logits[:n_rows])
            assert gen is not None  # only the avoid learner has rows
            sample(e, self._rows, n_rows, keys, counter, gen.table, action, policy, commands,
                   int(plan.ai[A_WHEELS]), plan.low, plan.high)
        for m, lv, c, lk in zip(mods, self._adopt("level", levels),
                                self._adopt("control", control),
                                self._adopt("locked", locked), strict=True):
            m.level, m.in_control, m.locked = lv, c, lk
        if gen is not None:
            gen.reinforcement = reinforcement
        cmd = dict(zip(ctl.resources, self._adopt("last", commands), strict=True))
        signals = dict.fromkeys(plan.signals, signal)
        ctl._last = cmd
        ctl._signals = signals
        ctl._prev_active = active
        ctl.info = StepInfo(levels_pm, active, suppressed, fresh, winners, signals)
        return {r: c.copy() for r, c in cmd.items()}
