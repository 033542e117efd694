"""numpy's ``SeedSequence`` pools and ``PCG64`` streams on arrays: a whole batch per call.

A ``SeedSequence``'s pool is a hash of its ``uint32`` entropy words (``mix_entropy``); a
``PCG64``'s state comes from ``generate_state(4, uint64)`` of the pool (``set_seed``: two 128-bit
LCG steps); each raw output is one LCG step and the XSL-RR output function. All of it is 32- and
64-bit integer arithmetic whose hash constants do not depend on the data, so it runs on
``(N,)`` columns for ``N`` entries at once — numpy's algorithms (``numpy/random/bit_generator
.pyx``, ``_pcg64.pyx``, ``pcg64.h``) written out with the same constants, and bit-identical to
them (``tests/worlds/test_seed_batch.py`` compares them for random seeds, spawn keys, entropies
of more than 32 bits and an entropy of 0). numpy alone: a spec or a controller that imports the
episode runner does not pay for numba. Unsigned array arithmetic wraps silently, as the C does.
"""

from __future__ import annotations

import numpy as np

_M32 = np.uint64(0xFFFFFFFF)
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875  # mix_entropy's hashmix
_MIX_L, _MIX_R = np.uint64(0xCA01F9DD), np.uint64(0x4973F715)  # its mix
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED  # generate_state's
_MULT_HI = np.uint64(2549297995355413924)  # PCG64's 128-bit multiplier
_MULT_LO = np.uint64(4865540595714422341)
_S16, _S32, _S58, _S63 = np.uint64(16), np.uint64(32), np.uint64(58), np.uint64(63)
_ONE = np.uint64(1)


def _hash_constants(init: int, mult: int, n: int) -> list[np.uint64]:
    """The ``n`` successive multipliers ``hashmix`` uses after ``init`` (the same for every
    entry: they never see the data)."""
    out, h = [], init
    for _ in range(n):
        h = (h * mult) & 0xFFFFFFFF
        out.append(np.uint64(h))
    return out


def _hashmix(value: np.ndarray, before: np.uint64, after: np.uint64) -> np.ndarray:
    v = ((value ^ before) * after) & _M32
    return v ^ (v >> _S16)


def _mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    r = np.bitwise_and(np.subtract(x * _MIX_L, y * _MIX_R), _M32)
    return r ^ (r >> _S16)


def pools(entropy: np.ndarray, size: int) -> np.ndarray:
    """``(N, size)`` ``uint32``: the pool ``SeedSequence`` makes from each row of ``entropy``
    (``(N, W)`` ``uint32``: a seed's assembled entropy — run words, zero-padded to the pool size
    when there is a spawn key, then the key's words)."""
    n, width = entropy.shape
    words = [entropy[:, i].astype(np.uint64) for i in range(width)]
    steps = size + size * (size - 1) + size * max(width - size, 0)
    hs = [np.uint64(_INIT_A), *_hash_constants(_INIT_A, _MULT_A, steps)]
    k = 0
    zero = np.zeros(n, dtype=np.uint64)
    mixer = []
    for i in range(size):  # the entropy up to the pool size, then the hash run out
        mixer.append(_hashmix(words[i] if i < width else zero, hs[k], hs[k + 1]))
        k += 1
    for src in range(size):  # every word into every other
        for dst in range(size):
            if src != dst:
                mixer[dst] = _mix(mixer[dst], _hashmix(mixer[src], hs[k], hs[k + 1]))
                k += 1
    for src in range(size, width):  # the rest of the entropy into every word
        for dst in range(size):
            mixer[dst] = _mix(mixer[dst], _hashmix(words[src], hs[k], hs[k + 1]))
            k += 1
    return np.stack(mixer, axis=1).astype(np.uint32)


def _mulhi(a: np.ndarray, b: np.uint64) -> np.ndarray:
    """The high 64 bits of the 128-bit products ``a * b``."""
    a_lo, a_hi = a & _M32, a >> _S32
    b_lo, b_hi = b & _M32, b >> _S32
    t = a_hi * b_lo + ((a_lo * b_lo) >> _S32)
    w1 = (t & _M32) + a_lo * b_hi
    return a_hi * b_hi + (t >> _S32) + (w1 >> _S32)


def _lcg(hi: np.ndarray, lo: np.ndarray, inc_hi: np.ndarray,
         inc_lo: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One step of PCG64's 128-bit LCG, ``state * MULT + inc``."""
    new_lo = lo * _MULT_LO
    new_hi = _mulhi(lo, _MULT_LO) + lo * _MULT_HI + hi * _MULT_LO
    out_lo = new_lo + inc_lo
    return new_hi + inc_hi + (out_lo < new_lo).astype(np.uint64), out_lo


def pcg64_states(pool: np.ndarray) -> np.ndarray:
    """``(N, 4)`` ``uint64``: ``PCG64(SeedSequence with that pool)``'s state for each row of
    ``pool`` (state high, state low, increment high, increment low)."""
    size = pool.shape[1]
    hs = [np.uint64(_INIT_B), *_hash_constants(_INIT_B, _MULT_B, 8)]
    w = [_hashmix(pool[:, i % size].astype(np.uint64), hs[i], hs[i + 1]) for i in range(8)]
    s_hi, s_lo = w[0] | (w[1] << _S32), w[2] | (w[3] << _S32)
    i_hi, i_lo = w[4] | (w[5] << _S32), w[6] | (w[7] << _S32)
    inc_hi = (i_hi << _ONE) | (i_lo >> _S63)  # pcg64_srandom_r: inc = 2 * initseq + 1
    inc_lo = (i_lo << _ONE) | _ONE
    zero = np.zeros(len(pool), dtype=np.uint64)
    hi, lo = _lcg(zero, zero, inc_hi, inc_lo)
    lo2 = lo + s_lo
    hi = hi + s_hi + (lo2 < lo).astype(np.uint64)
    hi, lo = _lcg(hi, lo2, inc_hi, inc_lo)
    return np.stack([hi, lo, inc_hi, inc_lo], axis=1)


def next_raw(states: np.ndarray) -> np.ndarray:
    """Advance every row of ``states`` (``(K, 4)``, in place) and return each one's next raw
    64-bit output (what ``Generator.integers(0, 2**64, dtype=uint64)`` draws)."""
    hi, lo = _lcg(states[:, 0], states[:, 1], states[:, 2], states[:, 3])
    states[:, 0], states[:, 1] = hi, lo
    x = hi ^ lo
    rot = hi >> _S58
    return (x >> rot) | (x << ((np.uint64(64) - rot) & _S63))
