"""Speed-up of N worker processes over one, on the kinematic engine, end to end.

Usage: ``python benchmarks/workers.py [EXPERIMENT ...] [--generations G] [--workers N]``

Runs ``evosub evolve EXPERIMENT`` (its own episode engine; validation off, so only the
evaluation the workers share is timed) for ``G`` generations with 1 worker and with ``N``, and
compares the wall time of a generation (``metrics.csv``'s ``seconds``, median over generations
1 … G−1: generation 0 also builds the worlds and loads the compiled kernel). The generation is
split into one contiguous chunk per worker (``evosub.run.evaluate.Evaluator``), so the ideal is
N×; what is lost goes to the parent's selection and breeding, pickling genomes and results,
and the per-step Python cost each worker pays on half the batch. Meaningful only on an
otherwise idle machine: the script prints the load average it started with.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np


def generation_seconds(experiment: str, workers: int, generations: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        subprocess.run(
            [sys.executable, "-m", "evosub.cli", "evolve", experiment, "--out", str(out),
             "--generations", str(generations), "--workers", str(workers), "-q",
             "--set", "evolution.validation=null"],
            check=True,
        )
        with (out / "metrics.csv").open() as f:
            seconds = [float(row["seconds"]) for row in csv.DictReader(f)]
    return float(np.median(seconds[1:]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiments", nargs="*", default=["recharge", "ctrnn_tmaze"])
    parser.add_argument("--generations", type=int, default=6)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    load = os.getloadavg()[0]
    print(f"evosub bench: {args.workers} workers against 1, kinematic engine, wall time per "
          f"generation (load average at start {load:.2f} on {os.cpu_count()} CPUs)")
    for name in args.experiments:
        one = generation_seconds(name, 1, args.generations)
        many = generation_seconds(name, args.workers, args.generations)
        print(f"  {name:12s} 1 worker {one:6.2f} s   {args.workers} workers {many:6.2f} s   "
              f"speed-up {one / many:4.2f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
