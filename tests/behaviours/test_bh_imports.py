"""The runtime imports with pybullet unavailable and pulls in no heavy dependencies."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

CODE = """
import sys
sys.modules['pybullet'] = None
import evosub.behaviours, evosub.arbitration
heavy = [m for m in ('matplotlib', 'yaml', 'ray') if m in sys.modules]
assert not heavy, heavy
assert sys.modules['pybullet'] is None  # still the blocker: nobody imported the real one
print('ok')
"""


def test_import_without_pybullet():
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


# --- import structure of behaviours/ and arbitration/ (issue 9 item 3) --------------------

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = {"behaviours": "evosub.behaviours", "arbitration": "evosub.arbitration"}
ALLOWED = {"numpy", "networkx", "evosub.errors", "evosub.registry"}
ALLOWED_ROOTS = {"evosub.genomes"}  # behaviours may use genomes (docs/architecture.md, "Folders")


def _modules() -> dict[str, Path]:
    out = {}
    for folder, package in PACKAGES.items():
        for path in sorted((ROOT / folder).glob("*.py")):
            name = package if path.stem == "__init__" else f"{package}.{path.stem}"
            out[name] = path
    return out


def _imports(path: Path) -> tuple[list[str], list[str]]:
    """(top-level imported module names, names imported inside functions/classes)."""
    tree = ast.parse(path.read_text())
    top, nested = [], []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""])
            (top if node in tree.body else nested).extend(names)
    return top, nested


def test_no_import_inside_functions_and_only_allowed_dependencies():
    stdlib = sys.stdlib_module_names
    for name, path in _modules().items():
        top, nested = _imports(path)
        assert not nested, f"{name} imports inside a function or class: {nested}"
        for imported in top:
            root = imported.split(".")[0]
            ok = (root in stdlib or root == "__future__" or imported in ALLOWED
                  or root in ALLOWED or imported.startswith("evosub.behaviours")
                  or any(imported.startswith(a) for a in ALLOWED_ROOTS)
                  or (name.startswith("evosub.arbitration")
                      and imported.startswith("evosub.arbitration")))
            assert ok, f"{name} imports {imported}"
        if name.startswith("evosub.behaviours"):
            assert not any(i.startswith("evosub.arbitration") for i in top), name


def test_no_file_level_import_cycle():
    mods = _modules()
    graph = {}
    for name, path in mods.items():
        top, _ = _imports(path)
        # ``from evosub.behaviours import X`` depends on the package __init__
        graph[name] = {i for i in top if i in mods and i != name}
    seen: dict[str, int] = {}

    def visit(node: str, stack: list[str]) -> None:
        seen[node] = 1
        for dep in sorted(graph[node]):
            assert seen.get(dep) != 1, f"import cycle: {' -> '.join([*stack, node, dep])}"
            if dep not in seen:
                visit(dep, [*stack, node])
        seen[node] = 2

    for name in sorted(graph):
        if name not in seen:
            visit(name, [])


@pytest.mark.parametrize("name", sorted(_modules()))
def test_every_module_imports_first_in_a_fresh_interpreter(name: str):
    out = subprocess.run([sys.executable, "-c", f"import {name}"], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
