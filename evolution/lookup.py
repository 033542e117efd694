"""Finding an operator, scheme or optimiser by name in a registry, as a settings error.

:meth:`evosub.registry.Registry.resolve` lists the known names and suggests the closest; this
turns its errors (and those of a ``"package.module:Name"`` that does not import) into the
:class:`ValueError` every optimiser setting raises, so a spec reader reports any bad name at its
key the same way.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from evosub.registry import Registry, UnknownNameError

T = TypeVar("T")


def lookup(registry: Registry[T], name: str, prefix: str = "") -> T:
    """``registry.resolve(name)``, with every failure a :class:`ValueError`.

    Args:
        registry: Where to look.
        name: A registered name or ``"package.module:Name"``.
        prefix: Put before the message, e.g. ``"mutation #2: "``.

    Raises:
        ValueError: the name is unknown (the message lists the known ones), or its class path
            does not import or names the wrong kind of object.
    """
    try:
        return registry.resolve(name)
    except (UnknownNameError, ImportError, TypeError) as exc:
        raise ValueError(f"{prefix}{exc}") from exc


def number_params(func: Callable[..., Any], params: Mapping[str, Any], what: str) -> None:
    """Parameters annotated ``int`` or ``float`` hold numbers (``rate: lots`` is refused here,
    saying what belongs, rather than as Python's ``could not convert string to float``)."""
    signature = inspect.signature(func).parameters
    for name, value in params.items():
        if name not in signature:
            continue
        annotation = str(signature[name].annotation)
        if annotation == "int" and (isinstance(value, bool) or not isinstance(value, int)):
            raise ValueError(f"{what}: {name} is {value!r} (expected an integer)")
        if annotation == "float" and (isinstance(value, bool)
                                      or not isinstance(value, int | float)):
            raise ValueError(f"{what}: {name} is {value!r} (expected a number)")
