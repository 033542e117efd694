"""Stock files by name: scenes, robot models and experiments shipped inside the package.

Every command takes a stock name where it takes a file (``evosub replay recharge``); this is
the one place that turns a name into a path, and says which names exist — with the closest one
suggested — when it does not.
"""

from __future__ import annotations

import difflib
from importlib import resources
from pathlib import Path
from typing import NoReturn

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


def unknown_anything(name: str, kinds: tuple[str, ...], also: str = "") -> str:
    """The message for a command-line name that is no file and no stock file of ``kinds``:
    the closest stock name of any of them first, then every kind's names. ``also`` names
    what else the command would have taken (``"a run folder"``)."""
    known = {n: kind for kind in kinds for n in stock_names(kind)}
    close = difflib.get_close_matches(name, list(known), n=1)
    hint = f"did you mean {close[0]!r} (a stock {known[close[0]]})? " if close else ""
    listed = "; ".join(f"stock {kind}s: {', '.join(stock_names(kind))}" for kind in kinds)
    what = " or ".join(["no such file", *([also] if also else []), "stock name"])
    return f"{what} ({hint}{listed})"


def run_folder_or_experiment(name_or_path: str) -> str:
    """``"run"`` for a folder, ``"experiment"`` for a file or stock experiment name; anything
    else is one line naming what the command takes (``replay``, ``graph``, ``export``).

    Raises:
        SpecError: neither a folder, nor a file, nor a stock experiment.
    """
    path = Path(name_or_path)
    if path.is_dir():
        return "run"
    if path.is_file() or stock_path("experiment", name_or_path) is not None:
        return "experiment"
    if path.suffix in (".yaml", ".yml"):
        return "experiment"  # the reader says the file does not exist, as for every command
    if len(path.parts) > 1:  # a path, not a name: a run folder that is not there
        _missing_folder(name_or_path)
    raise SpecError(name_or_path, 0, "", unknown_anything(name_or_path, ("experiment",),
                                                          "run folder"))


def _missing_folder(name: str) -> NoReturn:
    parent = Path(name).parent
    runs = sorted(p.name for p in parent.iterdir() if p.is_dir()) if parent.is_dir() else []
    close = difflib.get_close_matches(Path(name).name, runs, n=1)
    hint = f" (did you mean {str(parent / close[0])!r}?)" if close else ""
    raise SpecError(name, 0, "", f"no such run folder{hint}: expected a run folder written by "
                                 "evosub evolve --out DIR, an experiment file or a stock "
                                 "experiment name")
