"""Worlds: the World protocol and its engines, scenes, zones, tasks and the episode runner.

A world is anything that implements :class:`~evosub.worlds.protocol.World`: the pybullet
engine (:class:`~evosub.worlds.bullet.BulletWorld`) for scenes, and the numpy cart-pole
(:class:`~evosub.worlds.pole.PoleWorld`). :func:`~evosub.worlds.engines.make_world` builds one
from a spec; reading a scene *file* is the spec layer's job (``evosub.load_world``).

The names below are imported on first use, so that the numpy-only parts of this package
(``zones``, ``tasks``, ``pole``, ``episode``, ``behaviour``) load without pybullet.
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {
    "World": "evosub.worlds.protocol",
    "SceneSpec": "evosub.worlds.scene",
    "BulletWorld": "evosub.worlds.bullet",
    "PoleWorld": "evosub.worlds.pole",
    "ENGINES": "evosub.worlds.engines",
    "interface": "evosub.worlds.engines",
    "make_world": "evosub.worlds.engines",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'evosub.worlds' has no attribute {name!r}")
