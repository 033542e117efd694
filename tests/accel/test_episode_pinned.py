"""An evaluated chunk gives, bit for bit, what it gave before the episode loop, the kinematic
world's step and the tasks were made cheaper (``fixtures/episodes.npz``, recorded with the code
of commit 8edafe2 by ``fixtures/record_episodes.py``): the raw fitness and the state the last
world batch ended in — observations, events, poses, objects, the controller's last step.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from episode_pinning import CASES, record_case

PINNED = np.load(Path(__file__).parent / "fixtures" / "episodes.npz", allow_pickle=False)


@pytest.mark.parametrize("name", sorted(CASES))
def test_an_evaluated_chunk_ends_bit_identically(name: str) -> None:
    got = record_case(name)
    want = {k[len(name) + 1:]: PINNED[k] for k in PINNED.files if k.startswith(f"{name}/")}
    assert set(got) == set(want)
    assert np.isfinite(want["fitness"]).all() and want["fitness"].any()
    for key, arr in want.items():
        assert got[key].dtype == arr.dtype and got[key].shape == arr.shape, key
        assert np.array_equal(got[key], arr), f"{name}: {key} differs"
