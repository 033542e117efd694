"""Controller files written before the stock modules became presets still load, and act
exactly as they did then (fixtures/*.json, fixtures/controllers.npz).

Recorded once by ``fixtures/record.py`` with the code of commit a888b80: the recharge and
collect experiments exported (``evosub export``), collect with random genes, links and
learned state (a champion's ``controller`` record), and two flat generic modules (ESP, CTRNN).
On a CPU kind whose last bits differ, the copy of the actions recorded for it is read
(:mod:`numerics`).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from arb_pinning import FILES, FIXTURES, load, record_controller
from numerics import recording_for_here, unknown_machine

from evosub.arbitration import Controller

RECORDING = FIXTURES / "controllers.npz"
PINNED = np.load(recording_for_here(RECORDING), allow_pickle=False)


@pytest.mark.parametrize("name", FILES)
def test_old_controller_files_act_bit_identically(name: str):
    got = record_controller(name)
    want = {k[len(name) + 1:]: PINNED[k] for k in PINNED.files if k.startswith(f"{name}/")}
    assert set(got) == set(want)
    for key, arr in want.items():
        assert np.array_equal(got[key], arr), f"{name}: {key} differs{unknown_machine(RECORDING)}"


@pytest.mark.parametrize("name", FILES)
def test_old_controller_files_round_trip_to_the_same_behaviour(name: str):
    first = load(name)
    first.reset(1, [np.random.default_rng(3)])
    again = Controller.from_dict(json.loads(json.dumps(first.to_dict())))
    for ctl in (first, again):
        ctl.reset(1, [np.random.default_rng(3)])
    rng = np.random.default_rng(4)
    for _ in range(50):
        obs = {k: rng.random((1, w)) for k, w in first.sensors.items()}
        a, b = first.step(obs), again.step(obs)
        assert a.keys() == b.keys()
        for r in a:
            assert np.array_equal(a[r], b[r])
