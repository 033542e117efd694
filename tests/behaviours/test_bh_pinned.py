"""The stock modules act exactly as before they became presets (fixtures/modules.npz).

The fixture was recorded by ``tests/arbitration/fixtures/record.py`` with the code of
commit a888b80 (stock modules as forwarding classes); see :mod:`bh_pinning`. On a CPU kind
whose last bits differ, the copy recorded for it is read (:mod:`numerics`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from bh_pinning import CASES, record_module
from numerics import recording_for_here, unknown_machine

RECORDING = Path(__file__).parent / "fixtures" / "modules.npz"
PINNED = np.load(recording_for_here(RECORDING), allow_pickle=False)


@pytest.mark.parametrize(
    ("name", "case"), [(n, i) for n, cases in CASES.items() for i in range(len(cases))]
)
def test_stock_module_actions_are_bit_identical_to_the_recording(name: str, case: int):
    got = record_module(name, case)
    prefix = f"{name}/{case}/"
    want = {k[len(prefix):]: PINNED[k] for k in PINNED.files if k.startswith(prefix)}
    assert set(got) == set(want)
    for key, arr in want.items():
        assert np.array_equal(got[key], arr), (
            f"{name} case {case}: {key} differs{unknown_machine(RECORDING)}")
