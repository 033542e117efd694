"""Where chunks are evaluated: in the calling process, or in a pool of worker processes.

A backend holds one :class:`~evosub.run.evaluate.ChunkEvaluator` per process, configured with
the stage's :class:`~evosub.run.setup.EvalSetup`; since a chunk's fitness depends on its seeds
alone, every backend gives the same numbers — which is what lets the Ray backend
(:mod:`evosub.adapters.ray_backend`, chosen by name from :data:`BACKENDS`) be a few lines: one
actor per worker wrapping a ``ChunkEvaluator``.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import signal
import time
import traceback
from multiprocessing.connection import Connection
from typing import Any, Protocol

from evosub.errors import SpecError
from evosub.faults import armed, reached
from evosub.registry import Registry, unknown_name_hint
from evosub.run.evaluate import Chunk, ChunkEvaluator, ChunkResult, Tick, evaluator_for
from evosub.run.setup import EvalSetup

logger = logging.getLogger("evosub")


class Backend(Protocol):
    """Where chunks are evaluated."""

    workers: int

    def configure(self, setup: EvalSetup) -> None: ...

    def map(self, chunks: list[Chunk], tick: Tick | None = None) -> list[ChunkResult]:
        """Evaluate ``chunks``; ``tick`` (if given) sees the episodes done so far, over all
        the chunks, as often as the backend can tell."""
        ...

    def close(self) -> None: ...


class InProcessBackend:
    """Evaluates in the calling process."""

    workers = 1

    def __init__(self) -> None:
        self._evaluator: ChunkEvaluator | None = None

    def configure(self, setup: EvalSetup) -> None:
        self.close()
        self._evaluator = evaluator_for(setup)

    def map(self, chunks: list[Chunk], tick: Tick | None = None) -> list[ChunkResult]:
        if self._evaluator is None:
            raise RuntimeError("configure() the backend before map()")
        results: list[ChunkResult] = []
        done = 0
        for c in chunks:
            offset = done
            part = None if tick is None else (lambda d, offset=offset: tick(offset + d))
            results.append(self._evaluator.evaluate(c, part))
            done += results[-1].fitness.size
        return results

    def close(self) -> None:
        if self._evaluator is not None:
            self._evaluator.close()
        self._evaluator = None


def _worker_main(conn: Connection) -> None:
    """A worker process: one :class:`ChunkEvaluator`, driven by messages on ``conn``.

    Ctrl-C goes to the whole process group: a worker ignores it and lets the parent stop the
    run (one line, a resumable checkpoint) and close the pool.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    evaluator: ChunkEvaluator | None = None
    try:
        while True:
            try:
                kind, payload = conn.recv()
            except (EOFError, KeyboardInterrupt):
                break
            if kind == "close":
                break
            try:
                if kind == "setup":
                    if evaluator is not None:
                        evaluator.close()
                    evaluator = evaluator_for(payload)
                    conn.send(("ok", None))
                elif kind == "eval" and evaluator is not None:
                    conn.send(("ok", evaluator.evaluate(payload, _fault_tick())))
                else:
                    conn.send(("error", f"unexpected message {kind!r}"))
            except Exception:  # noqa: BLE001 - reported to the parent, which raises
                conn.send(("error", traceback.format_exc()))
    finally:
        if evaluator is not None:
            evaluator.close()
        conn.close()


def _fault_tick() -> Tick | None:
    """For the fault tests only (:mod:`evosub.faults`): a tick that reaches ``during:chunk``
    once, after the chunk's first control step; ``None`` (no tick at all) when not armed."""
    if not armed("during", "chunk"):
        return None
    first = [True]

    def tick(done: float) -> None:
        if first[0]:
            first[0] = False
            reached("during", "chunk")

    return tick


POLL_SECONDS = 0.1
"""How often a parent waiting for a worker checks for Ctrl-C and for a dead or stopped worker."""
STOPPED_SECONDS = 5.0
"""A worker stopped (``SIGSTOP``, state ``T``) this long is given up on and replaced."""
REAP_SECONDS = 2.0
"""How long a dead worker's parent waits to reap it, so the warning gives its real exit code."""
RESTARTS = 3
"""Replacements per ``map`` call before the run stops: a worker that dies every time is a bug."""


class WorkerError(RuntimeError):
    """The pool lost a worker and could not replace it; the run stops (resume continues it)."""


class _LostWorkerError(Exception):
    """A worker died or stopped answering: replace it and send its chunk again."""


def _stopped(pid: int | None) -> bool:
    """Whether process ``pid`` is stopped (Linux ``/proc``; elsewhere never)."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[0] in ("T", "t")
    except (OSError, IndexError):
        return False


class ProcessPoolBackend:
    """``workers`` processes, each with its own world; chunk ``k`` goes to worker ``k``.

    Processes are started with ``spawn`` so a worker inherits nothing but its messages.
    """

    def __init__(self, workers: int, start_method: str = "spawn") -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = int(workers)
        self._ctx = mp.get_context(start_method)
        self._setup: EvalSetup | None = None
        self._conns: list[Connection] = []
        self._procs: list[Any] = []
        for _ in range(self.workers):
            conn, proc = self._start()
            self._conns.append(conn)
            self._procs.append(proc)

    def _start(self) -> tuple[Connection, Any]:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(  # type: ignore[attr-defined]
            target=_worker_main, args=(child,), daemon=True
        )
        proc.start()
        child.close()
        return parent, proc

    def _replace(self, k: int) -> None:
        """Kill worker ``k`` (dead, or stopped) and start a new one, configured as before."""
        proc = self._procs[k]
        if proc.is_alive():
            proc.kill()
        proc.join(timeout=5)
        self._conns[k].close()
        self._conns[k], self._procs[k] = self._start()
        if self._setup is not None:
            try:
                self._send(k, ("setup", self._setup))
                self._receive(k)
            except _LostWorkerError as lost:
                raise WorkerError(f"evaluation {lost} as soon as it was started") from None

    def _send(self, k: int, message: tuple[str, Any]) -> None:
        try:
            self._conns[k].send(message)
        except (OSError, BrokenPipeError):
            self._procs[k].join(timeout=REAP_SECONDS)  # its pipe closes before it is reaped
            code = self._procs[k].exitcode
            raise _LostWorkerError(f"worker {k} died (exit code {code})") from None

    def _receive(self, k: int) -> Any:
        conn, proc = self._conns[k], self._procs[k]
        stopped_since: float | None = None
        try:
            # Wait in Python, not in one blocking read: Ctrl-C may be delivered to any of this
            # process's threads (numpy's BLAS pool has several), and a main thread blocked in
            # read() would only see it when the worker answered — minutes into a long chunk.
            # Each wait also looks at the worker: dead, or stopped for STOPPED_SECONDS, it is lost.
            while not conn.poll(POLL_SECONDS):
                if not proc.is_alive():
                    raise EOFError
                if _stopped(proc.pid):
                    stopped_since = stopped_since or time.monotonic()
                    if time.monotonic() - stopped_since > STOPPED_SECONDS:
                        raise _LostWorkerError(f"worker {k} (pid {proc.pid}) stopped answering "
                                               f"(stopped for {STOPPED_SECONDS:g} s)")
                else:
                    stopped_since = None
            status, payload = conn.recv()
        except (EOFError, OSError):
            proc.join(timeout=REAP_SECONDS)  # its pipe closes before it is reaped
            raise _LostWorkerError(f"worker {k} died (exit code {proc.exitcode})") from None
        if status != "ok":
            raise RuntimeError(f"evaluation worker {k} failed:\n{payload}")
        return payload

    def configure(self, setup: EvalSetup) -> None:
        self._setup = setup
        for k in range(self.workers):
            try:
                self._send(k, ("setup", setup))
                self._receive(k)
            except _LostWorkerError as lost:
                logger.warning("evaluation %s: replacing it", lost)
                self._replace(k)

    def map(self, chunks: list[Chunk], tick: Tick | None = None) -> list[ChunkResult]:
        """Evaluate ``chunks``; a worker that dies or stops is replaced and its chunk sent
        again — a chunk's result depends on its seeds alone, so nothing changes. ``tick`` sees
        the episodes done after each group of chunks (the workers do not report inside one)."""
        results: list[ChunkResult] = []
        restarts = 0
        try:
            for start in range(0, len(chunks), self.workers):
                group = chunks[start : start + self.workers]
                pending = dict(enumerate(group))
                for k, chunk in pending.items():
                    try:
                        self._send(k, ("eval", chunk))
                    except _LostWorkerError:
                        pass  # found again when its answer is awaited
                done: dict[int, ChunkResult] = {}
                while pending:
                    k = min(pending)
                    try:
                        done[k] = self._receive(k)
                        del pending[k]
                    except _LostWorkerError as lost:
                        restarts += 1
                        if restarts > RESTARTS:
                            raise WorkerError(f"evaluation {lost}, and {RESTARTS} replacements "
                                              "were lost too") from None
                        logger.warning("evaluation %s: replacing it and evaluating its chunk "
                                       "again", lost)
                        self._replace(k)
                        self._send(k, ("eval", pending[k]))
                results += [done[k] for k in range(len(group))]
                if tick is not None:
                    tick(sum(res.fitness.size for res in results))
        except KeyboardInterrupt:
            self._stop_now()  # the chunks in flight are not wanted: do not wait for them
            raise
        return results

    def _stop_now(self) -> None:
        """Terminate every worker at once (an interrupted generation is not checkpointed)."""
        for proc in self._procs:
            if proc.is_alive():
                proc.terminate()
        for proc in self._procs:
            proc.join(timeout=5)
        for conn in self._conns:
            conn.close()
        self._conns, self._procs = [], []

    def close(self) -> None:
        for conn in self._conns:
            try:
                conn.send(("close", None))
            except (OSError, BrokenPipeError):
                pass
        for proc in self._procs:
            proc.join(timeout=10)
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=5)
        for conn in self._conns:
            conn.close()
        self._conns, self._procs = [], []


BACKENDS: Registry[Any] = Registry(
    "backend",
    {
        "process": "evosub.run.backends:ProcessPoolBackend",
        "ray": "evosub.adapters.ray_backend:RayBackend",
    },
)
"""Where ``--backend NAME`` evaluates: ``process`` (in process for one worker, a process pool
for more) or ``ray`` (Ray actors, on this machine or a cluster: ``evosub[ray]``); found by
name and imported when first chosen, so naming one never loads another's libraries."""


def check_backend(kind: str, address: str | None = None) -> Any:
    """The backend class ``kind`` names (``None`` for ``process``), checked before a run
    writes anything.

    Raises:
        SpecError: an unknown name, a backend whose library is not installed, or an
            ``address`` given to a backend that takes none (all are command-line input).
    """
    if kind not in BACKENDS:
        raise SpecError("--backend", 0, "",
                        f"unknown backend {kind!r} ({unknown_name_hint(kind, sorted(BACKENDS))})")
    if kind == "process":
        if address is not None:
            raise SpecError("--address", 0, "", "only --backend ray joins a cluster")
        return None
    try:
        return BACKENDS.resolve(kind)
    except ImportError as exc:
        raise SpecError("--backend", 0, "", str(exc)) from None


def make_backend(workers: int, kind: str = "process", address: str | None = None) -> Backend:
    """A backend of ``workers`` workers: ``kind`` names one of :data:`BACKENDS`
    (:func:`check_backend` says what is wrong with a bad one)."""
    cls = check_backend(kind, address)
    if cls is None:
        return InProcessBackend() if workers <= 1 else ProcessPoolBackend(workers)
    backend: Backend = cls(workers, address=address)
    return backend
