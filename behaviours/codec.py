"""Module and generator configs as JSON types, and back.

Nested configurables (the generic module's ``generator``) become
``{"class": <registry name or "package.module:Class">, "config": {...}}``; a
:class:`~evosub.behaviours.Latch` becomes its fields. A module a preset built is
described by the preset's name and flat config (:func:`module_to_jsonable`), exactly the
form of a YAML architecture entry.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from evosub.behaviours.config import Configurable
from evosub.behaviours.generators import Generator
from evosub.behaviours.module import Module
from evosub.behaviours.presets import STOCK_MODULES, module_factory
from evosub.behaviours.registry import STOCK_GENERATORS


def to_jsonable(value: Any, where: str) -> Any:
    """Convert a config value to JSON types (tuples → lists, arrays → nested lists).

    Raises:
        TypeError: naming ``where`` when a value cannot be represented in JSON (code).
    """
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v, f"{where}.{k}") for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, Module):
        cls, config = module_to_jsonable(value)
        return {"class": cls, "config": config}
    if isinstance(value, Configurable):
        name = STOCK_GENERATORS.name_of(type(value))
        return {"class": name, "config": config_to_jsonable(value)}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return to_jsonable(dataclasses.asdict(value), where)
    raise TypeError(f"{where}: {type(value).__name__} is not JSON-serialisable")


def config_to_jsonable(obj: Configurable) -> dict[str, Any]:
    """``obj``'s constructor arguments as JSON types."""
    where = type(obj).__name__
    return {k: to_jsonable(v, f"{where}.{k}") for k, v in obj.get_config().items()}


def module_to_jsonable(module: Module) -> tuple[str, dict[str, Any]]:
    """``(class, config)`` that :func:`module_from_jsonable` rebuilds ``module`` from.

    A registered preset's module is its name and flat config; any other module is its
    class (``"module"`` or ``"package.module:Class"``) and its constructor arguments.
    """
    if module.made_by is not None:
        factory, config = module.made_by
        for name, entry in STOCK_MODULES.items():
            if entry is factory:
                return name, {k: to_jsonable(v, f"{name}.{k}") for k, v in config.items()}
    return STOCK_MODULES.name_of(type(module)), config_to_jsonable(module)


def module_from_jsonable(cls: str, config: Mapping[str, Any]) -> Module:
    """The module ``(class, config)`` describes (see :func:`module_to_jsonable`)."""
    return module_factory(cls)(**{k: from_jsonable(v) for k, v in config.items()})


def from_jsonable(value: Any) -> Any:
    """Inverse of :func:`to_jsonable` for nested configurables (latches stay mappings)."""
    if isinstance(value, dict):
        if set(value) == {"class", "config"} and isinstance(value["class"], str):
            name, config = value["class"], value["config"]
            if name in STOCK_MODULES:
                return module_from_jsonable(name, config)
            gen: type[Generator] = STOCK_GENERATORS.resolve(name)
            return gen(**{k: from_jsonable(v) for k, v in config.items()})
        return {k: from_jsonable(v) for k, v in value.items()}
    if isinstance(value, list):
        return [from_jsonable(v) for v in value]
    return value
