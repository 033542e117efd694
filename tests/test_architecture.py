"""The house: imports point one way, folder to folder, and every module imports on its own.

The layout (docs/architecture.md) is a promise a refactoring can silently break: a runtime
package that starts importing pybullet, a cycle held off by an import moved into a function.
These tests read every file's imports (statically, top level and inside functions alike) and
import every module first in a fresh interpreter.
"""

from __future__ import annotations

import ast
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# import name prefix -> the folder it lives in
FOLDERS = {
    "evosub.errors": "leaves", "evosub.registry": "leaves", "evosub.files": "leaves",
    "evosub.faults": "leaves", "evosub.pipes": "leaves", "evosub.numba_cache": "leaves",
    "evosub.genomes": "genomes", "evosub.behaviours": "behaviours",
    "evosub.arbitration": "arbitration", "evosub.evolution": "evolution",
    "evosub.robots": "robots", "evosub.worlds": "worlds", "evosub.spec": "spec",
    "evosub.plots": "plots", "evosub.run": "run", "evosub.commands": "commands",
    "evosub.adapters": "adapters", "evosub.cli": "cli", "evosub.accel": "accel",
}
SOURCES = {
    "leaves": ["evosub/errors.py", "evosub/registry.py", "evosub/files.py",
               "evosub/faults.py", "evosub/pipes.py", "evosub/numba_cache.py"],
    "genomes": ["genomes"], "behaviours": ["behaviours"], "arbitration": ["arbitration"],
    "evolution": ["evolution"], "robots": ["robots"], "worlds": ["worlds"],
    "spec": ["evosub/spec"], "plots": ["evosub/plots"], "run": ["evosub/run"],
    "commands": ["evosub/commands"], "adapters": ["evosub/adapters"], "cli": ["evosub/cli.py"],
    "accel": ["accel"],
}
RUNTIME = {"leaves", "genomes", "behaviours", "arbitration", "evolution"}
# What each folder may import, of evosub's folders and of the heavy third-party libraries.
MAY_IMPORT = {
    "leaves": set(),
    "genomes": {"leaves", "numpy"},
    "behaviours": {"leaves", "genomes", "numpy"},
    "arbitration": {"leaves", "genomes", "behaviours", "numpy", "networkx"},
    "evolution": {"leaves", "genomes", "numpy"},
    "robots": {"leaves", "numpy", "pybullet"},
    "worlds": {"leaves", "robots", "numpy", "pybullet", "numba", "imageio"},
    "spec": RUNTIME | {"robots", "worlds", "numpy", "yaml"},
    "plots": RUNTIME | {"robots", "worlds", "numpy", "networkx", "matplotlib", "imageio"},
    # The compiled control step: the one place outside worlds/ that numba is imported.
    "accel": RUNTIME | {"numpy", "numba"},
    "run": RUNTIME | {"robots", "worlds", "spec", "plots", "accel", "numpy"},
    "commands": RUNTIME | {"robots", "worlds", "spec", "plots", "run", "numpy", "yaml",
                           "pybullet", "tqdm"},
    # Each adapter is the one place its library is imported (docs/architecture.md).
    "adapters": RUNTIME | {"robots", "worlds", "spec", "plots", "run", "numpy", "gymnasium",
                           "pettingzoo", "py_trees", "rclpy", "ray"},
    "cli": RUNTIME | {"root", "spec", "plots", "commands", "adapters", "numpy"},
}
# Files over ~400 lines are a sign to split (one concept per module); these two still wait.
SPLIT_SIGN = 400
NOT_YET_SPLIT = {"evosub/spec/reader.py", "worlds/scene.py"}
THIRD_PARTY = {"numpy", "networkx", "pybullet", "numba", "yaml", "matplotlib", "imageio",
               "ray", "rclpy", "gymnasium", "pettingzoo", "py_trees", "tqdm"}


def _files(folder: str) -> list[Path]:
    out: list[Path] = []
    for entry in SOURCES[folder]:
        path = ROOT / entry
        out += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return out


def _imports(path: Path) -> list[tuple[int, str, bool]]:
    """``(line, module, inside a function)`` of every import statement in ``path``."""
    tree = ast.parse(path.read_text())
    inner = {id(n) for f in ast.walk(tree) if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)
             for n in ast.walk(f) if isinstance(n, ast.Import | ast.ImportFrom)}
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name, id(node) in inner) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.lineno, node.module, id(node) in inner))
    return out


def _folder_of(module: str) -> str | None:
    if module == "evosub":
        return "root"  # the package itself: its version, its lazy load_world
    for prefix in sorted(FOLDERS, key=len, reverse=True):
        if module == prefix or module.startswith(prefix + "."):
            return FOLDERS[prefix]
    top = module.split(".")[0]
    return top if top in THIRD_PARTY else None


@pytest.mark.parametrize("folder", sorted(SOURCES))
def test_imports_point_one_way(folder):
    allowed = MAY_IMPORT[folder] | {folder}
    for path in _files(folder):
        for line, module, _ in _imports(path):
            target = _folder_of(module)
            if target is None:
                assert module.split(".")[0] != "evosub", f"{path}:{line} imports {module}"
                continue
            assert target in allowed, (
                f"{path.relative_to(ROOT)}:{line}: {folder} must not import {module} ({target})"
            )


def test_no_import_hides_inside_a_function_but_the_cli_s_lazy_commands():
    for folder in SOURCES:
        for path in _files(folder):
            if path == ROOT / "evosub" / "cli.py":
                continue  # each command loads its own machinery: `evosub --help` stays light
            inner = [(line, m) for line, m, inside in _imports(path) if inside]
            assert not inner, f"{path.relative_to(ROOT)}: imports inside functions {inner}"


def test_no_source_file_grows_past_the_split_sign():
    files = {str(p.relative_to(ROOT)): len(p.read_text().splitlines())
             for folder in SOURCES for p in _files(folder)}
    assert NOT_YET_SPLIT <= files.keys()  # a file split since: drop it from the list
    over = {f: n for f, n in files.items() if n > SPLIT_SIGN and f not in NOT_YET_SPLIT}
    assert not over, f"over {SPLIT_SIGN} lines, split along a seam: {over}"


def test_every_module_imports_first_in_a_fresh_interpreter():
    """A cycle between files shows as an ImportError when the wrong one is imported first."""
    modules = []
    for path in sorted({p for folder in SOURCES for p in _files(folder)}):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        name = ".".join(parts if parts[0] == "evosub" else ["evosub", *parts])
        modules.append(name)
    script = textwrap.dedent(
        """
        import os, sys, importlib
        # third-party libraries load once, in the parent; each child imports evosub afresh
        for lib in ("numpy", "yaml", "networkx", "matplotlib.pyplot", "imageio.v3", "pybullet",
                    "gymnasium", "pettingzoo", "py_trees", "rclpy", "geometry_msgs.msg",
                    "std_msgs.msg", "ray", "numba"):  # the adapters' and accel's: seconds each
            importlib.import_module(lib)
        failed = []
        for name in sys.argv[1:]:
            pid = os.fork()
            if pid == 0:
                try:
                    importlib.import_module(name)
                except BaseException as exc:
                    print(f"{name}: {type(exc).__name__}: {exc}", flush=True)
                    os._exit(1)
                os._exit(0)
            _, status = os.waitpid(pid, 0)
            if status:
                failed.append(name)
        sys.exit(1 if failed else 0)
        """
    )
    done = subprocess.run([sys.executable, "-c", script, *modules], capture_output=True,
                          text=True, timeout=900)  # minutes on a loaded machine
    assert done.returncode == 0, done.stdout + done.stderr
    assert len(modules) > 80
