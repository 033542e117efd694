"""``NetworkStack``: the activation networks of a controller's modules as one computation.

At a population's batch size a control step costs numpy calls, not arithmetic: each module's
network is a gather, a product, a sum, the recurrent and bias terms and a sigmoid — ten calls
for a few thousand numbers. The stack lays the modules' inputs side by side in one
``(F, P, n)`` block (zero-padded to the longest) with their weights, and computes every
network with one product, one sum, and one each of the rest.

The outcome is each module's own network, bit for bit, which is why only some modules are
stacked together:
- numpy sums a short row pairwise — sequentially below 8 values; from 8 on, 8 partial sums
  over the first multiple of 8 values, then the rest one by one — so zero padding changes
  nothing as long as the padded length keeps the number of whole blocks of 8 (``n // 8``);
- the recurrent term is added only to recurrent networks.
So a stack holds the modules of one ``(n // 8, recurrent)`` class, the largest one (every
module of the stock architectures: 8 to 10 inputs, recurrent); the others, and any module
with its own ``activation`` hook, compute their networks as before.
``tests/arbitration/test_stack.py`` holds the stack to the modules' networks.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from evosub.behaviours import Module
from evosub.behaviours.activation import ActivationNetwork, sigmoid

MAX_STACKED_INPUTS = 128
"""numpy's pairwise sum splits rows longer than this recursively: no padding rule there."""


def stackable(module: Module) -> bool:
    """A module whose activation is its network then :meth:`Module.gate` (the default)."""
    return (type(module).activation is Module.activation
            and type(module.network) is ActivationNetwork
            and 0 < module.network.n_inputs <= MAX_STACKED_INPUTS)


def split_weights(
    modules: Sequence[Module], params: Sequence[np.ndarray], rows: int, width: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each module's activation parameters ``(rows, n + 2)`` as input weights zero-padded to
    ``(M, rows, width)``, self weights ``(M, rows)`` and biases ``(M, rows)``: the layout both
    the stacked numpy networks and the compiled step (``evosub.accel``) compute with."""
    w = np.zeros((len(params), rows, width))
    w_self = np.zeros((len(params), rows))
    bias = np.zeros((len(params), rows))
    for k, (m, p) in enumerate(zip(modules, params, strict=True)):
        n = m.network.n_inputs
        w[k, :, :n] = p[:, :n]
        w_self[k] = p[:, n]
        bias[k] = p[:, -1]
    return w, w_self, bias


class NetworkStack:
    """The networks of the stackable modules of the largest class, computed together.

    Args:
        modules: A controller's modules, in order.
    """

    def __init__(self, modules: Sequence[Module]) -> None:
        classes: dict[tuple[int, bool], list[int]] = {}
        for i, m in enumerate(modules):
            if stackable(m):
                key = (m.network.n_inputs // 8, m.network.recurrent)
                classes.setdefault(key, []).append(i)
        best = max(classes.values(), key=len, default=[])
        self.members: tuple[int, ...] = tuple(best) if len(best) > 1 else ()
        self._modules = [modules[i] for i in self.members]
        self.recurrent = bool(self._modules) and self._modules[0].network.recurrent
        self.width = max((m.network.n_inputs for m in self._modules), default=0)
        # (row, channel, slice, first column, width): where each input goes in the block
        self._writes = []
        for f, m in enumerate(self._modules):
            col = 0
            for name, sl in m._parsed:
                w = len(range(m.channel_widths[name])[sl]) if sl is not None else (
                    m.channel_widths[name])
                self._writes.append((f, name, sl, col, w))
                col += w
        self._x = np.zeros((len(self._modules), 0, self.width))
        self._prev = np.zeros((len(self._modules), 0))
        self._params_of: list[np.ndarray | None] = [None] * len(self._modules)
        self._w = self._w_self = self._bias = np.zeros(0)

    def __bool__(self) -> bool:
        return bool(self.members)

    def _weights(self) -> None:
        """Rebuild the stacked weights when any member's parameters changed."""
        params = [m.network.params for m in self._modules]
        if all(p is q for p, q in zip(params, self._params_of, strict=True)):
            return
        rows = max(p.shape[0] for p in params)
        self._w, self._w_self, self._bias = split_weights(self._modules, params, rows, self.width)
        self._params_of = params

    def __call__(self, channels: Mapping[str, np.ndarray], batch: int) -> np.ndarray:
        """``(F, P)``: row ``f`` is member ``f``'s network output for these channels."""
        self._weights()
        if self._x.shape[1] != batch:
            self._x = np.zeros((len(self._modules), batch, self.width))  # padding stays 0
            self._prev = np.zeros((len(self._modules), batch))
        x = self._x
        for f, name, sl, col, w in self._writes:
            x[f, :, col : col + w] = channels[name] if sl is None else channels[name][:, sl]
        s = (x * self._w).sum(axis=2)
        if self.recurrent:
            prev = self._prev
            for f, m in enumerate(self._modules):
                prev[f] = m.level
            s = s + self._w_self * prev
        return sigmoid(s + self._bias)
