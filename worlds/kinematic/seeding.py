"""A batch's PCG64 states straight from its seeds' pools, in one compiled call.

A reset gives each restarted entry the state of ``numpy.random.PCG64(seed)`` (the generator
``default_rng(seed)`` wraps: :mod:`evosub.worlds.kinematic.rng`). Made one by one, that costs a
bit generator, numpy's ``generate_state`` and the state's dictionary per entry — for a
generation's batch as much as a hundred control steps of its episode loop. The state is a
function of the seed's ``SeedSequence`` pool alone: ``generate_state(4, uint64)`` hashes the
pool's ``uint32`` words (cycling through them) into four 64-bit words, and PCG64's ``set_seed``
starts its 128-bit LCG from the first two (the state) and the last two (the increment). This is
numpy's code written out on integers, so the states are bit-identical
(``tests/worlds/test_kinematic_seeding.py`` holds them to numpy's for random seeds).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

from evosub.worlds.kinematic.rng import _M32, _ONE, _S32, _ZERO, lcg_step

_INIT_B = np.uint64(0x8B51F9DD)  # numpy's SeedSequence.generate_state constants
_MULT_B = np.uint64(0x58F38DED)
_S16 = np.uint64(16)
_S63 = np.uint64(63)


@njit(cache=True, error_model="numpy")
def states_from_pools(pools: np.ndarray, out: np.ndarray) -> None:
    """``out[p]`` = the four ``uint64`` of ``PCG64(SeedSequence with pool pools[p]).state``
    (state high, state low, increment high, increment low)."""
    size = pools.shape[1]
    words = np.empty(8, np.uint64)
    for p in range(pools.shape[0]):
        h = _INIT_B
        for i in range(8):  # generate_state(4, uint64): 8 uint32 words
            d = np.uint64(pools[p, i % size]) ^ h
            h = (h * _MULT_B) & _M32
            d = (d * h) & _M32
            d ^= d >> _S16
            words[i] = d
        s_hi, s_lo = words[0] | (words[1] << _S32), words[2] | (words[3] << _S32)
        i_hi, i_lo = words[4] | (words[5] << _S32), words[6] | (words[7] << _S32)
        inc_hi = (i_hi << _ONE) | (i_lo >> _S63)  # pcg64_srandom_r: inc = 2 * initseq + 1
        inc_lo = (i_lo << _ONE) | _ONE
        hi, lo = lcg_step(_ZERO, _ZERO, inc_hi, inc_lo)
        lo2 = lo + s_lo
        hi = hi + s_hi + (_ONE if lo2 < lo else _ZERO)
        hi, lo = lcg_step(hi, lo2, inc_hi, inc_lo)
        out[p, 0], out[p, 1], out[p, 2], out[p, 3] = hi, lo, inc_hi, inc_lo


def seed_states(seeds: Sequence[int | np.random.SeedSequence]) -> np.ndarray | None:
    """``(len(seeds), 4)`` ``uint64``: each seed's ``PCG64(seed)`` state, or ``None`` when a
    seed is neither an int nor a ``SeedSequence`` or their pools differ in size (the caller
    then makes the bit generators one by one)."""
    pools = []
    for s in seeds:
        if isinstance(s, int | np.integer) and not isinstance(s, bool):
            s = np.random.SeedSequence(int(s))
        elif not isinstance(s, np.random.SeedSequence):
            return None
        pools.append(s.pool)
    if not pools or len({len(p) for p in pools}) != 1:
        return None
    out = np.empty((len(pools), 4), dtype=np.uint64)
    states_from_pools(np.array(pools, dtype=np.uint32), out)
    return out
