"""A run's ``evolve.log``: evosub's log records copied to the run folder while it evolves.

The handler is on the ``evosub`` logger, so the progress lines (``evosub.progress``), resumes,
targets and failed evaluations all reach it.
"""

from __future__ import annotations

import logging

from evosub.run.folder import RunFolder


class log_to:  # noqa: N801 - used as a context manager, reads like a function
    """Copy evosub's log records to ``DIR/evolve.log`` while a run is in progress."""

    def __init__(self, folder: RunFolder) -> None:
        self.handler = logging.FileHandler(folder.path / "evolve.log", encoding="utf-8")
        self.handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: "
                                                    "%(message)s"))
        self.handler.setLevel(logging.INFO)
        self.logger = logging.getLogger("evosub")

    def __enter__(self) -> None:
        self.logger.addHandler(self.handler)
        if self.logger.level == logging.NOTSET or self.logger.level > logging.INFO:
            self.previous = self.logger.level
            self.logger.setLevel(logging.INFO)
        else:
            self.previous = self.logger.level

    def __exit__(self, *exc: object) -> None:
        self.logger.removeHandler(self.handler)
        self.handler.close()
        self.logger.setLevel(self.previous)
