"""The whole fuzz sweep (every variant of :mod:`fuzz_inputs`), fast enough to finish.

Each variant is still answered by the CLI in a process of its own, reading its real stderr
(file descriptor 2, so text printed by C code counts too) and its real exit status — but the
process is a ``fork`` of one that has imported the CLI once, not a fresh interpreter: ~7,400
interpreter start-ups take hours on a loaded 2-core machine, a fork takes milliseconds.
``evosub validate`` loads neither pybullet nor matplotlib (test_cli_process.py), so nothing a
fresh process would print at start-up is missed; a variant that makes the child import more
imports it in the child, fresh. ``make test``'s sample (test_fuzz_cli.py) runs real
``python -m evosub.cli`` processes.

The variants are taken in one fixed shuffled order, so a sweep stopped part-way is a uniform
sample of them all. Run as a script for a shard of the sweep, one JSON line per variant::

    python tests/evosub/fuzz_sweep.py --shard 0/2 --out sweep-0.jsonl

``--evolve`` goes one step further for every experiment ``validate`` accepts: it runs ``evosub
evolve`` on it at the smoke budget (``EVOSUB_SMOKE=1``: one generation, 20-step trials), because
a file ``validate`` calls valid must also run — an ``evolve`` that then fails, or refuses what
``validate`` accepted, is a check that ran too late; so is a run that ends but counted a NaN or
infinite fitness in its ``metrics.csv``.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import random
import re
import shutil
import signal
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fuzz_inputs import SHIPPED, Variant, all_variants, place  # noqa: E402

import evosub.commands.validate  # noqa: E402,F401 - loaded once, before the forks
from evosub.cli import main as cli_main  # noqa: E402

TIMEOUT = 60.0
"""Seconds per variant, as test_fuzz_cli.py: a hang or a run started is a failure."""

EVOLVE_TIMEOUT = 600.0
"""Seconds for a smoke-budget ``evolve`` of an accepted variant (a stage-2 experiment first
pretrains and evolves stage 1)."""

EVOLVED_KINDS = ("experiment", "co-evolution experiment", "fleet experiment")
"""The kinds of file ``evosub evolve`` runs; studies, scenes and robot models are only validated."""


@dataclass(frozen=True)
class Answer:
    """What the CLI did with one variant."""

    code: int  # exit status; -9 for a child killed at the time bound
    stderr: str
    seconds: float


def _child(argv: list[str], err_path: str) -> None:
    """In the forked child: the CLI's ``main`` with fd 1 discarded and fd 2 into a file."""
    try:
        err = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(err, 2)
        code = cli_main(argv)
    except SystemExit as exc:  # argparse, as in a real process
        code = exc.code if isinstance(exc.code, int) else 1
    except BaseException:  # noqa: BLE001 - what an uncaught exception prints, then exit 1
        traceback.print_exc()
        code = 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
    os._exit(code)


def _evolve_child(path: str, out: str, err_path: str) -> None:
    """In the forked child: ``evosub evolve PATH`` at the smoke budget if PATH is an experiment,
    else exit 0 at once (there is nothing to evolve)."""
    from evosub.commands.validate import validate_file

    os.environ["EVOSUB_SMOKE"] = "1"
    if validate_file(path) not in EVOLVED_KINDS:
        os._exit(SKIPPED)
    _child(["evolve", path, "--out", out, "--workers", "1", "-q"], err_path)


SKIPPED = 3
"""The child's exit status for a file ``evolve`` does not run (a study, a scene, a robot)."""


def answer(argv: list[str], timeout: float = TIMEOUT, evolve_out: str | None = None) -> Answer:
    """Run ``evosub ARGV`` in a forked child of this process and collect what it printed; with
    ``evolve_out``, ARGV is ``[PATH]`` and the child evolves PATH into that folder instead."""
    with tempfile.NamedTemporaryFile(suffix=".stderr", delete=False) as f:
        err_path = f.name
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:
        if evolve_out is None:
            _child(argv, err_path)
        else:
            _evolve_child(argv[0], evolve_out, err_path)
    code = None
    while code is None:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            code = os.waitstatus_to_exitcode(status)
        elif time.monotonic() - start > timeout:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            code = -9
        else:
            time.sleep(0.005)
    seconds = time.monotonic() - start
    stderr = Path(err_path).read_bytes().decode("utf-8", "replace")
    os.unlink(err_path)
    return Answer(code, stderr, seconds)


def judge(variant: Variant, path: Path, got: Answer) -> str | None:
    """``None`` if the answer keeps the promise, else what broke it (test_fuzz_cli.check)."""
    lines = got.stderr.splitlines()
    if "Traceback" in got.stderr:
        return "traceback"
    if got.code == 0:
        return "accepted, but must be refused" if variant.must_refuse else None
    if got.code != 2:
        return f"exit {got.code}"
    if len(lines) != 1:
        return f"{len(lines)} lines"
    if not re.match(re.escape(str(path)) + r"(:\d+)?: \S", lines[0]):
        return "not FILE:LINE:"
    if "expected" not in lines[0]:
        return "no 'expected'"
    return None


def judge_evolve(got: Answer) -> str | None:
    """``None`` if a smoke ``evolve`` of a file ``validate`` accepted ran to the end."""
    if "Traceback" in got.stderr:
        return "evolve traceback"
    if got.code == 2:
        return "validate accepts, evolve refuses"
    if got.code not in (0, SKIPPED):
        return f"evolve exit {got.code}"
    return None


def nonfinite_rows(run: Path) -> list[str]:
    """The metrics rows of a finished run (``metrics.csv``, or each role's) that counted a NaN or
    infinite fitness, or whose best or mean is not finite: a run that exits 0 can still have scored
    garbage, and a value ``validate`` let through is then the likeliest cause."""
    bad = []
    for path in sorted(run.rglob("metrics.csv")):
        with path.open(encoding="utf-8") as f:
            for row in csv.DictReader(f):
                count = row.get("nonfinite") or "0"
                values = [(row.get(k) or "0").lower() for k in ("best", "mean")]
                if count != "0" or {"nan", "inf", "-inf"} & set(values):
                    bad.append(f"{path.relative_to(run)}: {row}")
    return bad


def warm_up() -> None:
    """Validate every shipped file once in this process, so the modules ``validate`` needs are
    loaded before the forks: each child then runs the code as it was when the sweep started,
    and a long sweep is not changed half-way by edits to the source."""
    for path in SHIPPED:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            cli_main(["validate", str(path)])


def sweep(shard: int, shards: int, out: Path, tmp: Path, first: int = 0,
          may_accept: bool = False, evolve: bool = False) -> dict[str, int]:
    warm_up()
    if evolve:  # the runner's modules too, so each evolving child starts from a warm process
        import evosub.commands.runs  # noqa: F401
    counts: dict[str, int] = {}
    variants = all_variants()
    order = random.Random(16).sample(range(len(variants)), len(variants))
    if may_accept:  # only the variants a valid file can come from: where "valid" answers live
        order = [i for i in order if not variants[i].must_refuse]
    with out.open("w", encoding="utf-8") as log:
        for i in order[first:][shard::shards]:
            variant = variants[i]
            path = place(variant, tmp / f"v{i}")
            got = answer(["validate", str(path)])
            broke = judge(variant, path, got)
            outcome = broke or ("ok" if got.code == 0 else "refused")
            if evolve and outcome == "ok":
                got = answer([str(path)], EVOLVE_TIMEOUT, evolve_out=str(tmp / f"run{i}"))
                outcome = judge_evolve(got) or ("evolved" if got.code == 0 else "ok")
                bad = nonfinite_rows(tmp / f"run{i}") if outcome == "evolved" else []
                if bad:
                    outcome = "evolved with non-finite fitness"
                    got = Answer(got.code, got.stderr + "\n".join(bad[:3]), got.seconds)
                shutil.rmtree(tmp / f"run{i}", ignore_errors=True)
            counts[outcome] = counts.get(outcome, 0) + 1
            log.write(json.dumps({"i": i, "id": variant.id, "must_refuse": variant.must_refuse,
                                  "outcome": outcome, "code": got.code,
                                  "seconds": round(got.seconds, 3),
                                  "stderr": got.stderr[-600:]}) + "\n")
            log.flush()
    return counts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shard", default="0/1",
                        help="K/N: every N-th variant from the K-th, in the sweep's order")
    parser.add_argument("--out", type=Path, required=True, help="JSON lines, one per variant")
    parser.add_argument("--first", type=int, default=0,
                        help="skip this many variants of the order (a sweep continued)")
    parser.add_argument("--may-accept", action="store_true",
                        help="only the variants the CLI may accept (must_refuse false)")
    parser.add_argument("--evolve", action="store_true",
                        help="also evolve every accepted experiment at the smoke budget")
    args = parser.parse_args()
    shard, shards = (int(x) for x in args.shard.split("/"))
    with tempfile.TemporaryDirectory() as tmp:
        counts = sweep(shard, shards, args.out, Path(tmp), args.first, args.may_accept,
                       args.evolve)
    print(json.dumps(counts, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
