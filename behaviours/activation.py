"""The activation network: does a module want control this step?

The evolution-and-learning chapter fig. 1.15: a small network over the module's inputs (and its own
previous
activation) giving a level in [0, 1]; the module is active above 0.5. Its weights are genes,
one flat vector per batch entry, so a whole population steps as one numpy computation.
"""

from __future__ import annotations

import numpy as np

ACTIVE_THRESHOLD = 0.5
"""A module is active when its activation is strictly above this."""


def sigmoid(x: np.ndarray) -> np.ndarray:
    """Logistic function via tanh: no overflow warnings for large ``|x|``."""
    return 0.5 * (1.0 + np.tanh(0.5 * x))


def logit(p: np.ndarray, eps: float = 1e-12) -> np.ndarray:
    """Inverse of :func:`sigmoid`, clipped so 0 and 1 map to finite values."""
    q = np.clip(p, eps, 1.0 - eps)
    return np.log(q) - np.log1p(-q)


def as_batch_params(params: np.ndarray, n: int, what: str) -> np.ndarray:
    """Validate a parameter block as ``(B, n)`` with ``B`` = 1 (shared) or the batch size.

    Shared ``(n,)`` parameters are accepted because hand-set or embedded controllers use
    one parameter vector for the whole batch.

    Raises:
        ValueError: naming ``what`` when the last axis is not ``n``.
    """
    arr = np.asarray(params, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n:
        raise ValueError(
            f"{what}: expected parameters of shape (P, {n}) or ({n},), got {arr.shape}"
        )
    return arr


class ActivationNetwork:
    """A single-layer perceptron: ``sigmoid(w·x + w_self·a_prev + b)``.

    Parameter layout per batch entry: the input weights in input order, then the weight
    on the previous activation (if ``recurrent``), then the bias. All-zero parameters give
    0.5, i.e. *inactive* — an unset network never grabs a resource.

    The weighted sum is an elementwise product summed over the last axis rather than a
    BLAS matmul: the result for one entry is then bit-identical whatever the batch size.
    """

    def __init__(self, n_inputs: int, recurrent: bool = True) -> None:
        self.n_inputs = int(n_inputs)
        self.recurrent = bool(recurrent)
        self.n_params = self.n_inputs + int(self.recurrent) + 1
        self.params = np.zeros((1, self.n_params))
        self._parts: tuple[np.ndarray, ...] = ()
        self._parts_of: np.ndarray | None = None

    def set_params(self, params: np.ndarray) -> None:
        """Set ``(P, n_params)`` or shared ``(n_params,)`` weights."""
        self.params = as_batch_params(params, self.n_params, "activation network")

    def net(self, x: np.ndarray, prev: np.ndarray) -> np.ndarray:
        """Pre-sigmoid net input ``(P,)`` for features ``x (P, n_inputs)``."""
        w_in, w_self, bias = self._split()
        s = (x * w_in).sum(axis=1) if self.n_inputs else np.zeros(x.shape[0])
        if self.recurrent:
            s = s + w_self * prev
        return s + bias

    def _split(self) -> tuple[np.ndarray, ...]:
        """Contiguous copies of the input weights, the self weight and the bias, made once
        per parameter array rather than sliced (strided) every step: the same numbers, and
        a product with a contiguous block is cheaper at a population's batch size."""
        if self._parts_of is not self.params:
            w, n = self.params, self.n_inputs
            self._parts = (np.ascontiguousarray(w[:, :n]), w[:, n].copy(), w[:, -1].copy())
            self._parts_of = w
        return self._parts

    def __call__(self, x: np.ndarray, prev: np.ndarray) -> np.ndarray:
        """Activation level ``(P,)`` in [0, 1]."""
        return sigmoid(self.net(x, prev))
