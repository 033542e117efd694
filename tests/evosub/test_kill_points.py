"""``kill -9`` at every write of a run, and a worker killed inside its chunk: the real CLI in a
process of its own dies exactly there (:mod:`evosub.faults`), nothing on disk is corrupt, and
``evosub resume`` finishes the run bit-identically to one never disturbed.

A run of 2 generations writes, in order: ``spec.yaml``; per generation ``ckpt-NNNNNN.npz``,
``ckpt-NNNNNN.json``, ``metrics.csv``, ``champion.genome.json``, ``champion.json``; at the
stage's end ``fitness.png``; at the run's end ``metrics.csv``, ``champion.genome.json``,
``champion.json``, ``fitness.png`` and ``finished.json``. Each write has two points: its
temporary copy complete but not yet renamed (``before``), and renamed (``after``).

``make test`` kills one run again and again down a chain of points that covers every kind of
file (each resume is killed at the next point); ``-m slow`` kills a fresh run at every point.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from run_folder import champion, metrics

from evosub.run.folder import RunFolder

EVOSUB = [sys.executable, "-m", "evosub.cli"]
TINY = ["--generations", "2", "--population", "4", "--set", "episode.steps=20",
        "--set", "evolution.trials=1", "--set", "evolution.validation=null", "-q"]
# every atomic write of TINY's run, in order: (file, how many times it is written)
WRITES = [("spec.yaml", 1), ("ckpt-000001.npz", 1), ("ckpt-000001.json", 1),
          ("ckpt-000002.npz", 1), ("ckpt-000002.json", 1), ("metrics.csv", 3),
          ("champion.genome.json", 3), ("champion.json", 3), ("fitness.png", 2),
          ("finished.json", 1)]
EVERY_POINT = [f"{when}:{name}@{n}" for name, times in WRITES for n in range(1, times + 1)
               for when in ("before", "after")]
# make test: one run killed at each in turn, each resume continuing from what the kill left
CHAIN = ["after:spec.yaml@1", "before:ckpt-000001.json@1", "after:metrics.csv@1",
         "after:ckpt-000002.npz@1", "before:champion.genome.json@1", "before:champion.json@1",
         "after:fitness.png@1", "before:finished.json@1"]


def cli(*args: str, fault: str | None = None, count: Path | None = None
        ) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("EVOSUB_FAULT")}
    if fault is not None:
        assert count is not None
        count.unlink(missing_ok=True)
        env.update(EVOSUB_FAULT=fault, EVOSUB_FAULT_COUNT=str(count))
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=600,
                          env=env)


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("kill") / "reference"
    done = cli("evolve", "recharge", "--out", str(out), *TINY)
    assert done.returncode == 0, done.stderr
    return out


def killed_at(folder: Path, point: str, done: subprocess.CompletedProcess) -> None:
    """The process died by SIGKILL at ``point``: a ``before`` kill left the file's temporary
    copy, an ``after`` kill none (the file itself is whole: :func:`intact`)."""
    assert done.returncode == -9, (point, done.returncode, done.stderr)
    when, name = point.split("@")[0].split(":")
    where = folder / "checkpoints" if name.startswith("ckpt-") else folder
    left = list(where.glob(f".{name}.*.tmp"))
    assert bool(left) == (when == "before"), (point, left)
    if when == "after":
        assert (where / name).exists(), point


def intact(folder: Path) -> None:
    """Every file the run wrote is whole and passes its own checks; only temporary copies
    may be half-made."""
    run = RunFolder(folder)
    if run.spec_path.exists():
        assert isinstance(yaml.safe_load(run.spec_path.read_text()), dict)
    if (folder / "metrics.csv").exists():
        rows = run.read_metrics()
        assert [r["generation"] for r in rows] == list(range(len(rows)))
    if (folder / "champion.json").exists():
        run.read_champion()  # checksum and fields
    if (folder / "champion.genome.json").exists():
        json.loads((folder / "champion.genome.json").read_text())
    if (folder / "fitness.png").exists():
        png = (folder / "fitness.png").read_bytes()
        assert png.startswith(b"\x89PNG\r\n\x1a\n") and png.endswith(b"IEND\xaeB`\x82")
    if (folder / "finished.json").exists():
        assert json.loads((folder / "finished.json").read_text())["generations"] == 2
    for ckpt in sorted((folder / "checkpoints").glob("ckpt-*.json")):
        run._read(int(ckpt.stem.split("-")[1]))  # every checkpoint whole, not only the newest


def same_run(folder: Path, reference: Path) -> None:
    """What a resumed run finished with equals the undisturbed run, bit for bit (wall times
    aside), and nothing temporary is left."""
    assert metrics(folder) == metrics(reference)
    assert champion(folder) == champion(reference)
    for name in ("champion.json", "champion.genome.json", "finished.json"):
        assert (folder / name).read_bytes() == (reference / name).read_bytes(), name
    ours, theirs = RunFolder(folder).load_checkpoint(), RunFolder(reference).load_checkpoint()
    assert ours.path.name == theirs.path.name == "ckpt-000002.json"
    assert _timeless(ours.meta) == _timeless(theirs.meta)
    assert ours.arrays.keys() == theirs.arrays.keys()
    for key in ours.arrays:
        np.testing.assert_array_equal(ours.arrays[key], theirs.arrays[key], err_msg=key)
    assert not list(folder.rglob("*.tmp"))
    intact(folder)


def _timeless(meta: dict) -> dict:
    out = {k: v for k, v in meta.items() if k != "elapsed"}
    out["metrics"] = [{k: v for k, v in row.items() if k != "seconds"} for row in meta["metrics"]]
    return out


def _resume_after(point: str, folder: Path, reference: Path) -> None:
    done = cli("resume", str(folder), "-q")
    if point.startswith("before:spec.yaml"):  # nothing of the run was written: evolve again
        assert done.returncode == 2 and "no spec.yaml" in done.stderr, done.stderr
        done = cli("evolve", "recharge", "--out", str(folder), *TINY)
        assert done.returncode == 0, done.stderr
    elif point.startswith("after:finished.json"):  # the run was whole: nothing to do
        assert done.returncode == 2 and "already finished" in done.stderr, done.stderr
    else:
        assert done.returncode == 0, (point, done.stderr)
    same_run(folder, reference)


def test_a_run_killed_again_and_again_down_its_writes_resumes_to_the_same_result(
        reference, tmp_path):
    out, count = tmp_path / "run", tmp_path / "count"
    for i, point in enumerate(CHAIN):
        args = ("evolve", "recharge", "--out", str(out), *TINY) if i == 0 else (
            "resume", str(out), "-q")
        done = cli(*args, fault=point, count=count)
        killed_at(out, point, done)
        intact(out)
    _resume_after("", out, reference)


def test_the_chain_reaches_every_kind_of_file():
    names = {p.split(":")[1].split("@")[0] for p in CHAIN}
    kinds = {n.split("-")[0] if n.startswith("ckpt-") else n for n in names}
    assert kinds == {"ckpt", *(n for n, _ in WRITES if not n.startswith("ckpt-"))}
    assert {p.split(":")[0] for p in CHAIN} == {"before", "after"}


@pytest.mark.slow
@pytest.mark.parametrize("point", EVERY_POINT)
def test_kill_at_every_write_then_resume_gives_the_same_run(point, reference, tmp_path):
    out = tmp_path / "run"
    done = cli("evolve", "recharge", "--out", str(out), *TINY, fault=point,
               count=tmp_path / "count")
    killed_at(out, point, done)
    intact(out)
    _resume_after(point, out, reference)


def test_a_worker_killed_inside_its_chunk_changes_nothing(reference, tmp_path):
    """``--workers 2``: the third chunk's worker SIGKILLs itself after its first control step;
    it is replaced, its chunk evaluated again, and the run ends as the undisturbed one (which
    ran in one process: the worker count changes nothing either)."""
    out, count = tmp_path / "run", tmp_path / "count"
    done = cli("evolve", "recharge", "--out", str(out), *TINY, "--workers", "2",
               fault="during:chunk@3", count=count)
    assert done.returncode == 0, done.stderr
    assert count.stat().st_size == 5  # 2 chunks a generation, and the killed one once more
    lost = [line for line in done.stderr.splitlines() if "replacing it" in line]
    assert len(lost) == 1 and "died (exit code -9)" in lost[0], done.stderr
    same_run(out, reference)
    with (out / "metrics.csv").open() as f:
        assert [row["evaluations"] for row in csv.DictReader(f)] == ["4", "4"]
