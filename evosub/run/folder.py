"""Run folders: the resolved spec, metrics, checkpoints and the champion (docs/architecture.md,
"Files and reliability").

::

    DIR/spec.yaml                 the experiment with every default filled in
    DIR/metrics.csv               one row per generation and stage
    DIR/checkpoints/ckpt-NNNNNN.{json,npz}   the last few generations, NNNNNN = generations done
    DIR/champion.json             the best genome so far, its fitness, and its controller
    DIR/champion.genome.json      the same genome as a genome file (load_genome)
    DIR/fitness.png, DIR/evolve.log
    DIR/finished.json             written last, when the run's final files are all written
    DIR/.lock                     held (flock) by the process running in the folder

Every file is written atomically. A checkpoint is a JSON file (the GA's state, the metrics so
far, checksums) and an NPZ file (the population, the champion; ``allow_pickle=False``). The JSON
carries the SHA-256 of its own body and of the NPZ, and is written last: a checkpoint cut short by
``kill -9`` or damaged later fails its checksum, and the previous one is used instead.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import hashlib
import io
import json
import logging
import math
import os
import re
import shutil
import zipfile
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evosub.files import write_bytes, write_text
from evosub.spec.reader import SpecError

logger = logging.getLogger("evosub.run.folder")

CHECKPOINT_KIND = "evosub.checkpoint"
CHECKPOINT_SCHEMA = 1
CHAMPION_KIND = "evosub.champion"  # written into champion.json: never rename
CHAMPION_SCHEMA = 1
KEEP_CHECKPOINTS = 3
METRICS_COLUMNS = (
    "stage", "generation", "best", "mean", "median", "std", "evaluations", "total_evaluations",
    "nonfinite", "seconds",
)
OPTIONAL_COLUMNS = ("validation", "transfer_gap", "world")
"""Written when the rows have them (``evolution.validation``; ``world``: the index of the
world a generation was evaluated in under ``evolution.worlds.aggregate: random``)."""
_CHAMPION_FIELDS: dict[str, type | tuple[type, ...]] = {
    "experiment": str, "stage": str, "fitness": (int, float), "stage_index": int,
    "generations": int, "genome": dict, "controller": dict,
}
_KIND_NAMES = {str: "a string", (int, float): "a number", int: "an integer", dict: "a mapping"}
FINISHED = "finished.json"
FINISHED_KIND = "evosub.finished"
_CKPT = re.compile(r"^ckpt-(\d{6,})\.json$")


class RunError(SpecError):
    """A run folder that cannot be used: printed as one line, exit status 2."""

    def __init__(self, path: str | Path, message: str) -> None:
        super().__init__(str(path), 0, "", message)

    def __str__(self) -> str:
        return f"{self.file}: {self.message}"


@dataclass(frozen=True)
class Checkpoint:
    """A verified checkpoint: its JSON fields and its arrays."""

    path: Path
    meta: dict[str, Any]
    arrays: dict[str, np.ndarray]


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _canonical(body: Mapping[str, Any]) -> bytes:
    return json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False).encode()


def _jsonable(value: Any) -> Any:
    """Floats that JSON cannot hold (NaN, inf) as strings, so a state always serialises."""
    if isinstance(value, float) and not math.isfinite(value):
        return {"__float__": repr(value)}
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value


def _unjsonable(value: Any) -> Any:
    if isinstance(value, dict):
        if set(value) == {"__float__"}:
            return float(value["__float__"])
        return {k: _unjsonable(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_unjsonable(v) for v in value]
    return value


class RunFolder:
    """Reading and writing one run folder."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.checkpoints = self.path / "checkpoints"

    # ---------------------------------------------------------------- simple files
    @property
    def spec_path(self) -> Path:
        return self.path / "spec.yaml"

    def exists(self) -> bool:
        """True if the folder already holds a run."""
        return self.spec_path.exists() or (self.checkpoints.is_dir() and any(
            self.checkpoints.iterdir()))

    def write_spec(self, text: str) -> Path:
        return write_text(self.spec_path, text)

    # ---------------------------------------------------------------- lock and end
    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold the folder for one run: a second ``evolve``, ``--force`` or ``resume`` into it
        is refused while this process lives (``flock``: the kernel drops it when the process
        dies, even by ``kill -9``, so a stale lock never blocks a resume)."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path / ".lock", os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise RunError(self.path, f"cannot use this folder for a run ({exc.strerror}; "
                                      "expected a writable folder)") from None
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise RunError(self.path, "a run is in progress in this folder (its lock is "
                                          "held by a live process; expected a folder no live "
                                          "run holds): wait for it, or choose another --out"
                               ) from None
            yield
        finally:
            os.close(fd)

    @contextlib.contextmanager
    def claim(self, force: bool = False) -> Iterator[None]:
        """Hold the folder for a new run (every runner: one experiment, co-evolution, a
        fleet): refused in one line if it is a file or already holds a run (unless
        ``force``, which empties it), checked again once the lock is held — another run may
        have started between the first check and the lock."""
        if self.path.exists() and not self.path.is_dir():
            raise RunError(self.path, "is a file (expected a folder for the run, or a new name)")
        if self.exists() and not force:
            raise RunError(self.path, "already holds a run (expected a new or empty folder): "
                                      f"resume it with `evosub resume {self.path}`, or choose "
                                      "another --out (or --force)")
        with self.lock():  # refuses while another process runs here, --force or not
            if self.exists() and not force:
                raise RunError(self.path, "already holds a run (started just now by another "
                                          "process; expected a new or empty folder): choose "
                                          "another --out")
            if force:
                self.clear()
            self.remove_partial_writes()  # a run killed before its spec.yaml was renamed
            yield

    def refuse_if_finished(self, generations: int | None) -> None:
        """``resume``'s first check: a finished run continues only with a new budget."""
        if self.finished and generations is None:
            raise RunError(self.path, "already finished: nothing to resume (expected a run "
                                      "killed or stopped before its end, or a larger "
                                      "--generations to continue it)")

    def clear(self) -> None:
        """Empty the folder for ``--force`` (replays, plots and checkpoints alike): nothing of
        the old run may mix with the new one. Keeps the lock the caller holds."""
        for entry in self.path.iterdir():
            if entry.name == ".lock":
                continue
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()

    @property
    def finished(self) -> bool:
        """Whether the run ended and every final file was written (the marker comes last)."""
        return (self.path / FINISHED).exists()

    def mark_finished(self, generations: int) -> None:
        write_text(self.path / FINISHED, json.dumps({"kind": FINISHED_KIND,
                                                     "generations": generations}))

    def unmark_finished(self) -> None:
        (self.path / FINISHED).unlink(missing_ok=True)

    def write_metrics(self, rows: Sequence[Mapping[str, Any]]) -> Path:
        """Rewrite ``metrics.csv`` from the rows (the checkpoint holds them all)."""
        columns = METRICS_COLUMNS + tuple(
            k for k in OPTIONAL_COLUMNS if any(k in row for row in rows))
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _cell(row.get(k, float("nan"))) for k in columns})
        return write_text(self.path / "metrics.csv", buf.getvalue())

    def read_metrics(self) -> list[dict[str, Any]]:
        path = self.path / "metrics.csv"
        try:
            with path.open(newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
        except OSError as exc:
            raise RunError(path, f"cannot read metrics ({exc.strerror})") from None
        except (UnicodeDecodeError, csv.Error) as exc:
            raise RunError(path, f"not an evosub metrics file ({exc}; expected the UTF-8 CSV "
                                 "evosub evolve writes)") from None
        out = []
        for row in rows:
            try:
                out.append({
                    "stage": row["stage"], "generation": int(row["generation"]),
                    **{k: float(row[k]) for k in METRICS_COLUMNS[2:]},
                    **{k: float(row[k]) for k in OPTIONAL_COLUMNS if row.get(k)},
                })
            except (KeyError, ValueError, TypeError):
                raise RunError(path, "not an evosub metrics file (bad row or header; expected "
                                     f"the columns {', '.join(METRICS_COLUMNS)})") from None
        return out

    # ---------------------------------------------------------------- checkpoints
    def save_checkpoint(
        self, index: int, meta: Mapping[str, Any], arrays: Mapping[str, np.ndarray]
    ) -> Path:
        """Write checkpoint ``index`` (NPZ, then JSON) and keep only the last few."""
        buf = io.BytesIO()
        np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})  # type: ignore[arg-type]
        npz = buf.getvalue()
        stem = f"ckpt-{index:06d}"
        write_bytes(self.checkpoints / f"{stem}.npz", npz)
        body = {
            "kind": CHECKPOINT_KIND,
            "schema_version": CHECKPOINT_SCHEMA,
            "index": int(index),
            "npz": f"{stem}.npz",
            "npz_sha256": _digest(npz),
            "meta": _jsonable(dict(meta)),
        }
        text = json.dumps({**body, "sha256": _digest(_canonical(body))}, indent=1)
        path = write_text(self.checkpoints / f"{stem}.json", text)
        self._prune(index)
        return path

    def remove_partial_writes(self) -> None:
        """Delete temporary files a killed process left behind (never a finished file)."""
        for folder in (self.path, self.checkpoints):
            if folder.is_dir():
                for p in folder.glob(".*.tmp"):
                    p.unlink(missing_ok=True)

    def has_checkpoint(self) -> bool:
        """Whether any checkpoint was written (usable or not: :meth:`load_checkpoint` says)."""
        return bool(self._indices())

    def _indices(self) -> list[int]:
        if not self.checkpoints.is_dir():
            return []
        found = (_CKPT.match(p.name) for p in self.checkpoints.iterdir())
        return sorted(int(m.group(1)) for m in found if m)

    def _prune(self, newest: int) -> None:
        keep = [i for i in self._indices() if i <= newest][-KEEP_CHECKPOINTS:]
        for i in self._indices():
            if i not in keep:
                for suffix in (".json", ".npz"):
                    (self.checkpoints / f"ckpt-{i:06d}{suffix}").unlink(missing_ok=True)

    def _read(self, index: int) -> Checkpoint:
        path = self.checkpoints / f"ckpt-{index:06d}.json"
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"unreadable ({exc})") from None
        if not isinstance(data, dict) or data.get("kind") != CHECKPOINT_KIND:
            raise ValueError("not an evosub checkpoint")
        if data.get("schema_version") != CHECKPOINT_SCHEMA:
            raise ValueError(f"unknown checkpoint schema_version {data.get('schema_version')!r}")
        stored = data.pop("sha256", None)
        if stored != _digest(_canonical(data)):
            raise ValueError("checksum mismatch (damaged or half-written)")
        npz_path = self.checkpoints / str(data["npz"])
        try:
            raw = npz_path.read_bytes()
        except OSError as exc:
            raise ValueError(f"its arrays {npz_path.name} are missing ({exc.strerror})") from None
        if _digest(raw) != data["npz_sha256"]:
            raise ValueError(f"its arrays {npz_path.name} fail their checksum")
        try:
            with np.load(io.BytesIO(raw), allow_pickle=False) as npz:
                arrays = {k: npz[k] for k in npz.files}
        except (ValueError, OSError, zipfile.BadZipFile) as exc:
            raise ValueError(f"its arrays cannot be read ({exc})") from None
        return Checkpoint(path, _unjsonable(data["meta"]), arrays)

    def load_checkpoint(self) -> Checkpoint:
        """The newest checkpoint that passes its checks; damaged newer ones are logged.

        The damaged ones are logged only once an older one is found usable: when none is, the
        error alone names each one's problem, so a user reads one line, not a warning per file
        and then the same news again.

        Raises:
            RunError: no checkpoint at all, or none usable (each one's problem named).
        """
        indices = self._indices()
        if not indices:
            raise RunError(self.checkpoints, "no checkpoint to resume from (is this a run folder?)")
        problems: list[tuple[int, ValueError]] = []
        for index in reversed(indices):
            try:
                ckpt = self._read(index)
            except ValueError as exc:
                problems.append((index, exc))
                continue
            for bad, problem in problems:
                logger.warning("checkpoint ckpt-%06d is unusable: %s; resuming from ckpt-%06d",
                               bad, problem, index)
            return ckpt
        raise RunError(self.checkpoints, "no usable checkpoint: " + "; ".join(
            f"ckpt-{index:06d}: {exc}" for index, exc in problems))

    # ---------------------------------------------------------------- champion
    def write_champion(self, record: Mapping[str, Any]) -> Path:
        body = {"kind": CHAMPION_KIND, "schema_version": CHAMPION_SCHEMA, **record}
        body["sha256"] = _digest(_canonical(body))
        return write_text(self.path / "champion.json", json.dumps(body, indent=1))

    def read_champion(self) -> dict[str, Any]:
        path = self.path / "champion.json"
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise RunError(self.path, "no champion.json: not a run folder, or no generation "
                                      "finished yet") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise RunError(path, f"unreadable champion ({exc}; expected the UTF-8 JSON evosub "
                                 "evolve writes)") from None
        except RecursionError:
            raise RunError(path, "nested too deeply: not an evosub champion file (expected the "
                                 "JSON evosub evolve writes, a few levels deep)") from None
        if not isinstance(data, dict) or data.get("kind") != CHAMPION_KIND:
            raise RunError(path, "not an evosub champion file (expected the JSON evosub evolve "
                                 "writes)")
        for key, kind in _CHAMPION_FIELDS.items():
            if not isinstance(data.get(key), kind) or isinstance(data.get(key), bool):
                raise RunError(path, f"{key}: got {data.get(key)!r} (expected "
                                     f"{_KIND_NAMES[kind]})")
        if data.get("schema_version") != CHAMPION_SCHEMA:
            raise RunError(path, f"unknown champion schema_version {data.get('schema_version')!r}")
        if "sha256" in data:  # champions written before the checksum have none
            body = {k: v for k, v in data.items() if k != "sha256"}
            if _digest(_canonical(body)) != data["sha256"]:
                raise RunError(path, "checksum mismatch: the file was changed after the run "
                                     "wrote it (expected the champion evosub evolve wrote)")
        return data


def _cell(value: Any) -> Any:
    if isinstance(value, float):
        return repr(value)  # exact: a resumed run's metrics compare equal as text
    return value
