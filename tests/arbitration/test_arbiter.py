"""The Arbiter (cycles looked up in a table built once per set of links) decides exactly as
the rule computed from scratch each step (``arbitrate_details``)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.arbitration import arbiter as arbiter_module
from evosub.arbitration import arbitrate_details
from evosub.arbitration.arbiter import Arbiter

LEVELS = [0.0, 0.3, 0.5, 0.6, 0.7, 0.8, 0.8, 0.9, 1.0]  # repeated values force ties


@st.composite
def cases(draw):
    p = draw(st.integers(1, 6))
    m = draw(st.integers(1, 6))
    r = draw(st.integers(1, 3))
    act = np.array(draw(st.lists(st.sampled_from(LEVELS), min_size=p * m, max_size=p * m)))
    shared = draw(st.booleans())
    n_links = m * m if shared else p * m * m
    links = np.array(draw(st.lists(st.booleans(), min_size=n_links, max_size=n_links)))
    drives = np.array(draw(st.lists(st.booleans(), min_size=m * r, max_size=m * r)))
    exclusive = sorted(draw(st.sets(st.integers(0, m - 1), max_size=2)))
    locked = np.array(draw(st.lists(st.booleans(), min_size=p * len(exclusive),
                                    max_size=p * len(exclusive))), dtype=bool)
    links = links.reshape((m, m) if shared else (p, m, m))
    return (act.reshape(p, m), links, drives.reshape(m, r), exclusive,
            locked.reshape(p, len(exclusive)))


def _same(a, b) -> None:
    for field in ("winners", "active", "suppressed", "effective"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field


@pytest.mark.parametrize("tabulated", [True, False])
@settings(max_examples=150, deadline=None)
@given(case=cases())
def test_arbiter_equals_the_rule(case, tabulated):
    act, links, drives, exclusive, locked = case
    p, m = act.shape
    full_lock = np.zeros((p, m), dtype=bool)
    full_lock[:, exclusive] = locked
    expected = arbitrate_details(act, links, drives, 0.5, full_lock if exclusive else None)
    arb = Arbiter(links, drives, 0.5, exclusive)
    if not tabulated:
        arb._table = None  # the fallback: closure every step
    else:
        assert arb._table is not None
    _same(arb(act, locked if exclusive else None), expected)


def test_large_architectures_fall_back_to_the_closure():
    m = arbiter_module.MAX_TABLE_BITS + 1
    rng = np.random.default_rng(3)
    links = rng.random((4, m, m)) < 0.4
    act = rng.choice(LEVELS, size=(4, m))
    drives = rng.random((m, 2)) < 0.5
    arb = Arbiter(links, drives, 0.5)
    assert arb._table is None
    _same(arb(act), arbitrate_details(act, links, drives))
