"""A wheel holds every subpackage: setuptools installs only the packages pyproject.toml lists
(the folders are mapped onto the ``evosub`` namespace by ``package-dir``), and an editable
install hides a missing one — ``evosub.worlds.tasks`` was missing, so ``pip install .`` gave an
``evosub`` that could not start."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_folder_is_listed_for_the_wheel():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {name: Path(folder) for name, folder in config["package-dir"].items()}
    expected = set()
    for name, folder in folders.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder)
            if any(part.startswith(".") or part == "__pycache__" for part in rel.parts):
                continue
            expected.add(".".join([name, *rel.parts]))
    missing = sorted(expected - set(config["packages"]))
    assert not missing, f"packages pyproject.toml does not list: {missing}"
