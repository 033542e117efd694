"""Genome ↔ architecture: segments per stage, frozen old parts, decoding into controller arrays."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from evosub.evolution import GeneticAlgorithm
from evosub.genomes import extend_population
from evosub.run.genome_map import stage_maps
from evosub.spec.evolution import GenomeSpec
from evosub.spec.experiment import load_experiment


def _collect_maps(links="all"):
    spec = load_experiment("collect").spec
    genome = replace(spec.evolution.genome, links=links)
    return spec, stage_maps(spec.architecture, genome, [(s.name, s.modules) for s in spec.stages])


def test_stage_two_appends_new_modules_and_links_and_freezes_stage_one():
    spec, (one, two) = _collect_maps()
    first = ("wander", "follow_light", "recharge", "avoid")
    assert one.modules == first
    assert one.layout.names == (*(f"{m}.activation" for m in first), "links")
    # one bit per ordered pair of the four stage-1 modules, row-major
    assert one.link_blocks[0][1][:3] == (("wander", "follow_light"), ("wander", "recharge"),
                                         ("wander", "avoid"))
    assert len(one.link_blocks[0][1]) == 12
    assert two.layout.names[: len(one.layout.names)] == one.layout.names
    assert two.layout.names[len(one.layout.names):] == (
        "identify.activation", "grasp.activation", "release.activation", "links.collect")
    # every pair between a new module and any other: 7*6 - 4*3
    assert len(two.link_blocks[1][1]) == 30
    assert all("identify" in p or "grasp" in p or "release" in p for p in two.link_blocks[1][1])
    frozen = {s.name for s in two.layout if s.frozen}
    assert frozen == set(one.layout.names)


def test_stage_two_genomes_carry_stage_one_segments_unchanged_through_evolution():
    _, (one, two) = _collect_maps()
    rng = np.random.default_rng(3)
    champion = one.layout.random(rng, 1)[0]
    population = extend_population(one.layout, two.layout, champion, rng, n=12)
    ga = GeneticAlgorithm(two.layout, 12, np.random.default_rng(4), selection="tournament",
                          crossover="uniform", crossover_prob=1.0,
                          mutations=[{"kind": "bit_flip", "rate": 0.3}],
                          initial_population=population)
    for _ in range(5):
        ga.ask()
        ga.tell(np.random.default_rng(0).random(12))
    genes = ga.ask()
    for seg in one.layout:
        old = champion[one.layout.slices[seg.name]]
        new = genes[:, two.layout.slices[seg.name]]
        assert (new == old).all(), seg.name
    # ... while the new genes did change
    fresh = two.layout.slices["links.collect"]
    assert not (genes[:, fresh] == population[:, fresh]).all()
    # and they decode to the same stage-1 parameters
    dec_one, dec_two = one.layout.decode(champion), two.layout.decode(genes)
    for seg in one.layout:
        np.testing.assert_array_equal(dec_two[seg.name], np.tile(dec_one[seg.name], (12, 1)))


def test_decode_gives_controller_arrays_for_individuals_times_trials():
    _, (one, _) = _collect_maps()
    genes = one.layout.random(np.random.default_rng(1), 3)
    params = one.decode(genes, repeat=2)
    assert params.links.shape == (6, 4, 4) and params.links.dtype == bool
    assert not params.links[:, range(4), range(4)].any()
    for name, arr in params.activation.items():
        assert arr.shape[0] == 6
        np.testing.assert_array_equal(arr[0], arr[1])  # trials of individual 0
        assert np.all((arr >= -10) & (arr <= 10)), name
    # the bit of pair k sits at links[a, b]
    bits = genes[:, one.layout.slices["links"]]
    for k, (a, b) in enumerate(one.link_blocks[0][1]):
        ia, ib = one.modules.index(a), one.modules.index(b)
        np.testing.assert_array_equal(params.links[::2, ia, ib], bits[:, k] == 1)


def test_architecture_links_keep_fixed_links_and_evolve_only_marked_ones():
    spec = load_experiment("recharge").spec
    arch = spec.architecture
    links = (*arch.links[:-1], replace(arch.links[-1], state="evolvable"))
    arch = replace(arch, links=links)
    (gmap,) = stage_maps(arch, GenomeSpec(links="architecture"), [("s", arch.names)])
    assert gmap.link_blocks == (("links", ((arch.links[-1].source, arch.links[-1].target),)),)
    present, _ = arch.link_states()
    genes = gmap.layout.random(np.random.default_rng(0), 8)
    got = gmap.decode(genes).links
    ia, ib = arch.names.index(links[-1].source), arch.names.index(links[-1].target)
    fixed = present.copy()
    fixed[ia, ib] = False
    assert (got[:, fixed]).all() and not got[:, ~present & ~np.eye(4, dtype=bool)].any()
    np.testing.assert_array_equal(got[:, ia, ib], genes[:, gmap.layout.slices["links"]][:, 0] == 1)


def test_gray_and_real_encodings_decode_into_the_configured_range():
    spec = load_experiment("recharge").spec
    for genome in (GenomeSpec(encoding="gray", bits=4, activation_range=(-2, 3)),
                   GenomeSpec(encoding="real", activation_range=(-2, 3))):
        (gmap,) = stage_maps(spec.architecture, genome, [("s", spec.architecture.names)])
        act = gmap.decode(gmap.layout.random(np.random.default_rng(0), 20)).activation
        for arr in act.values():
            assert arr.min() >= -2 and arr.max() <= 3
