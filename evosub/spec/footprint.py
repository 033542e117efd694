"""How big a run's genome and its gene arrays are, worked out from the spec before any exists.

Every count in a spec is bounded (:data:`~evosub.errors.MAX_COUNT`), but a run's memory is a
product of counts: a population × its episodes × the genome, and the genome grows with the
square of a network's size. ``n_hidden: 10000`` is a fine count and a CTRNN of 10^8 weights; a
population of a million is a fine count and, at 650 genes, 5 GB of genes per copy. Without a
bound such a file passed ``validate``, and ``evolve`` then ran out of memory in the first
generation. :func:`check_footprint` is that bound, made by ``validate`` and ``evolve`` alike
(through :func:`evosub.run.checks.check_runnable`; :func:`check_memory` alone for a fleet
experiment, in :func:`evosub.spec.fleet_experiment.check_fleet_experiment`), from the genome
map alone: the modules are built (each generator refuses more than
:data:`~evosub.errors.MAX_GENES` parameters before it allocates), no population, world or batch.

Why the limit is fixed and not this machine's free memory: ``validate`` is a statement about a
file. With a machine-dependent limit the same file would be valid on one machine and refused on
another, a run folder's ``spec.yaml`` might not replay where it was copied, and the tests and
the fuzz sweep would answer differently on a busy machine than on an idle one. The fixed limit
(:data:`MEMORY_LIMIT`, 2 GiB of gene arrays) is some 80 times the largest stock experiment's
(a fleet experiment's eight ESPs: about 23 MiB; ctrnn_tmaze: 9 MiB) and fits the smallest
machine evosub is meant for (8 GB, with the worlds and Python beside it); a run under it that a
smaller machine cannot hold still ends in one line (the all-evaluations-failed stop, exit 1).
The estimate is close: ctrnn_line with 200 hidden neurons (210,045 genes) is estimated at 1.72
GiB and its smoke run peaked at 1.80 GiB resident.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from evosub.errors import MAX_GENES, KeyPath, Source
from evosub.genomes import GenomeLayout
from evosub.spec.experiment import Experiment
from evosub.worlds.engines import world_batch


class StageGenome(Protocol):
    """What :func:`check_footprint` reads of a stage's genome map (the run layer's
    :class:`~evosub.run.genome_map.GenomeMap`, which imports this layer)."""

    @property
    def modules(self) -> tuple[str, ...]: ...

    @property
    def layout(self) -> GenomeLayout: ...

MEMORY_LIMIT = 2 * 2**30
"""Bytes of gene arrays a run may need at once (:func:`gene_memory`): see the module docstring."""

GENE_BYTES = 8
"""A gene is a float64 in every population, decoded batch and installed controller."""


def gene_memory(genes: int, asked: int, episodes: int, batch: int) -> tuple[int, int]:
    """``(population bytes, batch bytes)``: what one generation's gene arrays hold at once.

    The population side is the genomes asked and their offspring (2 × ``asked``) and, for
    evaluation, each genome repeated once per episode (``asked × episodes`` rows); the batch
    side is one world batch's decoded parameters and the controller's installed copy
    (2 × ``batch`` rows). An estimate of the part of a run's memory that grows with the genome
    (an ESP's sub-populations hold fewer genes than twice the networks it asks; worlds and
    per-entry state come on top).
    """
    population = GENE_BYTES * genes * asked * (2 + episodes)
    return population, GENE_BYTES * genes * 2 * batch


def _largest_module(gmap: StageGenome) -> tuple[str, int]:
    """The module holding the most genes of ``gmap`` and how many (links are nobody's)."""
    per: dict[str, int] = {}
    for segment in gmap.layout:
        name = next((m for m in gmap.modules if segment.name.startswith(f"{m}.")), None)
        if name is not None:
            per[name] = per.get(name, 0) + segment.size
    return max(per.items(), key=lambda kv: kv[1], default=("", 0))


def check_memory(source: Source, genes: int, asked: int, episodes: int, batch: int,
                 keys: tuple[KeyPath, KeyPath], copies: int = 1, holder: str = "") -> None:
    """Raise a SpecError if ``copies`` runs of :func:`gene_memory` need more than
    :data:`MEMORY_LIMIT`, at ``keys[0]`` (the population) or ``keys[1]`` (the batch), the larger
    side's key."""
    population, batched = gene_memory(genes, asked, episodes, batch)
    total = copies * (population + batched)
    if total > MEMORY_LIMIT:
        who = f" for each of {copies} robots" if copies > 1 else ""
        raise source.error(keys[0] if population >= batched else keys[1], (
            f"bad value: {asked:,} genomes of {genes:,} genes{holder}, each over {episodes:,} "
            f"episode(s), in world batches of {batch:,}{who}, need about {total / 2**30:.1f} "
            f"GiB of gene arrays (expected at most {MEMORY_LIMIT / 2**30:.0f} GiB: a smaller "
            "population, fewer trials, a smaller batch or a smaller network)"))


def check_footprint(experiment: Experiment, maps: Sequence[StageGenome]) -> None:
    """Raise a SpecError if a stage's genome (``maps``: each stage's genome map) has more than
    :data:`MAX_GENES` genes (at the module holding the most), or its gene arrays more than
    :data:`MEMORY_LIMIT` bytes (at the population, or the batch, whichever side is larger)."""
    spec, source = experiment.spec, experiment.source
    ev = spec.evolution
    esp = ev.optimiser == "esp"
    asked = ev.esp.population * ev.esp.trials if esp else ev.population
    population_key = ("evolution", "esp", "population") if esp else ("evolution", "population")
    for stage, gmap in enumerate(maps):
        genes = gmap.layout.size
        module, held = _largest_module(gmap)
        index = spec.architecture.names.index(module) if module else 0
        holder = f" ({held:,} in module {module})" if module else ""
        if genes > MAX_GENES:
            config = spec.architecture.modules[index].config
            key = ("architecture", "modules", index, *(("config",) if config else ()))
            raise source.error(key, f"bad value: the genome would have {genes:,} genes{holder} "
                                    f"(expected at most {MAX_GENES:,}: a smaller network)")
        episodes = ev.trials * experiment.plan(stage).epochs
        batch = min(world_batch(spec.episode.engine, ev.batch), asked * episodes)
        check_memory(source, genes, asked, episodes, batch,
                     (population_key, ("evolution", "batch")), holder=holder)
