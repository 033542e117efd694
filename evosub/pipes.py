"""A closed standard output ends a command quietly, as it ends a Unix tool.

``evosub evolve … | head -1``: once ``head`` has its line and exits, the next write to the
pipe fails with ``EPIPE``. A C tool is killed by ``SIGPIPE`` without a word (status 141 in the
shell); Python ignores that signal and raises ``BrokenPipeError`` instead, which — uncaught —
prints a traceback, and a second error when the interpreter flushes stdout at exit. Restoring
``SIGPIPE``'s default would also kill evosub the moment a *worker's* pipe or a Ray or ROS 2
socket breaks, faults the process pool survives by catching ``BrokenPipeError``; so the error
is caught instead, and told apart by whether standard output itself is the broken pipe.
"""

from __future__ import annotations

import os
import select
import signal
import sys

EXIT_CLOSED_PIPE = 128 + signal.SIGPIPE
"""The status a shell shows for a tool killed by ``SIGPIPE`` (141)."""


def stdout_closed() -> bool:
    """Whether standard output is a pipe nobody reads any more: ``poll`` reports an error
    on a pipe's write end once its read end is closed, without writing to it."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, ValueError, OSError):  # replaced by a non-file, or closed
        return False
    poller = select.poll()
    poller.register(fd, select.POLLOUT)
    return any(ev & (select.POLLERR | select.POLLHUP) for _, ev in poller.poll(0))


def quiet_exit() -> int:
    """Point file descriptor 1 at ``/dev/null`` (what is still buffered goes nowhere, and the
    interpreter's flush at exit raises no second error) and return :data:`EXIT_CLOSED_PIPE`."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    finally:
        os.close(devnull)
    return EXIT_CLOSED_PIPE
