"""pybullet, imported once and without its banner.

Importing pybullet prints ``pybullet build time: …`` from C, straight to file descriptor 2:
every command — and every worker process — would print it, and a one-line error message would
become two. The import below points descriptor 2 at ``/dev/null`` for its duration only (Python's
own ``sys.stderr`` is flushed first, so nothing of ours is lost or reordered). Every module that
needs pybullet imports ``pb`` from here.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
from types import ModuleType


def _import_quietly() -> ModuleType:
    with contextlib.suppress(AttributeError, ValueError, OSError):
        sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no descriptor 2 (an embedding host): nothing to silence
        return importlib.import_module("pybullet")
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        return importlib.import_module("pybullet")
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


pb = _import_quietly()
