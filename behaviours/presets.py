"""The stock modules of the evolution-and-learning chapter §1.5.1 as presets of the generic
:class:`Module`.

A preset is data: the generator (a :data:`~evosub.behaviours.registry.STOCK_GENERATORS`
name), what the activation network reads, the latch, defaults and hand-set genes. Calling
it with keyword config builds the module; the config is flat, as in the YAML architecture
files (``{type: identify, config: {near: 0.8, probe_steps: 6}}``): every keyword of the
generator, the module's own (``name``, ``activation_inputs``, ``time_slice``,
``recurrent``, ``activation_params``, ``channel_widths``) and the latch options the preset
exposes. The module remembers ``(preset, resolved config)`` in ``made_by``, which is what
a controller's JSON stores, so a saved module is rebuilt by the same preset.
"""

from __future__ import annotations

import difflib
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from evosub.behaviours.generators import Generator
from evosub.behaviours.latch import Latch
from evosub.behaviours.module import Module
from evosub.behaviours.registry import STOCK_GENERATORS, generator_class
from evosub.errors import check_keyword_types
from evosub.registry import Registry

MODULE_KEYS = (
    "name",
    "activation_inputs",
    "time_slice",
    "recurrent",
    "activation_params",
    "channel_widths",
)
"""Keywords every preset passes to :class:`Module` itself."""


def generator_keywords(cls: type) -> dict[str, Any]:
    """A generator class's keyword parameters and defaults (``inspect.Parameter.empty``)."""
    params = inspect.signature(cls.__init__).parameters.values()  # type: ignore[misc]
    return {p.name: p.default for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY}


@dataclass(frozen=True)
class Preset:
    """A stock module as data; call it with keyword config to build the :class:`Module`.

    Attributes:
        name: Registry and default module name.
        generator: The generator's registry name.
        activation_inputs: What the activation network reads by default.
        suggested: Hand-set activation genes for those inputs (see
            :meth:`suggested_activation_params`).
        defaults: Generator keywords whose preset default differs from the generator's.
        latch: The module's :class:`Latch`, if any.
        latch_options: The latch fields a user may set (as flat config keys).
        variant: ``(flag, generator)``: a bool keyword that, when true, swaps in another
            generator (wander's ``adaptive``). Keywords of the generator not chosen are
            accepted and ignored, so one config can name both.
    """

    name: str
    generator: str
    activation_inputs: tuple[str, ...]
    suggested: tuple[float, ...]
    defaults: Mapping[str, Any] = field(default_factory=dict)
    latch: Latch | None = None
    latch_options: tuple[str, ...] = ()
    variant: tuple[str, str] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "defaults", MappingProxyType(dict(self.defaults)))
        if self.latch is None and self.latch_options:
            raise ValueError(f"preset {self.name!r}: latch options without a latch")

    @property
    def generators(self) -> tuple[str, ...]:
        """The generator names the preset may build (two with a variant)."""
        return (self.generator,) if self.variant is None else (self.generator, self.variant[1])

    def parameters(self) -> tuple[str, ...]:
        """Every keyword the preset accepts."""
        names: list[str] = [] if self.variant is None else [self.variant[0]]
        for gen in self.generators:
            names += generator_keywords(STOCK_GENERATORS[gen])
        return tuple(dict.fromkeys((*names, *self.latch_options, *MODULE_KEYS)))

    def suggested_activation_params(self) -> np.ndarray:
        """Hand-set genes for the default activation inputs (weights, recurrent, bias)."""
        return np.array(self.suggested, dtype=float)

    def __call__(self, **config: Any) -> Module:
        """Build the module.

        Raises:
            TypeError: a keyword the preset does not take (the message lists them).
        """
        known = self.parameters()
        for key in config:
            if key not in known:
                close = difflib.get_close_matches(key, known, n=1)
                hint = f"did you mean {close[0]!r}? " if close else ""
                raise TypeError(
                    f"{self.name} has no parameter {key!r} ({hint}parameters: {', '.join(known)})"
                )
        resolved: dict[str, Any] = {}
        gen_name = self.generator
        if self.variant is not None:
            flag, other = self.variant
            resolved[flag] = bool(config.get(flag, False))
            gen_name = other if resolved[flag] else self.generator
        gen_cls = generator_class(gen_name)
        gen_kwargs = {
            k: config[k] if k in config else self.defaults.get(k, default)
            for k, default in generator_keywords(gen_cls).items()
        }
        gen_kwargs = {k: v for k, v in gen_kwargs.items() if v is not inspect.Parameter.empty}
        check_keyword_types(gen_cls, gen_kwargs, self.name)
        resolved.update(gen_kwargs)
        latch = None
        if self.latch is not None:
            latch = self.latch.with_options(
                **{k: config[k] for k in self.latch_options if k in config}
            )
            resolved.update({k: getattr(latch, k) for k in self.latch_options})
        inputs = config.get("activation_inputs")
        module = Module(
            generator=gen_cls(**gen_kwargs),
            name=config.get("name") or self.name,
            activation_inputs=self.activation_inputs if inputs is None else inputs,
            time_slice=config.get("time_slice"),
            recurrent=config.get("recurrent", True),
            activation_params=config.get("activation_params"),
            channel_widths=config.get("channel_widths"),
            latch=latch,
        )
        resolved.update(
            name=module.name,
            activation_inputs=inputs,
            time_slice=config.get("time_slice"),
            recurrent=bool(config.get("recurrent", True)),
            channel_widths=config.get("channel_widths"),
        )
        module.made_by = (self, resolved)
        return module


WANDER = Preset(
    "wander",
    "straight",
    ("ir",),
    # always mildly active (0.88): the fallback behaviour
    suggested=(0.0,) * 8 + (0.0, 2.0),
    variant=("adaptive", "adaptive_wander"),
)
"""Moves the robot around: scripted straight motion, or (``adaptive``) a network that
learns during life to go straight and fast."""

FOLLOW_LIGHT = Preset(
    "follow_light",
    "light_follower",
    ("light", "battery"),
    # active when the battery is below about 0.4
    suggested=(0.0,) * 8 + (-10.0, 0.0, 4.0),
)
"""Goes toward the light (above the charger)."""

RECHARGE = Preset(
    "recharge",
    "freeze",
    ("ir[0:6]", "battery", "floor"),
    # active on the charger when the battery is below about 0.7
    suggested=(0.0,) * 6 + (-8.0, 8.0, 0.0, -2.5),
    defaults={"inputs": ("battery", "floor")},
    latch=Latch("charging", exclusive=True),
    latch_options=("full", "latch", "latch_level", "exclusive"),
)
"""Freezes every motor until the battery reads full: once it has had control on the
charger it is locked until ``battery >= full`` — nothing inhibits it and it keeps every
motor (the evolution-and-learning chapter §1.5.1: "freezes every motor activity until the battery
charge indicator is
on the full zone"; a recharge started is finished)."""

AVOID = Preset(
    "avoid",
    "avoid_learner",
    ("ir",),
    # active when the front IR sum exceeds about 0.3
    suggested=(6.0,) * 6 + (0.0, 0.0, 0.0, -2.0),
)
"""Obstacle avoidance that learns during life (:class:`~evosub.behaviours.AvoidLearner`)."""

IDENTIFY = Preset(
    "identify",
    "identify_learner",
    ("ir", "barrier"),
    # active when something is in front and nothing is held
    suggested=(6.0,) * 6 + (0.0, 0.0, -8.0, 0.0, -1.5),
    latch=Latch("busy", idle_when_done=True),
    latch_options=("idle_when_done", "latch", "latch_level"),
)
"""Tells graspable objects from walls by exploring them; emits ``identify.object_class``.
Latched while probing, idle once the object in front is explored, so it hands over to
grasp / avoid instead of probing the same object forever."""

GRASP = Preset(
    "grasp",
    "grasp_fsm",
    ("ir[0:6]", "barrier", "identify.object_class"),
    # active on graspable evidence while the barrier is off
    suggested=(0.0,) * 6 + (-8.0, 10.0, 0.0, 0.0, -6.0),
    latch=Latch("busy", idle_when_done=True),
    latch_options=("latch", "latch_level"),
)
"""Picks up a graspable object (identify says so, barrier off). Latched while grasping;
idle after a failed attempt until the thing in front is gone."""

RELEASE = Preset(
    "release",
    "release_fsm",
    ("ir[0:6]", "barrier", "gripper_state", "identify.object_class"),
    # active on wall evidence while holding (barrier + fingers)
    suggested=(0.0,) * 6 + (4.0, 0.0, 4.0, 0.0, 8.0, 0.0, -12.5),
    latch=Latch("busy"),
    latch_options=("latch", "latch_level"),
)
"""Drops a held object at a wall (identify says wall, fingers closed, barrier on)."""

STOCK_MODULES: Registry[Callable[..., Module]] = Registry(
    "module",
    {
        "wander": WANDER,
        "follow_light": FOLLOW_LIGHT,
        "recharge": RECHARGE,
        "avoid": AVOID,
        "identify": IDENTIFY,
        "grasp": GRASP,
        "release": RELEASE,
        "module": Module,
    },
)
"""The seven stock modules of the evolution-and-learning chapter §1.5.1, plus the generic
``module`` (any generator)."""


def module_factory(name: str) -> Callable[..., Module]:
    """A stock preset (or ``module``) by name; a user :class:`Module` subclass or
    :class:`Preset` by ``"package.module:Name"``.

    Raises:
        evosub.registry.UnknownNameError: unknown name (the message lists the known ones).
        ImportError: the class path cannot be imported.
        TypeError: what the path names is neither a Module subclass nor a Preset.
    """
    obj = STOCK_MODULES.resolve(name)
    if isinstance(obj, Preset) or (isinstance(obj, type) and issubclass(obj, Module)):
        return obj
    raise TypeError(f"{name!r} is neither a Module subclass nor a Preset")


def build_module(type_name: str, /, **config: Any) -> Module:
    """A module by registry name or class path, from keyword config.

    A nested ``generator`` config ``{"class": ..., "config": {...}}`` is built too, so the
    generic ``module`` can be declared entirely in data.
    """
    gen = config.get("generator")
    if gen is not None and not isinstance(gen, Mapping | Generator):
        raise TypeError(f"generator must be a mapping {{class: …, config: {{…}}}}, got {gen!r}")
    if isinstance(gen, Mapping):
        unknown = sorted(set(gen) - {"class", "config"})
        if unknown or "class" not in gen:
            raise TypeError(f"generator needs 'class' and may have 'config', got keys "
                            f"{sorted(gen)}")
        gen_config = gen.get("config", {})
        if not isinstance(gen_config, Mapping):
            raise TypeError(f"generator config must be a mapping, got {gen_config!r}")
        cls = generator_class(gen["class"])
        check_keyword_types(cls, gen_config, f"generator {gen['class']}")
        config = {**config, "generator": cls(**gen_config),
                  **_assumed_widths(config.get("channel_widths"),
                                    gen_config.get("channel_widths"))}
    return module_factory(type_name)(**config)


def _assumed_widths(module: Any, generator: Any) -> dict[str, Any]:
    """The generator's ``channel_widths`` made the module's too, so the controller's check of
    assumed against real widths covers what the generator reads: a generator sized for a
    camera of 0 or 7 sectors in a world whose camera has 5 is refused when the controller is
    built, not a shape error in every evaluation."""
    if not isinstance(generator, Mapping) or not generator:
        return {}
    mine = dict(module) if isinstance(module, Mapping) else {}
    for name, width in generator.items():
        if name in mine and mine[name] != width:
            raise ValueError(f"the generator assumes channel {name!r} has width {width}, the "
                             f"module {mine[name]} (expected the same width in both)")
    return {"channel_widths": {**generator, **mine}}
