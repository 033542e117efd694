"""evosub: evolved subsumption-style behaviour architectures for mobile robots.

Importing ``evosub`` alone loads nothing heavy; the subpackages are imported as needed
(``evosub.behaviours`` and the other runtime packages never pull in pybullet, matplotlib or
yaml). :func:`load_world` — a stock scene or a scene file, built on an engine — is the one
name kept here, and it too is loaded on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_LAZY = {"load_world": "evosub.spec.scenes"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'evosub' has no attribute {name!r}")
