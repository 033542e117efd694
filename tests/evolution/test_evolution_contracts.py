"""Package contracts: what genomes/ and evolution/ may import, and no global RNG anywhere."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# evosub.errors and evosub.registry are stdlib-only leaves (checked below, transitively).
LEAVES = ("evosub.errors", "evosub.registry", "evosub.files")  # the stdlib-only leaves
ALLOWED = {
    "genomes": {"numpy", *LEAVES},
    "evolution": {"numpy", "evosub.genomes", *LEAVES},
}
HEAVY = {"pybullet", "yaml", "matplotlib", "networkx", "numba", "ray", "rclpy"}
# numpy.random names that do not use hidden global state.
SAFE_RANDOM = {
    "Generator", "SeedSequence", "BitGenerator", "default_rng",
    "PCG64", "PCG64DXSM", "MT19937", "Philox", "SFC64",
}


def _sources(package: str) -> list[Path]:
    files = sorted((ROOT / package).rglob("*.py"))
    assert files, package
    return files


def _imports(tree: ast.AST) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module)
    return out


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_only_numpy_stdlib_and_allowed_siblings_are_imported(package: str) -> None:
    for path in _sources(package):
        for name in _imports(ast.parse(path.read_text())):
            top = name.split(".")[0]
            ok = (
                top in sys.stdlib_module_names
                or top == "numpy"
                or any(name == a or name.startswith(a + ".") for a in ALLOWED[package])
            )
            assert ok, f"{path.relative_to(ROOT)} imports {name}"


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_no_global_numpy_random_state(package: str) -> None:
    for path in _sources(package):
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Attribute)
                and node.value.attr == "random"
                and isinstance(node.value.value, ast.Name)
                and node.value.value.id in {"np", "numpy"}
            ):
                where = path.relative_to(ROOT)
                assert node.attr in SAFE_RANDOM, f"{where} uses np.random.{node.attr}"


def test_importing_the_packages_loads_nothing_heavy() -> None:
    code = (
        "import sys, evosub.evolution, evosub.genomes; "
        "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert not HEAVY & set(out), sorted(HEAVY & set(out))
