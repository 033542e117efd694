"""Named, read-only registries of stock parts, with user extensions by class path.

Modules, generators, tasks, selections, variation operators, aggregations,
optimisers and engines are all found by name in a :class:`Registry`. A name the
registry does not hold may be a user extension written ``"package.module:Name"``;
anything else is an :class:`UnknownNameError` error that lists the known names and
suggests the closest one. This is a stdlib-only leaf so every folder can use it.
"""

from __future__ import annotations

import difflib
import importlib
import os
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import Any, Generic, TypeVar

T = TypeVar("T")

ALLOW_ENV = "EVOSUB_ALLOW_MODULES"
"""Comma-separated top-level packages whose classes files may name (``--allow-module`` adds to
it; worker processes inherit it)."""
TRUSTED = ("evosub",)


def allowed_packages() -> set[str]:
    """The packages a ``"package.module:Name"`` in a file may come from: evosub's own, and the
    ones the user allowed (read when asked, so a flag set at start-up holds in every worker)."""
    return {*TRUSTED, *(p.strip() for p in os.environ.get(ALLOW_ENV, "").split(",") if p.strip())}


def allow_packages(packages: list[str]) -> None:
    """Allow user classes from ``packages`` for this process and the workers it starts."""
    current = sorted(allowed_packages() - set(TRUSTED))
    os.environ[ALLOW_ENV] = ",".join(dict.fromkeys([*current, *packages]))


def unknown_name_hint(name: str, known: list[str]) -> str:
    """``"did you mean 'x'? expected one of: a, b"`` — the tail of an unknown-name message."""
    close = difflib.get_close_matches(name, known, n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    return f"{hint}expected one of: {', '.join(known)}"


class UnknownNameError(LookupError):
    """A name no registry entry has; the message lists the known names."""

    def __init__(self, kind: str, name: str, known: list[str]) -> None:
        self.kind = kind
        self.name = name
        self.known = known
        close = difflib.get_close_matches(name, known, n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        listed = ", ".join(known)
        super().__init__(
            f"unknown {kind} {name!r} ({hint}expected one of: {listed}, or 'package.module:Name')"
        )

    def __str__(self) -> str:
        return str(self.args[0])


class Registry(Mapping[str, T], Generic[T]):
    """A read-only mapping from names to stock entries of one kind.

    Args:
        kind: what the entries are ("module", "task" …), used in messages.
        entries: the stock entries by name.
        base: when given, a user class found by class path must subclass it.
    """

    def __init__(self, kind: str, entries: Mapping[str, T], base: type | None = None) -> None:
        self.kind = kind
        self.base = base
        self._entries: Mapping[str, T] = MappingProxyType(dict(entries))

    def __getitem__(self, name: str) -> T:
        return self._entries[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {sorted(self._entries)})"

    def resolve(self, name: str) -> T:
        """The entry called ``name``, or the user object at ``"package.module:Name"``.

        Raises:
            UnknownNameError: neither a registered name nor a class path.
            ImportError: the class path does not import, or names nothing there.
            TypeError: the object found is not a subclass of ``base``.
        """
        if name in self._entries:
            entry = self._entries[name]
            return self._load(entry) if isinstance(entry, str) else entry
        return self._load(name)

    def _load(self, name: str) -> T:
        module_name, colon, qualname = name.partition(":")
        if not colon or not module_name or not qualname:
            raise UnknownNameError(self.kind, name, sorted(self._entries))
        package = module_name.split(".")[0]
        if package not in allowed_packages():  # checked before import: importing runs code
            raise ImportError(
                f"{self.kind} {name!r}: package {package!r} is not allowed to load code from a "
                f"file (expected a stock name, or allow it with --allow-module {package} or "
                f"{ALLOW_ENV}={package})")
        obj: Any = importlib.import_module(module_name)
        for part in qualname.split("."):
            try:
                obj = getattr(obj, part)
            except AttributeError:
                raise ImportError(
                    f"module {module_name!r} has no {qualname!r} ({self.kind} {name!r})"
                ) from None
        if self.base is not None and not (isinstance(obj, type) and issubclass(obj, self.base)):
            raise TypeError(f"{name!r} is not a {self.base.__name__} ({self.kind})")
        return obj  # type: ignore[no-any-return]

    def name_of(self, entry: object) -> str:
        """The registered name of ``entry``, else its ``"package.module:Name"`` path."""
        module = getattr(entry, "__module__", None)
        qualname = getattr(entry, "__qualname__", None)
        path = f"{module}:{qualname}"
        for name, value in self._entries.items():
            if value is entry or value == path:
                return name
        if module is None or qualname is None:
            raise TypeError(f"{entry!r} is neither a registered {self.kind} nor importable")
        return path
