"""numpy's PCG64 inside compiled code: per-entry noise streams without a Python loop.

The pybullet engine adds sensor noise with ``rng.uniform(-a, a, size)`` from each
batch entry's own ``numpy.random.Generator`` — one Python call per entry per step,
which at batch 1,024 would cost more than the whole kinematic step. This module
runs the very same generator (numpy's ``PCG64``: a 128-bit LCG with the XSL-RR
output, doubles from the top 53 bits) inside the kernel, on the state copied out
of each entry's generator after its reset. The draws are therefore bit-identical
to the ones the pybullet engine makes from the same seed, and each entry's
stream stays its own: batch invariance holds by construction.

A state is four ``uint64``: state high, state low, increment high, increment low.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_MASK64 = (1 << 64) - 1
_MULT_HI = np.uint64(2549297995355413924)
_MULT_LO = np.uint64(4865540595714422341)
_M32 = np.uint64(0xFFFFFFFF)
_S32 = np.uint64(32)
_S11 = np.uint64(11)
_S58 = np.uint64(58)
_ONE = np.uint64(1)
_ZERO = np.uint64(0)
_S64 = np.uint64(64)
_DOUBLE_UNIT = 1.0 / 9007199254740992.0  # 2**-53, as numpy's next_double


def state_of(rng: np.random.Generator) -> np.ndarray:
    """The generator's PCG64 state as four ``uint64`` (raises for other bit generators)."""
    st = rng.bit_generator.state
    if st["bit_generator"] != "PCG64":
        raise TypeError(f"the kinematic engine needs PCG64 generators, got {st['bit_generator']}")
    s, inc = int(st["state"]["state"]), int(st["state"]["inc"])
    return np.array([s >> 64, s & _MASK64, inc >> 64, inc & _MASK64], dtype=np.uint64)


def store_state(rng: np.random.Generator, words: np.ndarray) -> None:
    """Write four ``uint64`` back into ``rng`` (so it continues where the kernel stopped)."""
    st = dict(rng.bit_generator.state)
    hi, lo, ihi, ilo = (int(w) for w in words)
    st["state"] = {"state": (hi << 64) | lo, "inc": (ihi << 64) | ilo}
    rng.bit_generator.state = st


@njit(cache=True, error_model="numpy", inline="always")
def _mulhi(a: np.uint64, b: np.uint64) -> np.uint64:
    """The high 64 bits of the 128-bit product ``a * b``."""
    a_lo, a_hi = a & _M32, a >> _S32
    b_lo, b_hi = b & _M32, b >> _S32
    t = a_hi * b_lo + ((a_lo * b_lo) >> _S32)
    w1 = (t & _M32) + a_lo * b_hi
    return a_hi * b_hi + (t >> _S32) + (w1 >> _S32)


@njit(cache=True, error_model="numpy", inline="always")
def lcg_step(hi: np.uint64, lo: np.uint64, inc_hi: np.uint64,
             inc_lo: np.uint64) -> tuple[np.uint64, np.uint64]:
    """One step of PCG64's 128-bit LCG, ``state * MULT + inc``: the new (high, low) words."""
    new_lo = lo * _MULT_LO
    new_hi = _mulhi(lo, _MULT_LO) + lo * _MULT_HI + hi * _MULT_LO
    out_lo = new_lo + inc_lo
    carry = _ONE if out_lo < new_lo else _ZERO
    return new_hi + inc_hi + carry, out_lo


@njit(cache=True, error_model="numpy")
def next_double(st: np.ndarray) -> float:
    """Advance ``st`` (4 ``uint64``) and return numpy's ``random()`` double in [0, 1)."""
    new_hi, new_lo = lcg_step(st[0], st[1], st[2], st[3])
    st[0], st[1] = new_hi, new_lo
    x = new_hi ^ new_lo
    rot = new_hi >> _S58
    out = (x >> rot) | (x << ((_S64 - rot) & np.uint64(63))) if rot != _ZERO else x
    return float(out >> _S11) * _DOUBLE_UNIT


@njit(cache=True, error_model="numpy")
def noisy(value: float, amplitude: float, st: np.ndarray) -> float:
    """``clip(value + uniform(-a, a), 0, 1)`` exactly as ``robots.sensors.add_noise``."""
    v = value + (-amplitude + (amplitude - -amplitude) * next_double(st))
    return min(max(v, 0.0), 1.0)
