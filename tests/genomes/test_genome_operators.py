"""Variation operators: frozen genes never change, and each operator does what it claims."""

from __future__ import annotations

import numpy as np
import pytest
from genome_strategies import random_population, seeds, segments
from hypothesis import given, settings
from hypothesis import strategies as st

from evosub.genomes import (
    GenomeLayout,
    Segment,
    bit_flip,
    gaussian,
    multipoint,
    single_point,
    uniform,
    uniform_replacement,
)


@st.composite
def masked_layouts(draw: st.DrawFn) -> GenomeLayout:
    """Layouts with at least one frozen and one mutable segment, of any encodings."""
    frozen = draw(st.lists(st.booleans(), min_size=1, max_size=4))
    segs = [draw(segments(f"s{i}", frozen=f)) for i, f in enumerate(frozen)]
    segs.append(draw(segments("frozen_extra", frozen=True)))
    segs.append(draw(segments("mutable_extra", frozen=False)))
    order = draw(st.permutations(segs))
    return GenomeLayout(tuple(order))


operations = st.lists(
    st.one_of(
        st.tuples(st.just("bit_flip"), st.floats(0, 1)),
        st.tuples(st.just("uniform_replacement"), st.floats(0, 1)),
        st.tuples(st.just("uniform_replacement_individual"), st.floats(0, 1)),
        st.tuples(st.just("gaussian"), st.floats(0, 1)),
        st.tuples(st.just("single_point"), st.floats(0, 1)),
        st.tuples(st.just("multipoint"), st.floats(0, 1)),
        st.tuples(st.just("uniform"), st.floats(0, 1)),
    ),
    min_size=1,
    max_size=8,
)


def _apply(name: str, p: float, pop: np.ndarray, layout: GenomeLayout, rng) -> np.ndarray:  # noqa: ANN001
    if name == "bit_flip":
        return bit_flip(pop, layout, rng, rate=p)
    if name == "uniform_replacement":
        return uniform_replacement(pop, layout, rng, rate=p)
    if name == "uniform_replacement_individual":
        return uniform_replacement(pop, layout, rng, rate=p, per="individual")
    if name == "gaussian":
        return gaussian(pop, layout, rng, rate=p, sigma=0.3)
    half = pop.shape[0] // 2
    a, b = pop[:half], pop[half : 2 * half]
    if name == "single_point":
        c, d = single_point(a, b, layout, rng, prob=p)
    elif name == "multipoint":
        c, d = multipoint(a, b, layout, rng, k=3, prob=p)
    else:
        c, d = uniform(a, b, layout, rng, prob=p)
    out = pop.copy()
    out[:half], out[half : 2 * half] = c, d
    return out


@settings(max_examples=80, deadline=None)
@given(layout=masked_layouts(), seed=seeds, ops=operations, n=st.integers(2, 9))
def test_frozen_genes_survive_any_sequence_of_operators(
    layout: GenomeLayout, seed: int, ops: list[tuple[str, float]], n: int
) -> None:
    pop = random_population(layout, seed, n)
    rng = np.random.default_rng(seed)
    frozen = ~layout.mask
    out = pop
    for name, p in ops:
        snapshot = out.copy()
        new = _apply(name, p, out, layout, rng)
        np.testing.assert_array_equal(out, snapshot)  # the operator left its input alone
        out = new
        np.testing.assert_array_equal(out[:, frozen], pop[:, frozen])
        layout.validate(out)  # bits stay 0/1, reals stay in bounds


def _mixed_layout() -> GenomeLayout:
    return GenomeLayout(
        (
            Segment("old_bits", "binary", 4, bits=4, frozen=True),
            Segment("old_reals", "real", 5, frozen=True),
            Segment("bits", "gray", 4, bits=4),
            Segment("reals", "real", 5, low=0.0, high=10.0),
        )
    )


def test_operators_do_not_modify_their_inputs() -> None:
    layout = _mixed_layout()
    pop = layout.random(np.random.default_rng(0), 6)
    copy = pop.copy()
    rng = np.random.default_rng(1)
    bit_flip(pop, layout, rng, rate=1.0)
    uniform_replacement(pop, layout, rng, rate=1.0)
    gaussian(pop, layout, rng, rate=1.0)
    single_point(pop[:3], pop[3:], layout, rng)
    np.testing.assert_array_equal(pop, copy)


def test_bit_flip_at_rate_one_flips_exactly_the_mutable_bits() -> None:
    layout = _mixed_layout()
    pop = layout.random(np.random.default_rng(0), 5)
    out = bit_flip(pop, layout, np.random.default_rng(1), rate=1.0)
    target = layout.mask & layout.bit_mask
    np.testing.assert_array_equal(out[:, target], 1.0 - pop[:, target])
    np.testing.assert_array_equal(out[:, ~target], pop[:, ~target])


def test_bit_flip_rate_is_per_bit() -> None:
    layout = GenomeLayout((Segment("b", "binary", 1000, bits=1),))
    pop = np.zeros((20, 1000))
    out = bit_flip(pop, layout, np.random.default_rng(2), rate=0.02)
    assert 0.015 < out.mean() < 0.025


def test_gaussian_touches_only_mutable_reals_and_respects_bounds() -> None:
    layout = _mixed_layout()
    pop = layout.random(np.random.default_rng(0), 200)
    out = gaussian(pop, layout, np.random.default_rng(1), rate=1.0, sigma=0.5)
    target = layout.mask & ~layout.bit_mask
    np.testing.assert_array_equal(out[:, ~target], pop[:, ~target])
    assert np.all(out[:, target] != pop[:, target])
    assert out[:, target].min() == 0.0 and out[:, target].max() == 10.0  # clipped, not wrapped
    small = gaussian(pop, layout, np.random.default_rng(1), rate=1.0, sigma=0.01)
    step = np.abs(small[:, target] - pop[:, target])
    assert 0.05 < np.median(step) < 0.1  # sigma is a fraction of the 10-wide range


def test_uniform_replacement_draws_fresh_values_for_bits_and_reals() -> None:
    layout = _mixed_layout()
    pop = np.zeros((400, layout.size))
    out = uniform_replacement(pop, layout, np.random.default_rng(3), rate=1.0)
    np.testing.assert_array_equal(out[:, ~layout.mask], 0.0)
    bits = out[:, layout.slices["bits"]]
    reals = out[:, layout.slices["reals"]]
    assert set(np.unique(bits)) == {0.0, 1.0} and 0.45 < bits.mean() < 0.55
    assert 4.5 < reals.mean() < 5.5 and reals.min() >= 0.0 and reals.max() <= 10.0


def test_uniform_replacement_per_individual_changes_one_gene_of_the_chosen() -> None:
    # the generality paper §2.4.3: 10 % of the new individuals get one randomly chosen gene
    # replaced.
    layout = GenomeLayout((Segment("w", "real", 18),))
    pop = np.ones((2000, 18))  # the upper bound: a fresh U(-1, 1) draw differs almost surely
    out = uniform_replacement(pop, layout, np.random.default_rng(4), rate=0.1, per="individual")
    changed = (out != pop).sum(axis=1)
    assert set(np.unique(changed)) <= {0, 1}
    assert 0.08 < changed.mean() < 0.12


def test_single_point_children_exchange_a_suffix_of_the_mutable_genes() -> None:
    layout = GenomeLayout(
        (Segment("frozen", "binary", 5, bits=1, frozen=True), Segment("m", "binary", 10, bits=1))
    )
    a = np.zeros((50, 15))
    b = np.ones((50, 15))
    c, d = single_point(a, b, layout, np.random.default_rng(0))
    np.testing.assert_array_equal(c[:, :5], 0.0)
    np.testing.assert_array_equal(d[:, :5], 1.0)
    np.testing.assert_array_equal(c + d, 1.0)  # every gene came from exactly one parent
    tails = c[:, 5:]
    # A suffix of ones after a cut in 1..9: non-decreasing, never all zeros or all ones.
    assert np.all(np.diff(tails, axis=1) >= 0)
    assert np.all(tails[:, 0] == 0) and np.all(tails[:, -1] == 1)


def test_multipoint_has_k_switches_and_uniform_mixes_half() -> None:
    layout = GenomeLayout((Segment("m", "binary", 40, bits=1),))
    a, b = np.zeros((30, 40)), np.ones((30, 40))
    c, _ = multipoint(a, b, layout, np.random.default_rng(0), k=3)
    switches = np.abs(np.diff(c, axis=1)).sum(axis=1)
    assert np.all(switches == 3)
    u, _ = uniform(np.zeros((200, 40)), np.ones((200, 40)), layout, np.random.default_rng(0))
    assert 0.45 < u.mean() < 0.55


def test_crossover_probability_is_per_pair() -> None:
    layout = GenomeLayout((Segment("m", "binary", 20, bits=1),))
    a, b = np.zeros((1000, 20)), np.ones((1000, 20))
    c, _ = single_point(a, b, layout, np.random.default_rng(0), prob=0.3)
    crossed = c.any(axis=1)
    assert 0.26 < crossed.mean() < 0.34
    c0, d0 = single_point(a, b, layout, np.random.default_rng(0), prob=0.0)
    np.testing.assert_array_equal(c0, a)
    np.testing.assert_array_equal(d0, b)


def test_extra_mask_narrows_but_cannot_unfreeze() -> None:
    layout = _mixed_layout()
    pop = layout.random(np.random.default_rng(0), 4)
    only_old = ~layout.mask
    out = bit_flip(pop, layout, np.random.default_rng(1), rate=1.0, mask=only_old)
    np.testing.assert_array_equal(out, pop)


@pytest.mark.parametrize("rate", [-0.1, 1.5])
def test_rates_outside_unit_interval_are_rejected(rate: float) -> None:
    layout = _mixed_layout()
    pop = layout.random(np.random.default_rng(0), 2)
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        bit_flip(pop, layout, np.random.default_rng(0), rate=rate)
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        single_point(pop[:1], pop[1:], layout, np.random.default_rng(0), prob=rate)
