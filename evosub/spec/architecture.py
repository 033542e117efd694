"""Architectures in YAML: modules, their activation networks, the inhibition links.

An architecture file (or the ``architecture:`` section of an experiment) names
its modules — stock ones by registry name, user classes as
``package.module:Class`` — with their constructor keywords, the inputs and
hand-set genes of their activation networks, their time slices, and the links
of the inhibition graph, each fixed (present or absent) or evolvable.
:func:`build_controller` turns it into an :class:`~evosub.arbitration.Controller`
for a body with the given sensor channels and actuators, checking that every
channel a module reads exists; every problem is a :class:`~evosub.spec.reader.SpecError`
at the offending key's line.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from evosub.arbitration import ChannelError, Controller
from evosub.behaviours import Module, build_module, module_factory
from evosub.errors import Source, SpecError, SpecValueError, check_counts
from evosub.registry import UnknownNameError, unknown_name_hint

LinkState = Literal["present", "absent", "evolvable"]


@dataclass(frozen=True)
class ActivationSpec:
    """A module's activation network: what it reads, and its hand-set genes.

    ``params`` are the weights (one per input component, then one for the
    previous activation if ``recurrent``) and the bias; without them the
    module's own suggested genes are used, and failing those all zeros
    (an activation of 0.5, i.e. inactive). ``evolve: false`` keeps the hand-set
    genes out of the genome: a flat controller that is the whole architecture
    (``inputs: []``, ``recurrent: false``, ``params: [10]``: always active) has
    nothing to gain from evolving when it may act.
    """

    inputs: tuple[str, ...] | None = None
    recurrent: bool = True
    params: tuple[float, ...] | None = None
    evolve: bool = True


@dataclass(frozen=True)
class ModuleSpec:
    """One behaviour module.

    ``pretrained`` is the learned state of an adaptive generator (what
    ``evosub pretrain`` writes, e.g. ``{weights: [...]}``): every episode
    starts from it instead of from scratch.
    """

    type: str
    name: str | None = None
    config: dict[str, Any] = field(default_factory=dict)
    activation: ActivationSpec = field(default_factory=ActivationSpec)
    time_slice: int | None = None
    pretrained: dict[str, Any] | None = None

    def __post_init__(self) -> None:
        check_counts(self, ("time_slice",))

    @property
    def label(self) -> str:
        return self.name or self.type.rpartition(":")[2].lower()


@dataclass(frozen=True)
class LinkEntry:
    """``from`` inhibits ``to`` (present), never (absent), or as its gene says (evolvable).

    ``initial`` is an evolvable link's hand-set value, used when the
    architecture runs without a genome; ``weight`` its strength in the
    weighted variant (negative inhibits, positive excites).
    """

    __spec_aliases__ = {"from": "source", "to": "target"}
    source: str
    target: str
    state: LinkState = "present"
    initial: bool = True
    weight: float = -1.0

    def __post_init__(self) -> None:
        if self.source == self.target:
            raise SpecValueError("target", "a module cannot inhibit itself (expected another "
                                           "module than from)")


@dataclass(frozen=True)
class ArchitectureSpec:
    """Modules in declaration order (the order breaks ties) and their links.

    ``other_links`` says what every pair not listed in ``links`` is: absent
    (the default) or evolvable.
    """

    modules: tuple[ModuleSpec, ...]
    links: tuple[LinkEntry, ...] = ()
    other_links: Literal["absent", "evolvable"] = "absent"
    weighted: bool = False

    def __post_init__(self) -> None:
        if not self.modules:
            raise SpecValueError("modules", "an architecture needs at least one module (expected "
                                            "a list of modules)")
        names = [m.label for m in self.modules]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise SpecValueError("modules", f"two modules are named {name!r} (expected "
                                                f"distinct names: set name: on one)")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(m.label for m in self.modules)

    def link_states(self) -> tuple[np.ndarray, np.ndarray]:
        """``(present (M, M) bool, evolvable (M, M) bool)``, ``[a, b]`` meaning a → b.

        Evolvable links are also marked present where their ``initial`` is true.
        """
        names = self.names
        m = len(names)
        evolvable = np.full((m, m), self.other_links == "evolvable") & ~np.eye(m, dtype=bool)
        present = np.zeros((m, m), dtype=bool)
        for link in self.links:
            a, b = names.index(link.source), names.index(link.target)
            evolvable[a, b] = link.state == "evolvable"
            present[a, b] = link.state == "present" or (link.state == "evolvable" and link.initial)
        return present, evolvable

    def weights(self) -> np.ndarray:
        """``(M, M)`` link strengths for the weighted variant (0 where absent)."""
        names = self.names
        out = np.zeros((len(names), len(names)))
        present, _ = self.link_states()
        for link in self.links:
            a, b = names.index(link.source), names.index(link.target)
            out[a, b] = link.weight if present[a, b] else 0.0
        return out


def check_architecture(spec: ArchitectureSpec, source: Source, path: tuple = ()) -> None:
    """Name-level checks: module types exist, links name declared modules."""
    for i, module in enumerate(spec.modules):
        try:
            module_factory(module.type)
        except (LookupError, ImportError, TypeError) as exc:
            message = exc.args[0] if exc.args else str(exc)
            raise source.error((*path, "modules", i, "type"), str(message)) from None
    names = spec.names
    for i, link in enumerate(spec.links):
        for key, end in (("from", link.source), ("to", link.target)):
            if end not in names:
                raise source.error(
                    (*path, "links", i, key),
                    f"link to unknown module {end!r} ({unknown_name_hint(end, list(names))})",
                )


def _build_module(spec: ModuleSpec, actuators: Sequence[str]) -> Module:
    kwargs: dict[str, Any] = dict(spec.config)
    kwargs["name"] = spec.label
    if spec.activation.inputs is not None:
        kwargs["activation_inputs"] = list(spec.activation.inputs)
    kwargs["recurrent"] = spec.activation.recurrent
    if spec.time_slice is not None:
        kwargs["time_slice"] = spec.time_slice
    if spec.type == "recharge" and "drives" not in kwargs:
        kwargs["drives"] = list(actuators)  # "freezes every motor": all the body has
    return build_module(spec.type, **kwargs)


CONFIG_ERRORS = (TypeError, ValueError, KeyError, AttributeError, IndexError, OverflowError,
                 ImportError)
"""What a module's or generator's constructor raises on a bad ``config`` value: the config is
free-form data handed to Python classes, so each class checks its own parameters."""


def _checked_module(
    spec: ModuleSpec, actuators: Sequence[str], source: Source, where: tuple
) -> Module:
    """Build one module, and list its generator's genes, with any constructor's complaint about
    its config reported at the module's line — never a traceback, and before any evaluation."""
    try:
        module = _build_module(spec, actuators)
        module.generator.gene_spec()  # gene ranges from the config (a CTRNN's tau_range …)
    except ChannelError as exc:
        raise source.error(where, str(exc)) from None
    except MemoryError as exc:  # a count in range whose networks no machine holds
        raise source.error((*where, "config") if spec.config else where,
                           f"bad value: the module's networks do not fit in memory: {exc} "
                           "(expected sizes such as n_hidden this machine can hold)") from None
    except UnknownNameError as exc:  # a generator class no registry has (a LookupError)
        raise source.error((*where, "config") if spec.config else where, str(exc)) from None
    except CONFIG_ERRORS as exc:
        detail = f"unknown name {exc}" if isinstance(exc, KeyError) else str(exc)
        kind = "bad value" if isinstance(exc, ValueError | OverflowError) else "bad module config"
        if "expected" not in detail:  # the constructor said what it wanted, or this does
            detail += f" (expected the parameters module type {spec.type!r} documents, in range)"
        raise source.error((*where, "config") if spec.config else where,
                           f"{kind}: {detail}") from None
    return module


def build_controller(
    spec: ArchitectureSpec,
    sensors: Mapping[str, int],
    actuators: Sequence[str],
    source: Source,
    path: tuple = (),
) -> Controller:
    """The controller for a body with ``sensors`` (name → width) and ``actuators``.

    Hand-set activation genes and the present links are installed; a batch
    of any size can then be reset and stepped.
    """
    check_architecture(spec, source, path)
    modules = []
    for i, module_spec in enumerate(spec.modules):
        where = (*path, "modules", i)
        module = _checked_module(module_spec, actuators, source, where)
        _install_params(module, module_spec, source, where)
        if module_spec.pretrained is not None:
            keys = module.generator.state_keys
            for key in module_spec.pretrained:
                if keys is not None and key not in keys:
                    raise source.error((*where, "pretrained", key),
                                       f"unknown key (expected one of: {', '.join(keys)})")
            try:
                module.generator.import_state(
                    {k: np.asarray(v, dtype=float) for k, v in module_spec.pretrained.items()}
                )
            except (KeyError, ValueError, TypeError, NotImplementedError) as exc:
                message = (f"cannot load this state: {exc} (expected the arrays this module's "
                           "generator exports: `evosub pretrain` prints them)")
                raise source.error((*where, "pretrained"), message) from None
        modules.append(module)
    present, _ = spec.link_states()
    links = spec.weights() if spec.weighted else present
    try:
        return Controller(
            modules, links, sensors=sensors, resources=tuple(actuators), weighted=spec.weighted
        )
    except ChannelError as exc:
        index = spec.names.index(exc.module)
        raise source.error((*path, "modules", index), str(exc)) from None
    except ValueError as exc:
        raise source.error((*path, "modules"), str(exc)) from None


def _install_params(module: Module, spec: ModuleSpec, source: Source, where: tuple) -> None:
    params = spec.activation.params
    if params is None:
        suggested = module.suggested_activation_params()
        if suggested is None:
            return
        values = np.asarray(suggested, dtype=float)
        if values.size != module.n_params:
            return  # suggestions are for the default inputs; custom inputs start at zero
    else:
        values = np.asarray(params, dtype=float)
        if values.size != module.n_params:
            raise source.error(
                (*where, "activation", "params"),
                f"got {values.size} values (expected {module.n_params}: one weight per input "
                "component"
                f"{', one for the previous activation' if spec.activation.recurrent else ''}"
                ", then the bias)",
            )
    module.set_params(values)


__all__ = [
    "ActivationSpec",
    "ArchitectureSpec",
    "LinkEntry",
    "ModuleSpec",
    "SpecError",
    "build_controller",
    "check_architecture",
]
