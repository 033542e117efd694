"""An evaluated chunk gives, bit for bit, what it gave before the episode loop, the kinematic
world's step and the tasks were made cheaper (``fixtures/episodes.npz``, recorded with the code
of commit 8edafe2 by ``fixtures/record_episodes.py``): the raw fitness and the state the last
world batch ended in — observations, events, poses, objects, the controller's last step.

Bit for bit holds on a machine whose float64 functions give the recorder's last bits
(:func:`numerics.fingerprint`; the file keeps the recorder's). On another CPU
the same code differs in the last bits (numpy's ufunc loops and libm are chosen by CPU: an
Intel Xeon with AVX-512 and an AMD EPYC without it disagreed by at most 4e-14 in positions,
1.6e-15 in fitness, in 38 of ~20,000 numbers); there the floats are compared within
``RTOL``/``ATOL`` and every discrete quantity (events, winners, flags) must still be equal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from episode_pinning import CASES, record_case
from numerics import fingerprint

PINNED = np.load(Path(__file__).parent / "fixtures" / "episodes.npz", allow_pickle=False)
RTOL, ATOL = 1e-11, 1e-12  # last bits, amplified over a chunk's few hundred steps
SAME_NUMERICS = str(PINNED["numerics"]) == fingerprint()


@pytest.mark.parametrize("name", sorted(CASES))
def test_an_evaluated_chunk_ends_bit_identically(name: str) -> None:
    got = record_case(name)
    want = {k[len(name) + 1:]: PINNED[k] for k in PINNED.files if k.startswith(f"{name}/")}
    assert set(got) == set(want)
    assert np.isfinite(want["fitness"]).all() and want["fitness"].any()
    for key, arr in want.items():
        assert got[key].dtype == arr.dtype and got[key].shape == arr.shape, key
        if SAME_NUMERICS or arr.dtype.kind != "f":
            assert np.array_equal(got[key], arr), f"{name}: {key} differs"
        else:
            assert np.allclose(got[key], arr, rtol=RTOL, atol=ATOL, equal_nan=True), (
                f"{name}: {key} differs beyond the last bits another CPU explains")


def test_the_fingerprint_tells_the_machines_last_bits() -> None:
    """Stable on one machine, and a fixed 64-hex digest (the fixture's is one too)."""
    fingerprint.cache_clear()
    first = fingerprint()
    fingerprint.cache_clear()
    assert fingerprint() == first
    assert len(str(PINNED["numerics"])) == 64
