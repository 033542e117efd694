"""Fault injection for the fault tests: a process kills itself (``SIGKILL``) at a named point.

``kill -9`` at a random moment rarely lands on the instant that matters — between a file's
temporary copy and its rename, between the last checkpoint and ``finished.json``, inside a
worker's chunk. These points let a test land there every time, on the real CLI in a process of
its own, and then show that ``evosub resume`` repairs what the kill left (tests/evosub/
test_kill_points.py, tests/evosub/test_worker_faults.py). Set in the environment:

``EVOSUB_FAULT=WHEN:NAME[@N]``
    ``WHEN:NAME`` is ``before:FILE`` or ``after:FILE`` — an atomic write
    (:func:`evosub.files.atomic_open`) of a file whose name matches the ``fnmatch`` pattern
    ``FILE``, just before its rename (the temporary copy fully written) or just after it — or
    ``during:chunk`` — a pool worker, after the first control step of a chunk. ``N`` (default
    1): the N-th time the point is reached, over every process that shares the count file.
``EVOSUB_FAULT_COUNT=PATH``
    the count file: each time the point is reached one byte is appended, and the process
    whose byte is the N-th kills itself. So the fault fires exactly once — a worker started to
    replace a killed one, or the ``evosub resume`` that follows, passes the point unharmed.
    Without it every process dies the first time it reaches the point.

Unset — always, outside these tests — a point costs one dictionary look-up, and points are
once per file written or per chunk, never inside a control step. Stdlib only, no state of its
own: everything is read from the environment when a point is reached.
"""

from __future__ import annotations

import fnmatch
import os
import signal

FAULT = "EVOSUB_FAULT"
COUNT = "EVOSUB_FAULT_COUNT"
WHENS = ("before", "after", "during")


def armed(when: str, name: str) -> bool:
    """Whether ``EVOSUB_FAULT`` names this point (it may still be for a later time)."""
    spec = os.environ.get(FAULT)
    if not spec:
        return False
    point = spec.rpartition("@")[0] if "@" in spec else spec
    kind, _, pattern = point.partition(":")
    return kind == when and fnmatch.fnmatchcase(name, pattern)


def reached(when: str, name: str) -> None:
    """Point ``when:name`` is reached: die here if ``EVOSUB_FAULT`` says so (see above)."""
    if not armed(when, name):
        return
    spec = os.environ[FAULT]
    nth = int(spec.rpartition("@")[2]) if "@" in spec else 1
    counter = os.environ.get(COUNT)
    if counter:
        with open(counter, "ab") as f:  # O_APPEND: one byte per visit, whichever process
            f.write(b".")
            f.flush()
            if f.tell() != nth:
                return
    os.kill(os.getpid(), signal.SIGKILL)
