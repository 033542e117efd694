"""``Arbiter``: the arbitration rule for one fixed set of links, with its cycles looked up.

:func:`~evosub.arbitration.arbitrate.arbitrate_details` finds, every step, which active
modules lie on a common inhibition cycle (a transitive closure: M whole-batch passes). But a
controller's links change only when new genes are installed, and which modules are active —
and which an exclusive latch locks — is a handful of bits per entry. So an ``Arbiter`` works
out the strongly connected components once, for every possible set of active and locked
modules of every entry, and each step looks its entries' components up in that table: a few
numpy operations instead of the closure's dozen. The outcome is the rule's, bit for bit
(``tests/arbitration/test_arbiter.py`` holds it to ``arbitrate_details``).

The table has ``2 ** (M + E)`` rows per entry (M modules, E of them with an exclusive
latch); above :data:`MAX_TABLE_BITS` it would cost more memory than it saves time, and the
arbiter computes the closure each step instead.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evosub.arbitration.arbitrate import (
    Arbitration,
    active_edges,
    decide,
    transitive_closure,
)

MAX_TABLE_BITS = 8
"""Largest ``M + E`` tabulated: 256 rows of ``M × M`` bools per entry (16 kB at M = 8)."""


class Arbiter:
    """Arbitration for fixed links ``(M, M)`` or ``(P, M, M)`` (bool, nonzero inhibits).

    Args:
        links: The inhibition links, shared or per entry.
        drives: ``(M, R)`` bool, module m drives resource r.
        threshold: Activity threshold (active when strictly above).
        exclusive: Indices of the modules an exclusive latch can lock (rule 6).
    """

    def __init__(
        self,
        links: np.ndarray,
        drives: np.ndarray,
        threshold: float,
        exclusive: Sequence[int] = (),
    ) -> None:
        lk = np.asarray(links).astype(bool)
        m = lk.shape[-1]
        self.links = lk & ~np.eye(m, dtype=bool)
        self.drives = np.asarray(drives, dtype=bool)
        self.threshold = float(threshold)
        self.exclusive = np.asarray(exclusive, dtype=np.int64)
        n_bits = m + self.exclusive.size
        self._bits = 1 << np.arange(m, dtype=np.int64)
        self._lock_bits = 1 << np.arange(m, n_bits, dtype=np.int64)
        self._table: np.ndarray | None = None
        if n_bits <= MAX_TABLE_BITS:
            self._table, self._edges, self._lock = self._components(n_bits)
        self._rows = np.zeros(0, dtype=np.int64)

    def _components(self, n_bits: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``same`` and the active edges for every key — ``(K, M, M)`` for shared links,
        ``(P, K, M, M)`` per entry — and the locked modules of every key, ``(K, M)``."""
        m = self.links.shape[-1]
        keys = np.arange(1 << n_bits, dtype=np.int64)
        active = (keys[:, None] & self._bits) != 0
        lock = np.zeros_like(active)
        lock[:, self.exclusive] = (keys[:, None] & self._lock_bits) != 0
        lock &= active
        links = self.links.reshape(-1, 1, m, m)  # (P or 1, 1, M, M) against (K, ...)
        edges = links & active[None, :, :, None] & active[None, :, None, :]
        edges &= ~lock[None, :, None, :]
        flat = edges.reshape(-1, m, m)
        reach = transitive_closure(flat)
        same = (reach & np.swapaxes(reach, 1, 2)).reshape(edges.shape)
        if self.links.ndim == 2:
            return same[0], edges[0], lock
        return same, edges, lock

    def __call__(self, levels: np.ndarray, locked: np.ndarray | None = None) -> Arbitration:
        """The rule for finite activation ``levels (P, M)`` (a controller's, already
        sanitised) and the exclusive modules' ``locked (P, E)`` flags."""
        active = levels > self.threshold
        lock = None
        key = active.astype(np.int64) @ self._bits
        held = None if locked is None or not self.exclusive.size else (
            locked & active[:, self.exclusive])
        if held is not None:
            key += held.astype(np.int64) @ self._lock_bits
        if self._table is None:
            if held is not None:
                lock = np.zeros_like(active)
                lock[:, self.exclusive] = held
            edges = active_edges(self.links, active, lock)
            reach = transitive_closure(edges)
            same = reach & np.swapaxes(reach, 1, 2)
            return decide(levels, active, edges, same, self.drives, lock)
        # the key fixes the active edges and the locked modules too: look them up as well
        if held is not None:
            lock = self._lock[key]
        if self._table.ndim == 3:
            return decide(levels, active, self._edges[key], self._table[key], self.drives, lock)
        if self._rows.size != levels.shape[0]:
            self._rows = np.arange(levels.shape[0])
        at = (self._rows, key)
        return decide(levels, active, self._edges[at], self._table[at], self.drives, lock)
