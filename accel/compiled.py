"""``CompiledController``: a :class:`~evosub.arbitration.Controller`'s step, compiled.

At a population's batch size (240 entries for a recharge generation) the numpy step costs
its hundreds of numpy calls — each 1.5-3 µs whatever its size — not its arithmetic. This
wrapper steps the same controller with three numba calls and four numpy ones
(:mod:`evosub.accel.kernels`) and gives the same numbers: commands, activations, winners,
signals, and every state it leaves behind.

There is one controller and one copy of its state. Before its first step (and whenever
something else replaced one of them: a reset to a new batch size, a numpy step) the wrapper
moves the controller's per-entry state arrays — its modules' levels, control and lock flags
and non-finite counts, its time slices and last commands, the avoid learner's proximity,
reinforcement, action, window and switch, random keys and counters — into a few blocks and
points the objects' attributes at rows of them, so the kernels read and write the controller's
own state through a handful of arguments. Everything else (``reset``, ``set_parameters``,
``info``, ``nonfinite``, export and import of learned state, …) is the controller's. So the
numpy :meth:`~evosub.arbitration.Controller.step` can take over at any step, and a run does
not depend on which of the two stepped it (``tests/accel/test_compiled.py`` holds them equal).
"""

from __future__ import annotations

import operator
from collections.abc import Mapping
from typing import Any

import numpy as np

from evosub.accel.kernels import decide, networks, sample
from evosub.accel.plan import MAX_CHANNELS, make_plan, unsupported
from evosub.arbitration import Controller, StepInfo
from evosub.arbitration.stack import split_weights

_SHAPE, _DTYPE = operator.attrgetter("shape"), operator.attrgetter("dtype")
_PARAMS = operator.attrgetter("network.params")  # a module's activation genes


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
        self._sensors = frozenset(controller.sensors)
        self._signal_names = frozenset(controller.signal_widths)
        self._batch = -1
        self._params: list[np.ndarray] = []
        self._links: np.ndarray | None = None
        # (owner, attribute, the row view it must still be) of every bound state array
        self._owners: list[Any] = []
        self._names: list[str] = []
        self._bound: list[np.ndarray] = []
        self._bound_batch = -1
        self._last_dict: dict[str, np.ndarray] = {}
        self._blocks: dict[str, np.ndarray] = {}
        # what the step reads each time, fixed by the plan: (name, a signal?) per channel
        self._sources = [(c, c in self._signal_names) for c in self.plan.channels]
        self._shapes: list[tuple[int, int]] = []  # (P, width) of each channel, for the batch
        self._dtypes = [np.dtype(np.float64)] * len(self.plan.channels)
        self._param_ids: list[int] = []
        self._info: StepInfo | None = None  # the info this wrapper's last step left

    def __getattr__(self, name: str) -> Any:
        return getattr(self.controller, name)

    @property
    def info(self) -> StepInfo | None:
        """The last step's :class:`StepInfo` (the controller's)."""
        return self.controller.info

    def reset(self, mask: np.ndarray | int, rng: Any = None, scope: Any = "episode") -> None:
        """The controller's :meth:`~evosub.arbitration.Controller.reset` (the next step checks
        the bound state again: a reset may have allocated new arrays)."""
        self._info = None
        self.controller.reset(mask, rng, scope)

    # ------------------------------------------------------------------ tables and state
    def _tables(self, p: int) -> None:
        """Activation weights ``(M, P, N)`` and link bit sets ``(P, M)``, rebuilt when the
        controller's parameters or batch changed (an install: once per chunk)."""
        params = list(map(_PARAMS, self._mods))
        links = self.controller.links
        if (p == self._batch and links is self._links
                and list(map(id, params)) == self._param_ids):  # self._params keeps them alive
            return
        n_mod, n_max = self.plan.cols.shape
        self._w, self._w_self, self._bias = split_weights(self._mods, params, p, n_max)
        lk = np.broadcast_to(np.asarray(links).astype(bool), (p, n_mod, n_mod))
        lk = lk & ~np.eye(n_mod, dtype=bool)  # nonzero inhibits; never itself
        self._lk = (lk.astype(np.int64) << np.arange(n_mod, dtype=np.int64)).sum(axis=2)
        self._batch, self._params, self._links = p, params, links
        self._param_ids = list(map(id, params))
        self._args = np.empty((n_mod, p))
        self._light = np.zeros((2, p))
        self._logits = np.empty((p, 4))
        self._rows = np.empty(p, dtype=np.int64)
        self._x = np.empty((p, self.plan.width))
        self._dummy = np.zeros((p, 1))

    def _places(self) -> list[tuple[str, list[tuple[Any, str]]]]:
        """Each state block and the ``(owner, attribute)`` of its rows, in row order."""
        ctl, mods, gen = self.controller, self._mods, self._gen
        slices = ctl._slices
        flags = [(m, "in_control") for m in mods] + [(m, "locked") for m in mods]
        counts = [(m, "nonfinite") for m in mods]
        avoid_f: list[tuple[Any, str]] = []
        streams: list[tuple[Any, str]] = []
        if gen is not None:
            flags += [(gen, "_pending"), (gen.switch, "learning")]
            counts += [(gen, "action"), (gen.window, "pos"), (gen.window, "count")]
            avoid_f = [(gen, "_prox"), (gen, "reinforcement")]
            streams = [(gen.random, "keys"), (gen.random, "counter")]
        return [("level", [(m, "level") for m in mods]), ("flags", flags),
                ("counts", counts), ("avoid_f", avoid_f), ("streams", streams),
                ("slices", [(slices, "holder"), (slices, "held")]),
                ("last", [(ctl._last, r) for r in ctl.resources])]

    def _bind(self, p: int) -> None:
        """Move the controller's state arrays into blocks and point it at their rows."""
        self._owners, self._names, self._bound = [], [], []
        blocks: dict[str, np.ndarray] = {}
        for key, places in self._places():
            arrays = [o[a] if isinstance(o, dict) else getattr(o, a) for o, a in places]
            if key == "flags":  # the learner's rows follow the modules' (absent: zeros)
                arrays += [np.zeros(p, dtype=bool)] * (2 * len(self._mods) + 2 - len(arrays))
            elif key == "counts":
                arrays += [np.zeros(p, dtype=np.int64)] * (len(self._mods) + 3 - len(arrays))
            elif key == "avoid_f" and not arrays:
                arrays = [np.zeros(p)] * 2
            elif key == "streams" and not arrays:
                arrays = [np.zeros(p, dtype=np.uint64)] * 2
            block = np.ascontiguousarray(np.stack(arrays))
            blocks[key] = block
            for (owner, attr), row in zip(places, block, strict=False):
                if isinstance(owner, dict):
                    owner[attr] = row
                else:
                    setattr(owner, attr, row)
                    self._owners.append(owner)
                    self._names.append(attr)
                    self._bound.append(row)
        self._blocks = blocks
        self._last_dict = self.controller._last
        self._bound_batch = p

    def _is_bound(self, p: int) -> bool:
        """Every state array is still the row of a block it was bound to.

        Checked attribute by attribute after anything but this wrapper's own step: a reset (it
        may allocate), a numpy step (it replaces arrays; it also replaces ``info``), a first
        step. Between two of its own steps — ``info`` still the one it left, the batch, the
        last commands and the first module's level row unchanged — nothing has run that
        replaces them, and the check is skipped.
        """
        ctl = self.controller
        if p != self._bound_batch or ctl._last is not self._last_dict:
            return False
        if ctl.info is self._info and self._info is not None and (
                self._mods[0].level is self._bound[0]):
            return True
        return all(map(operator.is_, map(getattr, self._owners, self._names), self._bound))

    # ------------------------------------------------------------------ stepping
    def step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """One control step, the same as the controller's
        :meth:`~evosub.arbitration.Controller.step`."""
        ctl = self.controller
        p = ctl.batch_size
        plan = self.plan
        if p == 0 or not obs.keys() >= self._sensors:
            return ctl.step(obs)  # its error
        sig = ctl._signals
        chans = [sig[c] if signal else obs[c] for c, signal in self._sources]
        if len(self._shapes) != len(chans) or self._shapes[0][0] != p:
            self._shapes = [(p, w) for w in plan.widths]
        if (list(map(_SHAPE, chans)) != self._shapes
                or list(map(_DTYPE, chans)) != self._dtypes):
            return ctl.step(obs)  # not what the kernels take as they are: float64 (P, width)
        self._tables(p)
        if not self._is_bound(p):
            self._bind(p)
        b = self._blocks
        level = b["level"]
        chans += [self._dummy] * (MAX_CHANNELS - len(chans))
        x = self._x
        networks(*chans, plan.starts, x, plan.cols, plan.ints, self._w, self._w_self,
                 self._bias, level, plan.light_cols, plan.vectors, self._args, self._light)
        # numpy's own tanh and arctan2 (kernels docstring); neither warns, whatever the input
        th = np.tanh(self._args)
        bearing = np.arctan2(self._light[1], self._light[0])
        n_mod, n_res = len(self._mods), len(ctl.resources)
        levels_pm = np.empty((p, n_mod))
        info_b = np.empty((2, p, n_mod), dtype=bool)
        info_i = np.empty((2, p, n_res), dtype=np.int64)
        signal = np.empty((p, 1))
        gen = self._gen
        if gen is None:
            weights, feats, policy, buf = self._none(p)
        else:
            weights, feats, policy, buf = gen.weights, gen._x, gen._pi, gen.window.buf
        n_rows = decide(
            x, th, self._light, bearing, plan.ints, plan.floats, plan.gi, plan.gf,
            plan.ir_cols, self._lk, ctl.drives, plan.res, level, b["flags"], b["counts"],
            b["avoid_f"], b["slices"], b["last"], weights, feats, policy, buf, b["streams"],
            plan.targets, levels_pm, info_b, info_i, signal, self._logits, self._rows,
        )
        if n_rows:  # exp cannot warn: the logits are shifted to at most 0
            sample(np.exp(self._logits[:n_rows]), self._rows, n_rows, b["streams"],
                   plan.table, b["counts"], policy, b["last"], plan.gi, plan.res)
        if gen is not None:
            signals = {plan.signals[0]: signal}
        else:
            signals = {}
        ctl._signals = signals
        active = info_b[0]
        ctl._prev_active = active
        ctl.info = self._info = StepInfo(levels_pm, active, info_b[1], info_i[0], info_i[1],
                                         signals)
        return {r: c.copy() for r, c in self._last_dict.items()}

    def _none(self, p: int) -> tuple[np.ndarray, ...]:
        """The kernels' avoid-learner arguments for a controller without one (never read)."""
        return np.zeros((p, 4, 9)), np.zeros((p, 9)), np.zeros((p, 4)), np.zeros((p, 1))
