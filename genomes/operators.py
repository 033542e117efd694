"""Variation operators over population arrays.

Every operator is a pure function: it takes population arrays, the layout (for its mask, bit mask
and bounds), a ``numpy.random.Generator`` and its rates, and returns new arrays. None of them ever
changes a frozen gene — the mask is applied inside each operator, not left to the caller — because
incremental evolution (the evolution-and-learning chapter §1.5) depends on old segments staying
exactly as evolved.

Crossover cut points are drawn over the *mutable* positions only. Drawing them over the whole
genome would, with a long frozen prefix, put most cuts where nothing can be exchanged and silently
weaken crossover as stages accumulate.

An optional ``mask`` argument narrows an operator further (e.g. to one segment); it can never
widen it past the layout's mask.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from evosub.registry import Registry

from .layout import GenomeLayout


def _check_rate(name: str, value: float) -> float:
    value = float(value)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be in [0, 1], got {value} (expected a probability)")
    return value


def _columns(layout: GenomeLayout, mask: np.ndarray | None, kind: str = "any") -> np.ndarray:
    allowed = layout.mask.copy()
    if mask is not None:
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (layout.size,):
            raise ValueError(f"mask must have shape ({layout.size},), got {mask.shape}")
        allowed &= mask
    if kind == "bits":
        allowed &= layout.bit_mask
    elif kind == "reals":
        allowed &= ~layout.bit_mask
    return np.flatnonzero(allowed)


def _population(genes: np.ndarray, layout: GenomeLayout, name: str = "genes") -> np.ndarray:
    arr = np.array(genes, dtype=np.float64, copy=True)
    if arr.ndim != 2 or arr.shape[1] != layout.size:
        raise ValueError(f"{name} must have shape (N, {layout.size}), got {np.shape(genes)}")
    return arr


# --------------------------------------------------------------------------------- crossover


def _apply_swap(
    a: np.ndarray, b: np.ndarray, cols: np.ndarray, swap: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    ca, cb = a[:, cols], b[:, cols]
    a[:, cols] = np.where(swap, cb, ca)
    b[:, cols] = np.where(swap, ca, cb)
    return a, b


def _pairs(
    a: np.ndarray, b: np.ndarray, layout: GenomeLayout, prob: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = _population(a, layout, "parents_a")
    b = _population(b, layout, "parents_b")
    if a.shape != b.shape:
        raise ValueError(f"parent arrays differ in shape: {a.shape} vs {b.shape}")
    prob = _check_rate("crossover probability", prob)
    cross = np.asarray(rng.random(a.shape[0]) < prob, dtype=bool)
    return a, b, cross


def single_point(
    parents_a: np.ndarray,
    parents_b: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    prob: float = 1.0,
    mask: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Single-point crossover of row-wise pairs (the ESP robots paper, the CTRNN paper).

    Each pair crosses with probability ``prob``: the mutable genes after a random cut are swapped.
    With fewer than two mutable genes there is no cut to make and the children are copies.

    Returns:
        Two child arrays of the parents' shape.
    """
    a, b, cross = _pairs(parents_a, parents_b, layout, prob, rng)
    cols = _columns(layout, mask)
    m = cols.size
    if m < 2:
        return a, b
    cut = np.asarray(rng.integers(1, m, size=a.shape[0]))
    swap = (np.arange(m)[None, :] >= cut[:, None]) & cross[:, None]
    return _apply_swap(a, b, cols, swap)


def multipoint(
    parents_a: np.ndarray,
    parents_b: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    k: int = 2,
    prob: float = 1.0,
    mask: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """k-point crossover: the mutable genes alternate parent at ``k`` distinct random cuts.

    ``k`` is capped at (mutable genes - 1), since a layout's mutable part shrinks as stages freeze
    old segments and a fixed experiment setting should not start failing.
    """
    if int(k) < 1:
        raise ValueError(f"multipoint crossover needs k >= 1, got {k} (expected an integer >= 1)")
    a, b, cross = _pairs(parents_a, parents_b, layout, prob, rng)
    cols = _columns(layout, mask)
    m = cols.size
    if m < 2:
        return a, b
    k = min(int(k), m - 1)
    n = a.shape[0]
    # k distinct cut positions in 1..m-1 per pair: the first k of a random permutation.
    cuts = np.argsort(rng.random((n, m - 1)), axis=1)[:, :k] + 1
    marks = np.zeros((n, m), dtype=np.int64)
    np.put_along_axis(marks, cuts, 1, axis=1)
    swap = (np.cumsum(marks, axis=1) % 2 == 1) & cross[:, None]
    return _apply_swap(a, b, cols, swap)


def uniform(
    parents_a: np.ndarray,
    parents_b: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    prob: float = 1.0,
    swap_prob: float = 0.5,
    mask: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Uniform crossover (the generality paper §2.4.2): each mutable gene comes from either parent
    at random.

    ``swap_prob`` is the chance a gene is exchanged; 0.5 is the generality paper's fair coin.
    """
    swap_prob = _check_rate("swap_prob", swap_prob)
    a, b, cross = _pairs(parents_a, parents_b, layout, prob, rng)
    cols = _columns(layout, mask)
    if cols.size == 0:
        return a, b
    swap = (rng.random((a.shape[0], cols.size)) < swap_prob) & cross[:, None]
    return _apply_swap(a, b, cols, swap)


# --------------------------------------------------------------------------------- mutation


def bit_flip(
    genes: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    rate: float,
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """Flip each mutable bit gene independently with probability ``rate`` (the CTRNN paper:
    0.02)."""
    rate = _check_rate("bit_flip rate", rate)
    out = _population(genes, layout)
    cols = _columns(layout, mask, "bits")
    if cols.size:
        flip = rng.random((out.shape[0], cols.size)) < rate
        block = out[:, cols]
        out[:, cols] = np.where(flip, 1.0 - block, block)
    return out


def uniform_replacement(
    genes: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    rate: float,
    per: str = "gene",
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """Replace genes by fresh uniform draws: a bit by a random bit, a real by ``U(low, high)``.

    Args:
        rate: With ``per="gene"``, the probability each mutable gene is replaced. With
            ``per="individual"``, the probability an individual has exactly one of its mutable
            genes (chosen uniformly) replaced — the generality paper §2.4.3's "10 % of the new
            individuals …
            a gene is randomly selected and replaced by a random value".
        per: ``"gene"`` or ``"individual"``.
    """
    rate = _check_rate("uniform_replacement rate", rate)
    if per not in ("gene", "individual"):
        raise ValueError(f"uniform_replacement per: got {per!r} (expected 'gene' or "
                         "'individual')")
    out = _population(genes, layout)
    cols = _columns(layout, mask)
    n, m = out.shape[0], cols.size
    if m == 0:
        return out
    low, high, is_bit = layout.gene_low[cols], layout.gene_high[cols], layout.bit_mask[cols]
    if per == "gene":
        hit = rng.random((n, m)) < rate
        u = rng.random((n, m))
        fresh = np.where(is_bit, (u < 0.5).astype(np.float64), low + u * (high - low))
        out[:, cols] = np.where(hit, fresh, out[:, cols])
        return out
    chosen = np.asarray(rng.random(n) < rate, dtype=bool)
    which = np.asarray(rng.integers(0, m, size=n))
    u1 = np.asarray(rng.random(n))
    one = np.where(
        is_bit[which], (u1 < 0.5).astype(np.float64), low[which] + u1 * (high[which] - low[which])
    )
    rows = np.flatnonzero(chosen)
    out[rows, cols[which[rows]]] = one[rows]
    return out


def gaussian(
    genes: np.ndarray,
    layout: GenomeLayout,
    rng: np.random.Generator,
    *,
    rate: float,
    sigma: float = 0.1,
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """Add Gaussian noise to mutable real genes, each with probability ``rate``.

    ``sigma`` is a fraction of each gene's range, so one setting suits segments of any scale; the
    result is clipped to the bounds so genomes stay valid.
    """
    rate = _check_rate("gaussian rate", rate)
    sigma = float(sigma)
    if not sigma >= 0.0 or not np.isfinite(sigma):
        raise ValueError(f"gaussian sigma must be a finite number >= 0, got {sigma} (expected a "
                         "fraction of each gene's range, such as 0.1)")
    out = _population(genes, layout)
    cols = _columns(layout, mask, "reals")
    if cols.size:
        n = out.shape[0]
        hit = rng.random((n, cols.size)) < rate
        low, high = layout.gene_low[cols], layout.gene_high[cols]
        noise = rng.standard_normal((n, cols.size)) * (sigma * (high - low))
        out[:, cols] = np.clip(out[:, cols] + np.where(hit, noise, 0.0), low, high)
    return out


Crossover = Callable[..., tuple[np.ndarray, np.ndarray]]
Mutation = Callable[..., np.ndarray]

#: Crossover operators by name, for specs and the GA (read-only; a user operator is named
#: ``"package.module:function"`` and has the stock signature).
CROSSOVERS: Registry[Crossover] = Registry("crossover", {
    "single_point": single_point,
    "multipoint": multipoint,
    "uniform": uniform,
})

#: Mutation operators by name (read-only; user operators by ``"package.module:function"``).
MUTATIONS: Registry[Mutation] = Registry("mutation", {
    "bit_flip": bit_flip,
    "uniform_replacement": uniform_replacement,
    "gaussian": gaussian,
})
