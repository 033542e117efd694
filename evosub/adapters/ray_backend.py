"""An evaluation backend on a Ray cluster: ``evosub evolve … --backend ray [--address …]``.

A chunk's fitness depends on its seeds alone (:mod:`evosub.run.evaluate`), so this backend is
the process pool's contract on more machines: ``workers`` Ray actors, each holding one
:class:`~evosub.run.evaluate.ChunkEvaluator` (one batched world, built once per stage), and
chunk ``k`` goes to actor ``k mod workers``. The numbers are those of every other backend.

A worker that dies mid-generation (a killed process, a lost node) is restarted by Ray — the
actor is rebuilt from the stage's setup — and the chunk it held is evaluated again; since an
evaluation is idempotent, the generation's result is unchanged.

Without ``address`` a private local Ray instance is started (and stopped by :meth:`close`);
``address="auto"`` joins the cluster this machine belongs to (``ray start --head`` on one
machine, ``ray start --address=HEAD:6379`` on the others), ``"ray://HEAD:10001"`` a remote
one through Ray Client. Every node needs evosub installed in the same Python environment.
"""

from __future__ import annotations

import os
from typing import Any

from evosub.adapters.extras import missing_extra
from evosub.run.evaluate import Chunk, ChunkResult, Tick, evaluator_for
from evosub.run.setup import EvalSetup

try:
    import ray
    from ray.exceptions import RayError
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "ray") from None

RETRIES = 3
"""Restarts of a dead worker, and retries of the chunk it held, before the run fails."""


class _Worker:
    """One Ray actor: a :class:`ChunkEvaluator` for the stage's setup."""

    def __init__(self, setup: EvalSetup) -> None:
        self.evaluator = evaluator_for(setup)

    def pid(self) -> int:
        return os.getpid()

    def evaluate(self, chunk: Chunk) -> ChunkResult:
        return self.evaluator.evaluate(chunk)

    def close(self) -> None:
        self.evaluator.close()


class RayBackend:
    """``workers`` Ray actors, each with its own world (see the module docstring).

    Args:
        workers: Actors (each takes one CPU of the cluster).
        address: ``None``: start a local Ray; ``"auto"`` or ``"ray://…"``: join a cluster.
        retries: Restarts of a dead actor and retries of its chunk.
    """

    def __init__(self, workers: int, address: str | None = None, retries: int = RETRIES) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = int(workers)
        self.retries = int(retries)
        self._owns_ray = not ray.is_initialized()
        if self._owns_ray:
            local: dict[str, Any] = (
                {} if address else {"num_cpus": max(self.workers, os.cpu_count() or 1)})
            ray.init(address=address, include_dashboard=False, log_to_driver=False,
                     configure_logging=False, **local)
        self._remote = ray.remote(num_cpus=1, max_restarts=self.retries,
                                  max_task_retries=self.retries)(_Worker)
        self.actors: list[Any] = []

    def configure(self, setup: EvalSetup) -> None:
        self._stop_actors()
        self.actors = [self._remote.remote(setup) for _ in range(self.workers)]

    def map(self, chunks: list[Chunk], tick: Tick | None = None) -> list[ChunkResult]:
        """Evaluate ``chunks`` on the actors; ``tick`` sees the episodes done as each chunk
        comes back (the actors do not report inside one)."""
        if not self.actors:
            raise RuntimeError("configure() the backend before map()")
        refs = [self.actors[k % self.workers].evaluate.remote(c) for k, c in enumerate(chunks)]
        try:
            if tick is not None:
                pending, done = list(refs), 0
                while pending:
                    ready, pending = ray.wait(pending, num_returns=1)
                    done += sum(r.fitness.size for r in ray.get(ready))
                    tick(done)
            results: list[ChunkResult] = ray.get(refs)
        except RayError as exc:
            raise RuntimeError(f"ray evaluation failed after {self.retries} retries: "
                               f"{exc}") from None
        return results

    def _stop_actors(self) -> None:
        for actor in self.actors:
            ray.kill(actor, no_restart=True)
        self.actors = []

    def close(self) -> None:
        self._stop_actors()
        if self._owns_ray and ray.is_initialized():
            ray.shutdown()
        self._owns_ray = False
