"""Stock files by name: scenes, robot models and experiments shipped inside the package.

Every command takes a stock name where it takes a file (``evosub replay recharge``); this is
the one place that turns a name into a path, and says which names exist — with the closest one
suggested — when it does not.
"""

from __future__ import annotations

import difflib
from importlib import resources
from pathlib import Path

from evosub.errors import SpecError

PACKAGES = {
    "scene": "evosub.worlds.scenes",
    "robot model": "evosub.robots.models",
    "experiment": "evosub.experiments",
}


def stock_names(kind: str) -> list[str]:
    """The names of the stock files of ``kind`` (a key of :data:`PACKAGES`)."""
    root = resources.files(PACKAGES[kind])
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".yaml"))


def is_file_reference(name_or_path: str | Path) -> bool:
    """Whether ``name_or_path`` names a file (a YAML suffix, or something that exists)."""
    path = Path(name_or_path)
    return path.suffix in (".yaml", ".yml") or path.exists()


def stock_path(kind: str, name: str) -> Path | None:
    """The stock file ``name`` of ``kind``, or ``None`` if there is none."""
    candidate = resources.files(PACKAGES[kind]).joinpath(f"{name}.yaml")
    return Path(str(candidate)) if candidate.is_file() else None


def unknown_stock(kind: str, name: str) -> str:
    """The message for a stock name that does not exist: the known ones, the closest first."""
    known = stock_names(kind)
    close = difflib.get_close_matches(name, known, n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    return f"no stock {kind} {name!r} ({hint}stock {kind}s: {', '.join(known)})"


def find(kind: str, name_or_path: str | Path) -> Path:
    """A stock file by name, or the given path if it names a file.

    Raises:
        SpecError: for a name that is neither a file nor a stock file (no line: the name came
            from the command line).
    """
    if is_file_reference(name_or_path):
        return Path(name_or_path)
    path = stock_path(kind, str(name_or_path))
    if path is None:
        raise SpecError(str(name_or_path), 0, "", unknown_stock(kind, str(name_or_path)))
    return path
