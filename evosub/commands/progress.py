"""Progress of long commands: a bar with an ETA on a terminal, plain lines elsewhere, and the
same lines in the run's log.

Evolution, replay, GIF writing and pretraining can each take minutes; a user needs to see that
something moves and when it will end. :class:`ProgressDisplay` is what the commands hand to the
machinery as a callback — the evolution loop and the evaluator never import tqdm, they call
back with plain dicts (``evosub.run.loop.Progress``).

- On a terminal (stderr a TTY) a tqdm bar shows the work inside a step — the episodes of a
  generation evaluated so far, the control steps of a replay, the GIF's frames — with its rate
  and time left; finished steps (a generation's line) are printed above it.
- Anywhere else (a pipe, a CI log, ``nohup``) there is no bar, only lines: each finished step,
  and while one step runs, a line every :data:`PLAIN_EVERY` seconds with what is done and an
  estimate of the time left — nothing that needs a carriage return.
- Every finished step's line is also a record of the ``evosub.progress`` logger, so a run's
  ``evolve.log`` holds the same lines as the terminal (even under ``-q``, which only silences
  the terminal).

tqdm rather than rich: one small pure-Python package without dependencies, whose
``tqdm.write`` prints lines above a live bar, and which the scientific Python stack already
installs widely; rich would bring markdown-it and pygments for a single progress bar.
"""

from __future__ import annotations

import logging
import math
import sys
import time
from collections.abc import Callable
from typing import IO, Any

import numpy as np
from tqdm import tqdm

logger = logging.getLogger("evosub.progress")

PLAIN_EVERY = 30.0
"""Seconds between plain progress lines inside one long step (no terminal)."""


def duration(seconds: float) -> str:
    """``"45 s"``, ``"3 min 05 s"``, ``"1 h 02 min"``: a short, unambiguous time span."""
    if not math.isfinite(seconds):
        return "?"
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class ProgressDisplay:
    """Progress on ``stream`` (default stderr): quiet, normal, or verbose.

    Args:
        quiet: nothing on the stream (``-q``); the log still gets every line.
        verbose: plain lines inside a step every few seconds rather than every
            :data:`PLAIN_EVERY` (``-v``); a terminal's bar is the same either way.
        stream: where to write; a stream that is not a TTY gets plain lines.
        clock: seconds, monotonic (tests pass a fake one).
    """

    def __init__(self, quiet: bool = False, verbose: bool = False, stream: IO[str] | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.quiet = quiet
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every = 5.0 if verbose else PLAIN_EVERY
        self.clock = clock
        self.prefix = ""
        self._bar: tqdm | None = None
        self._task: tuple[str, float, float] | None = None  # label, start, last plain line
        self._stage_seconds: dict[str, list[float]] = {}

    # ------------------------------------------------------------------ lines
    def line(self, text: str) -> None:
        """A finished step: shown above any bar, and logged."""
        text = f"{self.prefix}{text}"
        logger.info(text)
        if self.quiet:
            return
        if self._bar is not None:
            self._bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream, flush=True)

    # ------------------------------------------------------------------ a step with parts
    def advance(self, label: str, done: float, total: float, unit: str = "") -> None:
        """``done`` of ``total`` parts of the step ``label`` are done (called often)."""
        if self.quiet:
            return
        now = self.clock()
        new = self._task is None or self._task[0] != label
        if new:
            self.finish()
            self._task = (label, now, now)
            if self.tty:
                self._bar = tqdm(total=total, desc=f"{self.prefix}{label}", unit=unit or "it",
                                 file=self.stream, leave=False, dynamic_ncols=True,
                                 mininterval=0.5)
        if self._bar is not None:
            self._bar.total = total
            self._bar.n = min(done, total)
            if new or done >= total:
                self._bar.refresh()
            else:
                self._bar.update(0)  # redrawn at most every mininterval
            return
        assert self._task is not None
        name, start, last = self._task
        if now - last >= self.every and 0 < done < total:
            left = (now - start) * (total - done) / done
            print(f"{self.prefix}{name}: {done:,.0f}/{total:,.0f} {unit}, about "
                  f"{duration(left)} left", file=self.stream, flush=True)
            self._task = (name, start, now)

    def finish(self) -> None:
        """The step in progress is over: remove its bar."""
        if self._bar is not None:
            self._bar.close()
        self._bar = None
        self._task = None

    def counter(self, label: str, total: int, unit: str) -> Callable[[int], None]:
        """A callback ``done -> None`` for a step of ``total`` parts (replay steps, frames)."""
        return lambda done: self.advance(label, done, total, unit)

    # ------------------------------------------------------------------ evolution
    def evolution(self, event: dict[str, Any]) -> None:
        """The callback :func:`evosub.run.evolve.evolve` calls: a generation's episodes so far
        (``event == "evaluations"``), or a finished generation's metrics row."""
        if event.get("event") == "evaluations":
            self.advance(f"[{event['stage']}] generation {event['generation'] + 1}/{event['of']}",
                         event["done"], event["total"], "episodes")
            return
        self.finish()
        if event.get("event") == "lockstep":
            eta = self._eta(event)
            self.line(lockstep_line(event, eta))
            for row in event.get("runs", []):  # each run's line, to its own evolve.log only
                logger.info(generation_line(row, eta), extra=row["log"])
            return
        self.line(generation_line(event, self._eta(event)))

    def _eta(self, row: dict[str, Any]) -> float:
        """Seconds left in the row's stage (:func:`stage_eta` of this session's generations);
        the one rule for a run's line and a lockstep set's."""
        seconds = self._stage_seconds.setdefault(row["stage"], [])
        seconds.append(float(row["seconds"]))
        return stage_eta(seconds, int(row["of"]) - (int(row["generation"]) + 1))


RECENT = 10
"""Generations the stage ETA averages over: the last few, as the time a generation takes drifts
(episodes lengthen as robots survive longer), and as many as a validation period, so that the
generations that re-check their best in pybullet are counted at their share."""


def stage_eta(seconds: list[float], left: int) -> float:
    """Seconds ``left`` more generations take, at the mean time of the last :data:`RECENT` of
    ``seconds`` (this session's generations of the stage, oldest first) — without the first
    once there are others: it compiles and warms up, and would overstate every later ETA."""
    recent = (seconds[1:] if len(seconds) > 1 else seconds)[-RECENT:]
    return left * sum(recent) / len(recent) if recent else float("nan")


def generation_line(row: dict[str, Any], eta: float) -> str:
    """One finished generation, numbered from 1 as in every plot: fitness, speed, time left."""
    rate = row["evaluations"] / row["seconds"] if row["seconds"] > 0 else float("inf")
    text = (f"[{row['stage']}] generation {row['generation'] + 1}/{row['of']}  "
            f"best {row['best']:.4f}  mean {row['mean']:.4f}  best ever {row['best_ever']:.4f}  "
            f"{rate:.1f} evals/s  {duration(row['seconds'])}")
    left = int(row["of"]) - (int(row["generation"]) + 1)
    return text + (f"  stage ETA {duration(eta)}" if left > 0 else "  stage done")


def lockstep_line(row: dict[str, Any], eta: float) -> str:
    """One finished generation of runs evolved in lockstep (:mod:`evosub.run.lockstep`): how
    many runs, the best of their bests and the median of their bests and means, the set's speed
    and time left; runs that reached the target in it are named."""
    rate = row["evaluations"] / row["seconds"] if row["seconds"] > 0 else float("inf")
    best, mean = np.asarray(row["best"]), np.asarray(row["mean"])
    text = (f"[{row['stage']}] generation {row['generation'] + 1}/{row['of']}  "
            f"{len(best)} runs  best {best.max():.4f} (median {np.median(best):.4f})  "
            f"mean {np.median(mean):.4f}  best ever {row['best_ever']:.4f}  "
            f"{rate:.1f} evals/s  {duration(row['seconds'])}")
    if row["reached"]:
        text += f"  target reached by seed {', '.join(map(str, row['reached']))}"
    left = int(row["of"]) - (int(row["generation"]) + 1)
    return text + (f"  stage ETA {duration(eta)}" if left > 0 else "  stage done")
