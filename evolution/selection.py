"""Parent selection schemes.

Each scheme is a plain function ``scheme(fitness, n, rng, **params) -> indices`` returning ``n``
indices into ``fitness`` (with repetition). Fitness is maximised and must be finite: the GA
removes non-finite individuals before selection, so a failed evaluation can never become a parent
(docs/architecture.md, "Files and reliability").

The order of the returned indices carries no meaning; the GA shuffles parents before pairing them
for crossover, so deterministic schemes such as truncation need not randomise.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from evosub.registry import Registry

from .lookup import lookup, number_params

Selection = Callable[[np.ndarray, int, np.random.Generator], np.ndarray]


def _check(fitness: np.ndarray, n: int) -> np.ndarray:
    f = np.asarray(fitness, dtype=np.float64)
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"fitness must be a non-empty 1-D array, got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise ValueError("selection needs finite fitness; non-finite values must be removed first")
    if int(n) < 0:
        raise ValueError(f"number of selections must be >= 0, got {n}")
    return f


def _ranks(f: np.ndarray) -> np.ndarray:
    """Ascending 0-based ranks, ties sharing the mean rank so equal fitness is treated equally."""
    order = np.argsort(f, kind="stable")
    ranks = np.empty(f.size, dtype=np.float64)
    ranks[order] = np.arange(f.size, dtype=np.float64)
    uniq, inverse = np.unique(f, return_inverse=True)
    if uniq.size != f.size:
        sums = np.bincount(inverse, weights=ranks)
        counts = np.bincount(inverse)
        ranks = (sums / counts)[inverse]
    return ranks


def roulette(
    fitness: np.ndarray, n: int, rng: np.random.Generator, *, normalise: bool = True
) -> np.ndarray:
    """Fitness-proportional (roulette-wheel) selection, the generality paper eq. 3.

    Args:
        normalise: Shift fitness so the minimum is 0 before taking proportions. Why: raw
            proportions are undefined for negative fitness and nearly uniform when all fitness is
            large; the shift makes the wheel depend only on differences. With ``False`` (seed
            002's plain ``P_n = f_n / sum f``) negative fitness is an error.

    When every weight is zero (e.g. all fitness equal under normalisation) selection is uniform.
    """
    f = _check(fitness, n)
    if normalise:
        w = f - f.min()
    else:
        if np.any(f < 0):
            raise ValueError("unnormalised roulette needs non-negative fitness")
        w = f
    total = w.sum()
    if not total > 0 or not np.isfinite(total):
        return rng.integers(0, f.size, size=int(n))
    return rng.choice(f.size, size=int(n), replace=True, p=w / total)


def proportional(fitness: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """The generality paper's plain roulette wheel, ``P_n = f_n / sum f`` (non-negative fitness
    only)."""
    return roulette(fitness, n, rng, normalise=False)


def rank(
    fitness: np.ndarray, n: int, rng: np.random.Generator, *, pressure: float = 1.5
) -> np.ndarray:
    """Linear ranking (Baker): the probability of a rank grows linearly from worst to best.

    Why: unlike the roulette wheel it is insensitive to the scale of fitness, so one outlier
    cannot take over the population early.

    Args:
        pressure: Expected copies of the best individual, in [1, 2]; 1 is uniform, 2 gives the
            worst individual zero probability. Tied fitness shares its mean rank.
    """
    f = _check(fitness, n)
    s = float(pressure)
    if not 1.0 <= s <= 2.0:
        raise ValueError(f"rank selection pressure must be in [1, 2], got {pressure} "
                         "(expected a number from 1 to 2)")
    size = f.size
    if size == 1:
        return np.zeros(int(n), dtype=np.int64)
    r = _ranks(f)
    p = (2.0 - s) / size + 2.0 * r * (s - 1.0) / (size * (size - 1))
    return rng.choice(size, size=int(n), replace=True, p=p / p.sum())


def truncation(
    fitness: np.ndarray,
    n: int,
    rng: np.random.Generator,
    *,
    k: int = 20,
    copies: int = 5,
) -> np.ndarray:
    """The best ``k`` each make ``copies`` copies (the CTRNN paper §3: best 20 make 5 copies each).

    Deterministic; ties are broken by position (earlier first). When ``n != k * copies`` the
    copy counts are adjusted one at a time, best first: with ``n = k * copies - e`` (the GA asks
    for fewer because ``e`` elites take their places) each of the ``e`` best loses one copy, which
    is exactly the CTRNN paper's "one copy of the best individual remained unchanged". ``k`` is
    capped at
    the number of candidates.

    ``rng`` is unused; it is accepted so every scheme has the same signature.
    """
    del rng
    f = _check(fitness, n)
    n = int(n)
    if int(k) < 1 or int(copies) < 1:
        raise ValueError(f"truncation needs k >= 1 and copies >= 1, got k={k}, copies={copies} "
                         "(expected integers >= 1)")
    k = min(int(k), f.size)
    best = np.argsort(-f, kind="stable")[:k]
    # Spread the surplus or deficit round-robin from the best down: whole rounds change every
    # count by one, the remainder goes to (or comes from) the best few.
    diff = n - k * int(copies)
    rounds, rest = divmod(abs(diff), k)
    step = 1 if diff > 0 else -1
    counts = int(copies) + step * (rounds + (np.arange(k) < rest))
    return np.repeat(best, counts)


def tournament(
    fitness: np.ndarray, n: int, rng: np.random.Generator, *, size: int = 2
) -> np.ndarray:
    """Tournament selection: each pick is the best of ``size`` contestants drawn with replacement.

    Ties go to the contestant drawn first, so the scheme stays deterministic given the RNG.
    """
    f = _check(fitness, n)
    if int(size) < 1:
        raise ValueError(f"tournament size must be >= 1, got {size} (expected an integer >= 1)")
    contestants = rng.integers(0, f.size, size=(int(n), int(size)))
    winner = np.argmax(f[contestants], axis=1)
    return contestants[np.arange(int(n)), winner]


#: Selection schemes by name (read-only; a user scheme is passed as a callable or named
#: ``"package.module:function"``).
SELECTIONS: Registry[Callable[..., np.ndarray]] = Registry("selection scheme", {
    "roulette": roulette,
    "proportional": proportional,
    "rank": rank,
    "truncation": truncation,
    "tournament": tournament,
})


SIZE_PARAMS = ("size", "k")
"""Parameters that count individuals (a tournament's size, truncation's ``k``): at most the
population, or the scheme silently does something else than the file says."""


def make_selection(
    name: str, params: Mapping[str, Any] | None = None, population: int | None = None
) -> Selection:
    """Bind a named scheme to its parameters, rejecting unknown names and parameters early.

    Why early: a typo in an experiment file should fail when the run starts, not at the first
    ``tell`` after an hour of evaluations. With ``population``, the scheme is also run once on
    a population of that size, so every check it makes of its parameters happens now.
    """
    func = lookup(SELECTIONS, name)
    params = dict(params or {})
    sig = inspect.signature(func)
    allowed = [p for p in sig.parameters.values() if p.kind is inspect.Parameter.KEYWORD_ONLY]
    unknown = set(params) - {p.name for p in allowed}
    if unknown:
        raise ValueError(
            f"selection {name!r}: unknown parameter(s) {sorted(unknown)}; "
            f"expected: {[p.name for p in allowed]}"
        )
    number_params(func, params, f"selection {name!r}")
    select = functools.partial(func, **params)
    if population is not None:
        for key in SIZE_PARAMS:
            value = params.get(key)
            if isinstance(value, int | float) and not 1 <= value <= population:
                raise ValueError(f"selection {name!r}: {key} is {value} (expected an integer "
                                 f"from 1 to the population, {population})")
        try:
            select(np.linspace(0.0, 1.0, population), population, np.random.default_rng(0))
        except (TypeError, ValueError, OverflowError) as exc:
            raise ValueError(f"selection {name!r}: {exc}") from None
    return select
