"""Genome ↔ architecture: which genes are which module's, and how a population is installed.

Per stage of incremental evolution (the evolution-and-learning chapter §1.5) the genome gains, for
each module the stage
adds (in the architecture's order):

- ``<module>.activation``: the activation network's weights and bias, in the configured encoding
  and range;
- ``<module>.generator[.<block>]``: the behaviour generator's genes, if it has any, one segment
  per block of its ``gene_spec()`` (a CTRNN's time constants in [1, 70] and weights in [−5, 5],
  a plastic synapse's 1- and 2-bit fields), the experiment's generator range and encoding where
  a block has none of its own;

and one binary segment of the evolvable links that involve a new module — ``links`` in the first
stage, ``links.<stage>`` later — one bit per link ``a → b`` in row-major order of the stage's
module list. Earlier stages' segments are frozen by :meth:`GenomeLayout.grow`, so a later stage
can only re-combine what the earlier ones evolved by inhibiting it or not.

:meth:`GenomeMap.decode` turns a population ``(N, L)`` straight into the arrays
``Controller.set_parameters`` takes for a batch of ``N × trials`` entries (entry
``i * trials + t`` is individual ``i``'s trial ``t``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from evosub.behaviours.genes import GeneBlock, gene_segments, join_gene_values
from evosub.genomes import GenomeLayout, Segment
from evosub.spec.architecture import ArchitectureSpec, _build_module
from evosub.spec.evolution import GenomeSpec


@dataclass(frozen=True)
class ControllerParams:
    """What one decoded batch installs into a controller."""

    activation: dict[str, np.ndarray]
    links: np.ndarray  # (P, M, M)
    generators: dict[str, np.ndarray]


@dataclass(frozen=True, eq=False)
class GenomeMap:
    """One stage's genome layout and the meaning of its segments.

    Attributes:
        modules: The stage's modules (all stages so far), in the architecture's order — the
            controller's declaration order.
        layout: The genome layout; earlier stages' segments are frozen.
        link_blocks: ``(segment name, ((a, b), ...))`` per links segment, pairs by module name.
        base_links: ``(M, M)`` the fixed links (present ones) outside the evolvable pairs.
        weights: ``(M, M)`` strength of each link in the weighted variant (``-1`` inhibits).
        weighted: Whether the architecture uses weighted links.
    """

    modules: tuple[str, ...]
    layout: GenomeLayout
    link_blocks: tuple[tuple[str, tuple[tuple[str, str], ...]], ...]
    base_links: np.ndarray
    weights: np.ndarray
    weighted: bool = False
    generator_modules: tuple[str, ...] = field(default=())
    gene_specs: Mapping[str, tuple[GeneBlock, ...]] = field(default_factory=dict)

    def evolvable(self) -> np.ndarray:
        """``(M, M)`` bool: the links the genome decides."""
        out = np.zeros((len(self.modules),) * 2, dtype=bool)
        for _, pairs in self.link_blocks:
            for a, b in pairs:
                out[self.modules.index(a), self.modules.index(b)] = True
        return out

    def decode(self, genes: np.ndarray, repeat: int = 1) -> ControllerParams:
        """Install-ready parameters for ``N * repeat`` entries from genes ``(N, L)``."""
        pop = np.asarray(genes, dtype=np.float64)
        if pop.ndim == 1:
            pop = pop[None, :]
        values = self.layout.decode(pop)
        expand = (lambda a: np.repeat(a, repeat, axis=0)) if repeat > 1 else (lambda a: a)
        activation = {m: expand(values[f"{m}.activation"]) for m in self.modules
                      if f"{m}.activation" in values}
        generators = {
            m: expand(join_gene_values(values, f"{m}.generator", self.gene_specs[m]))
            for m in self.generator_modules
        }
        n, m = pop.shape[0], len(self.modules)
        dtype = float if self.weighted else bool
        links = np.broadcast_to(self.base_links.astype(dtype), (n, m, m)).copy()
        index = {name: i for i, name in enumerate(self.modules)}
        for segment, pairs in self.link_blocks:
            bits = values[segment] >= 0.5  # (N, len(pairs))
            for col, (a, b) in enumerate(pairs):
                ia, ib = index[a], index[b]
                on = bits[:, col]
                links[:, ia, ib] = on * self.weights[ia, ib] if self.weighted else on
        return ControllerParams(activation, expand(links), generators)

    def present(self, genes: np.ndarray) -> np.ndarray:
        """``(M, M)`` bool: the links one genome's controller has."""
        links = self.decode(np.asarray(genes)[None, :]).links[0]
        return links != 0


def module_sizes(spec: ArchitectureSpec) -> dict[str, tuple[int, tuple[GeneBlock, ...]]]:
    """``name → (activation genes, generator gene blocks)`` without building a world.

    The sizes depend on the modules' inputs (standard channel widths), not on the body.
    """
    out = {}
    for module_spec in spec.modules:
        module = _build_module(module_spec, ("wheels",))
        out[module.name] = (module.n_params, tuple(module.generator.gene_spec()))
    return out


def _segments(
    spec: ArchitectureSpec,
    genome: GenomeSpec,
    sizes: Mapping[str, tuple[int, tuple[GeneBlock, ...]]],
    old: Sequence[str],
    new: Sequence[str],
    links_name: str,
) -> tuple[list[Segment], tuple[str, tuple[tuple[str, str], ...]] | None]:
    enc, bits = genome.encoding, genome.bits
    segments = []
    for name in new:
        n_act, blocks = sizes[name]
        low, high = genome.activation_range
        if spec.modules[spec.names.index(name)].activation.evolve:
            segments.append(Segment(f"{name}.activation", enc, n_act, bits, low, high))
        low, high = genome.generator_range
        segments += gene_segments(blocks, f"{name}.generator", enc, bits, low, high)
    names = spec.names
    stage = [n for n in names if n in old or n in new]
    _, evolvable = spec.link_states()
    pairs = tuple(
        (a, b)
        for a in stage
        for b in stage
        if a != b
        and (a in new or b in new)
        and (genome.links == "all" or evolvable[names.index(a), names.index(b)])
    )
    if not pairs:
        return segments, None
    segments.append(Segment(links_name, "binary", len(pairs), 1, 0.0, 1.0))
    return segments, (links_name, pairs)


def stage_maps(
    spec: ArchitectureSpec,
    genome: GenomeSpec,
    stages: Sequence[tuple[str, Sequence[str]]],
) -> list[GenomeMap]:
    """The genome map of every stage; ``stages`` is ``(name, modules it adds)`` in order."""
    sizes = module_sizes(spec)
    names = spec.names
    present, evolvable = spec.link_states()
    if genome.links == "all":
        evolvable = ~np.eye(len(names), dtype=bool)
    weights = spec.weights() if spec.weighted else np.ones(present.shape)
    if spec.weighted:  # an evolvable link that a gene switches on gets its listed strength
        listed = {(link.source, link.target): link.weight for link in spec.links}
        for a in range(len(names)):
            for b in range(len(names)):
                weights[a, b] = listed.get((names[a], names[b]), -1.0)
    maps: list[GenomeMap] = []
    layout: GenomeLayout | None = None
    blocks: list[tuple[str, tuple[tuple[str, str], ...]]] = []
    old: list[str] = []
    for index, (stage_name, added) in enumerate(stages):
        new = [n for n in names if n in added]
        links_name = "links" if index == 0 else f"links.{stage_name}"
        segments, block = _segments(spec, genome, sizes, old, new, links_name)
        layout = GenomeLayout(tuple(segments)) if layout is None else layout.grow(segments)
        if block is not None:
            blocks.append(block)
        old += new
        modules = tuple(n for n in names if n in old)
        idx = [names.index(n) for n in modules]
        fixed = (present & ~evolvable)[np.ix_(idx, idx)]
        base = fixed * weights[np.ix_(idx, idx)] if spec.weighted else fixed
        maps.append(
            GenomeMap(
                modules=modules,
                layout=layout,
                link_blocks=tuple(blocks),
                base_links=base,
                weights=weights[np.ix_(idx, idx)],
                weighted=spec.weighted,
                generator_modules=tuple(
                    n for n in modules if sum(b.count for b in sizes[n][1])),
                gene_specs={n: sizes[n][1] for n in modules},
            )
        )
    return maps


def hand_set_genes(gmap: GenomeMap, spec: ArchitectureSpec, controller_params: Mapping[
        str, np.ndarray]) -> np.ndarray:
    """The genes closest to an architecture's hand-set activation params and links.

    Why: seeding a population with the hand-tuned design, or measuring how far evolution got
    beyond it, needs the design as a genome.
    """
    present, _ = spec.link_states()
    names = spec.names
    params: dict[str, np.ndarray] = {}
    for seg in gmap.layout:
        if seg.name.endswith(".activation"):
            params[seg.name] = np.asarray(controller_params[seg.name[: -len(".activation")]])
        elif ".generator" in seg.name:  # no hand-set generator genes: the range's middle
            params[seg.name] = np.full(seg.n_params, (seg.low + seg.high) / 2)
    for segment, pairs in gmap.link_blocks:
        params[segment] = np.array(
            [float(present[names.index(a), names.index(b)]) for a, b in pairs]
        )
    return gmap.layout.encode(params)
