"""Which CPU kind's last bits this machine gives, for the tests that pin numbers bit for bit.

The same code gives last-bit differences on another CPU: numpy chooses its ufunc loops (tanh,
exp, sin, …) by the CPU's SIMD extensions when it starts — SVML-based ones on AVX-512 machines,
others on AVX2 — and glibc's libm, which compiled code calls, has CPU-specific variants too
(docs/evolution.md, "Seeds, workers and resume"). A pinned recording is bit-exact only on the
CPU kind it was made on, so a pinning test reads the recording made for this machine's
:func:`fingerprint` where there is one (:func:`recording_for_here`), else the original one.

The originals were recorded on an Intel Xeon with AVX-512; the copies named
``<name>.<fingerprint[:12]>.npz`` (and the digests keyed by fingerprint) on an AMD EPYC with AVX2,
17 Dec 2026, with the code of 9d3fbc2, which the originals held bit for bit on the Intel machine
(CI of that commit). On a machine of a third kind the module, controller and GA/ESP pins fail
with the message of :func:`unknown_machine` (record its copies as the tests' docstrings say:
``tests/arbitration/fixtures/record.py``'s npz writers, ``python
tests/evolution/test_evolution_pinned.py``), and ``tests/accel/test_episode_pinned.py`` compares
within last-bit tolerances instead.
"""

from __future__ import annotations

import functools
import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit


@njit(cache=False)
def _compiled_math(x: np.ndarray, out: np.ndarray) -> None:
    for i in range(x.size):
        v = x[i]
        out[0, i] = math.tanh(v)
        out[1, i] = math.exp(v)
        out[2, i] = math.sin(v)
        out[3, i] = math.cos(v)
        out[4, i] = math.atan2(v, 1.0 + v * v)
        out[5, i] = math.log(1.0 + v * v)


@functools.cache
def fingerprint() -> str:
    """A hash of this machine's float64 transcendental functions on fixed inputs: numpy's
    ufuncs and numba's compiled ``math``."""
    x = np.linspace(-7.0, 7.0, 4001)
    ufuncs = [np.tanh(x), np.exp(x), np.sin(x), np.cos(x), np.arctan2(x, 1.0 + x * x),
              np.log1p(x * x), np.hypot(x, 0.5)]
    compiled = np.empty((6, x.size))
    _compiled_math(x, compiled)
    digest = hashlib.sha256()
    for a in [*ufuncs, compiled]:
        digest.update(np.ascontiguousarray(a).tobytes())
    return digest.hexdigest()


def copy_for_here(path: Path) -> Path:
    """Where this machine's copy of the recording ``path`` lives (it may not exist)."""
    return path.with_name(f"{path.stem}.{fingerprint()[:12]}{path.suffix}")


def recording_for_here(path: Path) -> Path:
    """This machine's copy of the recording ``path`` if there is one, else ``path``."""
    mine = copy_for_here(path)
    return mine if mine.is_file() else path


def unknown_machine(path: Path) -> str:
    """What a failing pin says where no recording of this machine's kind exists."""
    if recording_for_here(path) != path:
        return ""
    return (f" (the recording {path.name} was made on another CPU kind, whose last bits may "
            f"differ from this one's; no copy for this machine's numerics fingerprint "
            f"{fingerprint()[:12]} exists: tests/numerics.py says how to make one)")
