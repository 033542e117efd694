"""A run's ``evolve.log``: evosub's log records copied to the run folder while it evolves.

The handler is on the ``evosub`` logger, so the progress lines (``evosub.progress``), resumes,
targets and failed evaluations all reach it. A run alone logs everything to its folder. Runs
evolved in lockstep (:mod:`evosub.run.lockstep`) share one process and one evaluation, so a
record says whose it is: a run's own records (its resume, its target, its generation's line)
carry its :func:`tag` — :class:`~evosub.run.loop.Run` logs through :func:`run_logger` — and go
to that run's ``evolve.log`` alone (:func:`log_to` with ``own_only``); what belongs to the set
(its generation lines, the shared evaluation's failures) carries none and goes to the set's log
(:func:`set_log_to`, ``DIR/lockstep.log`` beside the sweep's summary).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

from evosub.run.folder import RunFolder

RUN_FIELD = "evosub_run"
"""The log record attribute naming the run folder a record belongs to (absent: no one run's)."""


def tag(folder: RunFolder) -> dict[str, str]:
    """The ``extra`` that marks a log record as the run in ``folder``'s own."""
    return {RUN_FIELD: str(folder.path.resolve())}


def run_logger(logger: logging.Logger, folder: RunFolder) -> logging.LoggerAdapter[Any]:
    """``logger``, with every record it logs marked as the run in ``folder``'s (:func:`tag`)."""
    return logging.LoggerAdapter(logger, tag(folder))


def log_to(folder: RunFolder, own_only: bool = False) -> FileLog:
    """Copy evosub's log records to ``DIR/evolve.log`` while the run in ``folder`` is in
    progress: all of them, or with ``own_only`` (a run in lockstep) only the run's own."""
    key = tag(folder)[RUN_FIELD]
    return FileLog(folder.path / "evolve.log",
                   (lambda run: run == key) if own_only else (lambda run: True))


def set_log_to(path: str | Path) -> FileLog:
    """Copy to ``path`` the records that are no one run's (a lockstep set's log)."""
    return FileLog(Path(path), lambda run: run is None)


class FileLog:
    """A context manager: evosub's INFO and louder records that ``keep`` (given the record's
    :data:`RUN_FIELD`, or ``None``) appended to ``path`` while it is entered."""

    def __init__(self, path: Path, keep: Callable[[str | None], bool]) -> None:
        self.handler = logging.FileHandler(path, encoding="utf-8")
        self.handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: "
                                                    "%(message)s"))
        self.handler.setLevel(logging.INFO)
        self.handler.addFilter(lambda record: keep(getattr(record, RUN_FIELD, None)))
        self.logger = logging.getLogger("evosub")

    def __enter__(self) -> None:
        self.logger.addHandler(self.handler)
        self.previous = self.logger.level
        if self.logger.level == logging.NOTSET or self.logger.level > logging.INFO:
            self.logger.setLevel(logging.INFO)

    def __exit__(self, *exc: object) -> None:
        self.logger.removeHandler(self.handler)
        self.handler.close()
        self.logger.setLevel(self.previous)
