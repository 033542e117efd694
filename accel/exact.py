"""numpy's arithmetic, one scalar at a time, for the compiled control step (numba).

The kernels (:mod:`evosub.accel.kernels`) must give the numpy ``Controller.step``'s numbers bit
for bit, so every operation whose result depends on how numpy does it is written here the way
numpy does it, once, for all of them (and for :mod:`evosub.accel.phi`):

- sums: :func:`pairwise` is the order in which numpy adds a short row (below 8 values one by
  one; from 8 on, 8 running sums over the whole blocks of 8, combined pairwise, then the rest
  one by one);
- minimum, maximum, clip and a row's maximum follow numpy's NaN rules (a NaN propagates; a
  comparison with NaN is false);
- :func:`uniform_at` is :class:`~evosub.behaviours.EntryRandom`'s counter-based SplitMix64 draw.

The probes at the end (:func:`pairwise_rows`, :func:`uniform`, :func:`light_math`) are for
``tests/accel/test_compiled.py``, which holds them to numpy's own results.

These functions are compiled into the kernels that call them; numba keys a cache entry on its
own file only, so :mod:`evosub.accel` discards its cached kernels when any file of the package
is newer than them (:func:`evosub.numba_cache.drop_stale_cache`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from evosub.behaviours.streams import _GAMMA, _M1, _M2

_UNIT = 1.0 / 9007199254740992.0


@njit(cache=True, error_model="numpy", inline="always")
def pairwise(a, n):  # type: ignore[no-untyped-def]
    """numpy's sum of ``a[:n]`` (``pairwise_sum`` of its add reduction, for n <= 128)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return 0.0 + res
    r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
    r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
    i = 8
    whole = n - (n % 8)
    while i < whole:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[i]
        i += 1
    return 0.0 + res


@njit(cache=True, error_model="numpy", inline="always")
def pairwise_at(a, p, n):  # type: ignore[no-untyped-def]
    """:func:`pairwise` of row ``p`` of a 2-D ``a`` (without making a view of it)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[p, i]
        return 0.0 + res
    r0, r1, r2, r3 = a[p, 0], a[p, 1], a[p, 2], a[p, 3]
    r4, r5, r6, r7 = a[p, 4], a[p, 5], a[p, 6], a[p, 7]
    i = 8
    whole = n - (n % 8)
    while i < whole:
        r0 += a[p, i]
        r1 += a[p, i + 1]
        r2 += a[p, i + 2]
        r3 += a[p, i + 3]
        r4 += a[p, i + 4]
        r5 += a[p, i + 5]
        r6 += a[p, i + 6]
        r7 += a[p, i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[p, i]
        i += 1
    return 0.0 + res


@njit(cache=True, error_model="numpy", inline="always")
def maximum(a, b):  # type: ignore[no-untyped-def]
    """``np.maximum`` of two floats (NaN propagates)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a >= b else b


@njit(cache=True, error_model="numpy", inline="always")
def minimum(a, b):  # type: ignore[no-untyped-def]
    """``np.minimum`` of two floats (NaN propagates)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a <= b else b


@njit(cache=True, error_model="numpy", inline="always")
def clip(a, low, high):  # type: ignore[no-untyped-def]
    return minimum(maximum(a, low), high)


@njit(cache=True, error_model="numpy", inline="always")
def row_max(x, p, cols):  # type: ignore[no-untyped-def]
    """``max`` of ``x[p, cols]`` with numpy's NaN rule."""
    m = x[p, cols[0]]
    for k in range(1, cols.shape[0]):
        v = x[p, cols[k]]
        if m != m:
            return m
        if v != v or v > m:
            m = v
    return m


@njit(cache=True, error_model="numpy", inline="always")
def mix(z):  # type: ignore[no-untyped-def]
    """SplitMix64's finaliser (:func:`evosub.behaviours.streams._mix`)."""
    z = z ^ (z >> np.uint64(30))
    z = z * _M1
    z = z ^ (z >> np.uint64(27))
    z = z * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True, error_model="numpy")
def uniform(keys, counter):  # type: ignore[no-untyped-def]
    """``EntryRandom.uniform(1)[:, 0]`` for these keys and (already advanced) counters."""
    out = np.empty(keys.shape[0])
    for i in range(keys.shape[0]):
        out[i] = uniform_at(keys[i], counter[i])
    return out


@njit(cache=True, error_model="numpy", inline="always")
def uniform_at(key, count):  # type: ignore[no-untyped-def]
    base = mix(key ^ mix(count * _GAMMA))
    return np.float64(mix(base + _GAMMA) >> np.uint64(11)) * _UNIT


@njit(cache=True, error_model="numpy")
def pairwise_rows(x):  # type: ignore[no-untyped-def]
    """``x.sum(axis=1)`` by :func:`pairwise` (for the tests)."""
    out = np.empty(x.shape[0])
    for p in range(x.shape[0]):
        out[p] = pairwise(x[p], x.shape[1])
    return out



@njit(cache=True, error_model="numpy")
def light_math(bearing, vx, vy):  # type: ignore[no-untyped-def]
    """``np.cos(bearing)`` and ``np.hypot(vx, vy)`` as :func:`decide` computes them (for
    the test that holds them to numpy's)."""
    cos = np.empty(bearing.shape[0])
    hypot = np.empty(bearing.shape[0])
    for i in range(bearing.shape[0]):
        cos[i] = np.cos(bearing[i])
        hypot[i] = np.hypot(vx[i], vy[i])
    return cos, hypot
