"""evosub: evolved subsumption-style behaviour architectures for mobile robots.

Importing ``evosub`` alone loads nothing heavy; the subpackages are imported as needed
(``evosub.behaviours`` and the other runtime packages never pull in pybullet, matplotlib or
yaml). Two names are kept here, each loaded on first use: :func:`load_world` — a stock scene
or a scene file, built on an engine — and :func:`load_controller` — an evolved controller from a
run folder, its ``champion.json`` or an exported ``controller.json``
(:mod:`evosub.adapters.controllers`), the one Python way in for embedding it.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "load_world": "evosub.spec.scenes",
    "load_controller": "evosub.adapters.controllers",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'evosub' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
