"""Finding an operator, scheme or optimiser by name in a registry, as a settings error.

:meth:`evosub.registry.Registry.resolve` lists the known names and suggests the closest; this
turns its errors (and those of a ``"package.module:Name"`` that does not import) into the
:class:`ValueError` every optimiser setting raises, so a spec reader reports any bad name at its
key the same way.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from evosub.errors import check_keyword_types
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
    if not isinstance(name, str):  # a mapping or a number where the name belongs
        raise ValueError(f"{prefix}got {name!r} (expected a name: one of "
                         f"{', '.join(sorted(registry))})")
    try:
        return registry.resolve(name)
    except (UnknownNameError, ImportError, TypeError) as exc:
        raise ValueError(f"{prefix}{exc}") from exc


def number_params(func: Callable[..., Any], params: Mapping[str, Any], what: str) -> None:
    """Parameters annotated ``int``, ``float`` or ``bool`` hold one (``rate: lots`` is refused
    here, saying what belongs, rather than as Python's ``could not convert string to float``):
    :func:`evosub.errors.check_keyword_types`, as the :class:`ValueError` settings raise."""
    try:
        check_keyword_types(func, params, what)
    except TypeError as exc:
        raise ValueError(str(exc)) from None
