"""Finding an operator, scheme or optimiser by name in a registry, as a settings error.

:meth:`evosub.registry.Registry.resolve` lists the known names and suggests the closest; this
turns its errors (and those of a ``"package.module:Name"`` that does not import) into the
:class:`ValueError` every optimiser setting raises, so a spec reader reports any bad name at its
key the same way.
"""

from __future__ import annotations

from typing import TypeVar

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
