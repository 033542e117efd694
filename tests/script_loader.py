"""Import a script of ``examples/`` or ``benchmarks/`` by path, as its tests need.

Those folders are not packages (a user runs ``python examples/x.py``), so their tests load
them by file name.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent


def load_script(relative: str) -> ModuleType:
    """The module at ``ROOT/relative`` (loaded once per test session)."""
    path = ROOT / relative
    name = "script_" + path.stem
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None, path
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
