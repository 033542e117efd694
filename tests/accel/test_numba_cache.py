"""A compiled kernel is never run from a cache entry older than a helper it has compiled in.

Numba keys a cache entry on its own file alone; the compiled packages (``accel``, whose kernels
inline :mod:`evosub.accel.exact`, and ``worlds/kinematic``) drop their stale entries on import
(:func:`evosub.numba_cache.drop_stale_cache`). The test builds such a package, runs its kernel
(cached), edits the helper's file, and runs it again in a fresh interpreter.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

from evosub.numba_cache import drop_stale_cache

INIT = """
from pathlib import Path
from evosub.numba_cache import drop_stale_cache
drop_stale_cache(Path(__file__).parent)
"""
HELPER = """
from numba import njit

@njit(cache=True, inline="always")
def value():
    return {value}
"""
KERNEL = """
from numba import njit
from pkg.helper import value

@njit(cache=True)
def kernel():
    return value() + 0
"""


def _run(root: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(root)}
    done = subprocess.run([sys.executable, "-c", "import pkg.kernel; print(pkg.kernel.kernel())"],
                          capture_output=True, text=True, timeout=300, env=env, cwd=root)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_an_edit_to_an_inlined_helper_recompiles_the_kernel(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(textwrap.dedent(INIT))
    (pkg / "helper.py").write_text(textwrap.dedent(HELPER.format(value=1)))
    (pkg / "kernel.py").write_text(textwrap.dedent(KERNEL))
    assert _run(tmp_path) == "1"
    assert list((pkg / "__pycache__").glob("kernel.*.nbc"))  # the kernel was cached
    (pkg / "helper.py").write_text(textwrap.dedent(HELPER.format(value=2)))
    later = max(p.stat().st_mtime for p in (pkg / "__pycache__").iterdir()) + 10
    os.utime(pkg / "helper.py", (later, later))  # newer than every entry, whatever the clock
    assert _run(tmp_path) == "2"


def test_only_entries_older_than_the_newest_source_go(tmp_path):
    (tmp_path / "a.py").write_text("")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    old, new, pyc = cache / "a.f-1.py311.nbi", cache / "a.g-2.py311.nbi", cache / "a.pyc"
    for path in (old, new, pyc):
        path.write_text("")
    source = (tmp_path / "a.py").stat().st_mtime
    os.utime(old, (source - 10, source - 10))
    os.utime(pyc, (source - 10, source - 10))
    os.utime(new, (source + 10, source + 10))
    drop_stale_cache(tmp_path)
    assert not old.exists() and new.exists() and pyc.exists()
    drop_stale_cache(tmp_path / "nowhere")  # no cache folder: nothing to do
