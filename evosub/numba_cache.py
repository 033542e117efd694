"""Numba's on-disk cache, kept from going stale across the files of one package.

``@njit(cache=True)`` keys each cache entry on the file that defines the function alone. A
kernel that calls a compiled helper from another file of its package has the helper's code
compiled into its own entry, so an edit to the helper's file leaves the kernel's entry in use,
with the old helper in it. :func:`drop_stale_cache`, called by a package's ``__init__`` before
anything compiled is imported, removes every cache entry of the package that is older than the
package's newest source file: an edit anywhere in it recompiles all of its kernels once. This
is a stdlib-only leaf, so that every compiled package (``worlds/kinematic``, ``accel``) shares
the one rule.
"""

from __future__ import annotations

from pathlib import Path


def drop_stale_cache(package: str | Path) -> None:
    """Remove numba's cache entries (``__pycache__/*.nbi``, ``*.nbc``) of the package folder
    ``package`` that are older than its newest ``*.py``."""
    here = Path(package)
    cache = here / "__pycache__"
    if not cache.is_dir():
        return
    newest = max(p.stat().st_mtime for p in here.glob("*.py"))
    for entry in [*cache.glob("*.nbi"), *cache.glob("*.nbc")]:
        try:
            if entry.stat().st_mtime < newest:
                entry.unlink()
        except OSError:  # another process got there first, or a read-only install
            pass
