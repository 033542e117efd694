"""The run's optimiser behind one ask/tell interface in genome space: the GA, or ESP.

:class:`~evosub.run.loop.Run` asks an optimiser for genomes of the stage's layout, has them
evaluated and tells the fitness back; it checkpoints ``state_dict()`` and reports
``champion``. The GA works on genomes directly. ESP (the ESP robots paper) does not: it evolves the
networks of the modules whose generator is an :class:`~evosub.behaviours.gen_esp.ESPGenerator`,
one sub-population per hidden neuron and one for the hidden bias. :class:`ESPOptimiser` makes
it look like the GA: every network ESP assembles becomes the genes of its module's
``<module>.generator`` segment(s) in a genome whose other genes are fixed —

* an ESP module's activation network is always active (weights 0, bias at the top of the
  activation range) unless the architecture hand-sets its activation genes;
* every other module keeps its hand-set activation genes (``activation.params``, or a stock
  module's suggested ones), other generators the middle of their range, links as the
  architecture draws them.

So the evaluator decodes ESP's networks exactly as it decodes a GA genome, and the champion,
``champion.json``, replays and exports work unchanged. Several ESP modules evolve as an
:class:`~evosub.evolution.ESPGroup`: network ``j`` of every module's ESP goes into genome ``j``
and each is credited with that genome's fitness (the ESP robots paper's robots sharing one arena).

ESP's weights are real numbers capped to ``±cap``; the cap is the module's generator range,
which must be symmetric, and the genome must be real-coded so that the genes are the weights.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from evosub.behaviours.gen_esp import ESPGenerator
from evosub.errors import Source
from evosub.evolution import ESP, OPTIMISERS, BestEver, ESPGroup, GenerationStats
from evosub.genomes import GenomeLayout, Segment
from evosub.run.genome_map import GenomeMap, hand_set_genes, stage_maps
from evosub.spec.architecture import ArchitectureSpec, _build_module, _install_params
from evosub.spec.evolution import ESPSpec
from evosub.spec.experiment import Experiment, ExperimentSpec

STATE_KIND = "evosub.ESPOptimiser"
STATE_SCHEMA_VERSION = 1


@dataclass(frozen=True)
class ESPModule:
    """One ESP-evolved module: its chromosome lengths and where its weights go in a genome."""

    name: str
    index: int  # in the architecture's module list
    segment_sizes: tuple[int, ...]
    segments: tuple[Segment, ...]  # its generator segments, in parameter order


def esp_generators(arch: ArchitectureSpec) -> list[tuple[int, str, ESPGenerator]]:
    """``(index, name, generator)`` of every module whose generator is an ESP network.

    Raises whatever building a module raises (a bad config): callers checking a file let the
    architecture's own checks report that.
    """
    out = []
    for i, spec in enumerate(arch.modules):
        module = _build_module(spec, ("wheels",))
        if isinstance(module.generator, ESPGenerator):
            out.append((i, spec.label, module.generator))
    return out


def _generator_segments(layout: GenomeLayout, module: str) -> tuple[Segment, ...]:
    prefix = f"{module}.generator"
    return tuple(s for s in layout if s.name == prefix or s.name.startswith(prefix + "."))


def esp_modules(arch: ArchitectureSpec, layout: GenomeLayout) -> list[ESPModule]:
    """The ESP modules of ``arch`` and their generator segments in ``layout``."""
    out = []
    for index, name, gen in esp_generators(arch):
        segments = _generator_segments(layout, name)
        if sum(s.n_params for s in segments) != gen.n_params:
            raise ValueError(f"module {name!r}: the genome holds "
                             f"{sum(s.n_params for s in segments)} generator genes, its ESP "
                             f"network has {gen.n_params}")
        out.append(ESPModule(name, index, tuple(gen.esp_segments()), segments))
    return out


def weight_cap(module: ESPModule) -> float:
    """The symmetric bound every segment of the module shares (ESP's weight cap).

    Raises:
        ValueError: for a real-coded range that is not ``[-c, c]`` or differs between blocks.
    """
    bounds = {(s.low, s.high) for s in module.segments}
    if len(bounds) != 1:
        raise ValueError(f"module {module.name!r}: its ESP weights have different ranges "
                         f"{sorted(bounds)} (expected one range: ESP caps them all alike)")
    low, high = bounds.pop()
    if not (high > 0 and low == -high):
        raise ValueError(f"module {module.name!r}: ESP caps weights to [-c, c], but its "
                         f"generator genes range over [{low:g}, {high:g}] (expected a "
                         "weight_range [-c, c])")
    if any(s.encoding != "real" for s in module.segments):
        raise ValueError(f"module {module.name!r}: ESP needs real-coded generator genes "
                         "(expected evolution.genome.encoding: real)")
    return float(high)


def optimiser_problems(spec: ExperimentSpec) -> list[tuple[tuple, str]]:
    """``(key path, message)`` for an ``optimiser: esp`` that cannot work with this experiment.

    Checked when the file is loaded, because a mistake must fail before the first generation.
    """
    ev = spec.evolution
    if not issubclass(OPTIMISERS.resolve(ev.optimiser), ESP):
        return []
    problems: list[tuple[tuple, str]] = []
    if len(spec.stages) > 1:
        names = ", ".join(s.name for s in spec.stages)
        problems.append((("stages",), f"optimiser esp evolves one architecture in one stage; "
                                      f"this experiment has {len(spec.stages)} ({names}): drop "
                                      "stages: or use optimiser: ga"))
    arch = spec.architecture
    try:
        found = esp_generators(arch)
        layout = stage_maps(arch, ev.genome, [("all", arch.names)])[-1].layout
    except (TypeError, ValueError, KeyError, ImportError):
        return problems  # a bad module config: reported where the architecture is built
    if not found:
        kinds = ", ".join(f"{m.label} ({_generator_kind(m.config, m.type)})"
                          for m in arch.modules)
        problems.append((("evolution", "optimiser"),
                         "optimiser esp needs a module whose generator is esp, e.g. {type: "
                         "module, config: {generator: {class: esp, config: {...}}}}; modules "
                         f"here: {kinds}"))
        return problems
    for module in esp_modules(arch, layout):
        try:
            weight_cap(module)
        except ValueError as exc:
            problems.append((("architecture", "modules", module.index, "config"), str(exc)))
        act = f"{module.name}.activation"
        hand_set = arch.modules[module.index].activation.params is not None
        if act in layout and not hand_set and not layout[act].high > 0:
            problems.append((("evolution", "genome", "activation_range"),
                             f"an ESP module is kept always active by its activation bias, "
                             f"which needs a range reaching above 0, got {layout[act].high:g}"))
    return problems


def check_optimiser(experiment: Experiment) -> None:
    """Raise the first :func:`optimiser_problems` entry as a ``FILE:LINE: key`` error."""
    for key, message in optimiser_problems(experiment.spec):
        raise experiment.source.error(key, message)


def _generator_kind(config: Mapping[str, Any], module_type: str) -> str:
    gen = config.get("generator")
    if isinstance(gen, Mapping) and "class" in gen:
        return f"generator {gen['class']}"
    return f"stock {module_type}"


def fixed_genes(gmap: GenomeMap, arch: ArchitectureSpec, source: Source,
                esp: Sequence[str]) -> np.ndarray:
    """The genome ESP's networks are written into (see the module docstring)."""
    params: dict[str, np.ndarray] = {}
    for i, spec in enumerate(arch.modules):
        if spec.label not in gmap.modules:
            continue
        module = _build_module(spec, ("wheels",))
        _install_params(module, spec, source, ("architecture", "modules", i))
        values = np.array(module.network.params[0], dtype=np.float64)
        segment = f"{spec.label}.activation"
        if spec.label in esp and spec.activation.params is None and segment in gmap.layout:
            values[:] = 0.0
            values[-1] = gmap.layout[segment].high  # the bias: sigmoid(high) > 0.5, active
        params[spec.label] = values
    genes = hand_set_genes(gmap, arch, params)
    return np.asarray(genes, dtype=np.float64).reshape(gmap.layout.size)


class ESPOptimiser:
    """ESP (one :class:`~evosub.evolution.ESP` per ESP module, as an ESPGroup) in genome space.

    Args:
        layout: The genome layout the evaluator decodes.
        fixed: ``(layout.size,)`` genes of everything ESP does not evolve.
        modules: The ESP modules, in architecture order.
        settings: The ``evolution.esp`` section.
        seed: Root of the members' random streams (one child per module).
        esp_class: The members' class (``OPTIMISERS[evolution.optimiser]``).
    """

    def __init__(self, layout: GenomeLayout, fixed: np.ndarray, modules: Sequence[ESPModule],
                 settings: ESPSpec, seed: np.random.SeedSequence,
                 esp_class: type[ESP] = ESP) -> None:
        if not modules:
            raise ValueError("ESP needs at least one ESP module")
        self.layout = layout
        self.fixed = np.asarray(fixed, dtype=np.float64).copy()
        self.modules = tuple(modules)
        seeds = seed.spawn(len(self.modules))
        self.group = ESPGroup([
            esp_class(m.segment_sizes, settings.population, rng, trials=settings.trials,
                elitism=settings.elitism, crossover_prob=settings.crossover_prob,
                mutation_rate=settings.mutation_rate, mutation_noise=settings.mutation_noise,
                mutation_scale=settings.mutation_scale, outsiders=settings.outsiders,
                outsider_scale=settings.outsider_scale, init_scale=settings.init_scale,
                weight_cap=weight_cap(m))
            for m, rng in zip(self.modules, seeds, strict=True)
        ])

    @property
    def members(self) -> list[ESP]:
        return self.group.members

    @property
    def generation(self) -> int:
        return self.members[0].generation

    @property
    def pending(self) -> bool:
        return self.members[0].pending

    @property
    def total_evaluations(self) -> int:
        """Genomes told (each network of a genome shares its one evaluation)."""
        return self.members[0].total_evaluations

    @property
    def population_size(self) -> int:
        """Genomes per generation: ``population × trials``."""
        return self.group.n_networks

    def genomes(self, networks: Sequence[np.ndarray]) -> np.ndarray:
        """Genomes ``(N, L)``: the fixed genes with network ``j`` of each module in row ``j``."""
        n = networks[0].shape[0]
        genes = np.repeat(self.fixed[None, :], n, axis=0)
        slices = self.layout.slices
        for module, nets in zip(self.modules, networks, strict=True):
            start = 0
            for seg in module.segments:
                genes[:, slices[seg.name]] = seg.encode(nets[:, start : start + seg.n_params])
                start += seg.n_params
        return genes

    def ask(self) -> np.ndarray:
        """This generation's genomes, ``(population × trials, layout.size)``.

        Raises:
            RuntimeError: if the previous ask has not been told.
        """
        return self.genomes([m.ask() for m in self.members])

    def tell(self, fitness: np.ndarray | Sequence[float], info: Any = None) -> GenerationStats:
        """Credit every member of every sub-population, then breed; stats over the genomes."""
        f = np.asarray(fitness, dtype=np.float64)
        return self.group.tell(np.tile(f, len(self.members)), info)[0]

    @property
    def champion(self) -> BestEver | None:
        """The best genome evaluated so far (the members' champions come from the same row)."""
        champs = [m.champion for m in self.members]
        if any(c is None for c in champs):
            return None
        genes = self.genomes([c.genes[None, :] for c in champs if c is not None])[0]
        return BestEver(genes, champs[0].fitness)  # type: ignore[union-attr]

    def state_dict(self) -> dict[str, Any]:
        """The group's state (bit-identical resume) and the fixed genes it writes into."""
        group = self.group.state_dict()
        arrays = {f"esp/{k}": v for k, v in group.pop("arrays").items()}
        arrays["fixed"] = self.fixed.copy()
        return {"schema_version": STATE_SCHEMA_VERSION, "kind": STATE_KIND,
                "modules": [m.name for m in self.modules], "group": group, "arrays": arrays}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` saved by an identically configured run.

        Raises:
            ValueError: another kind or version, other modules, other fixed genes, or the
                first ESP setting that differs.
        """
        if not isinstance(state, Mapping) or state.get("kind") != STATE_KIND:
            raise ValueError(f"not an ESP optimiser state (kind {state.get('kind')!r})")
        if state.get("schema_version") != STATE_SCHEMA_VERSION:
            raise ValueError(f"unknown ESP optimiser schema_version {state['schema_version']!r}")
        names = [m.name for m in self.modules]
        if list(state["modules"]) != names:
            raise ValueError(f"ESP state evolves modules {state['modules']}, not {names}")
        arrays = state["arrays"]
        if not np.array_equal(np.asarray(arrays["fixed"]), self.fixed):
            raise ValueError("ESP state was saved with other fixed genes (the architecture's "
                             "hand-set genes changed)")
        group = {k[4:]: v for k, v in arrays.items() if k.startswith("esp/")}
        self.group.load_state_dict({**state["group"], "arrays": group})


def make_esp(arch: ArchitectureSpec, settings: ESPSpec, gmap: GenomeMap, source: Source,
             seed: np.random.SeedSequence, esp_class: type[ESP] = ESP) -> ESPOptimiser:
    """The ESP optimiser of a (single-stage) experiment's genome map."""
    modules = esp_modules(arch, gmap.layout)
    fixed = fixed_genes(gmap, arch, source, [m.name for m in modules])
    return ESPOptimiser(gmap.layout, fixed, modules, settings, seed, esp_class)
