"""Analysis of a co-evolution run: the relative-performance index and the master tournament.

- :func:`run_index` is the evolution-and-learning chapter's r_i^c of one run (§1.4): from each
  role's population mean per generation (``ROLE/metrics.csv``), generations where the first
  role's exceeds the second's minus those where it is lower, in [−100, 100]
  (:func:`evosub.evolution.coevolution.relative_performance`). The paper's mean fitness is the
  one its fig. 1.13 plots ("average population fitness"), so that is the one compared.
- :func:`master_tournament` plays every generation's champion of the first role against every
  generation's champion of the second (``ROLE/champions.npz``), ``trials`` tournaments each,
  seeded ``SeedSequence([run_seed, CIAO_TAG, i, j, trial])`` — apart from every evolution
  meeting — and returns the first role's mean fitness ``(G1, G2)`` and the second's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evosub.evolution.coevolution import relative_performance
from evosub.run.coevolve import load_run_roles
from evosub.run.folder import RunError, RunFolder
from evosub.run.meetings import MeetingEvaluator, meeting_setup
from evosub.spec.roles import RolesExperiment
from evosub.worlds.engines import world_batch

CIAO_TAG = 2**32 - 6
"""Second entry of a master-tournament meeting's seed."""


@dataclass(frozen=True)
class Champions:
    """Every generation's champion of one role: ``genes (G, L)``, ``fitness (G,)``."""

    genes: np.ndarray
    fitness: np.ndarray
    generations: np.ndarray


def read_champions(folder: Path, role: str) -> Champions:
    path = folder / role / "champions.npz"
    try:
        with np.load(path, allow_pickle=False) as npz:
            return Champions(npz["genes"], npz["fitness"], npz["generations"])
    except FileNotFoundError:
        raise RunError(path, "missing: no generation of this role finished yet") from None
    except (OSError, ValueError, KeyError) as exc:
        raise RunError(path, f"unreadable ({exc}; expected the champions evosub evolve "
                             "writes)") from None


def two_roles(experiment: RolesExperiment, folder: Path) -> tuple[str, str]:
    names = experiment.names
    if len(names) != 2:
        raise RunError(folder, f"has {len(names)} roles (expected two for a master tournament)")
    return names[0], names[1]


def run_index(folder: str | Path) -> float:
    """The run's relative-performance index from its roles' population means."""
    folder = Path(folder)
    first, second = two_roles(load_run_roles(RunFolder(folder)), folder)
    a = [r["mean"] for r in RunFolder(folder / first).read_metrics()]
    b = [r["mean"] for r in RunFolder(folder / second).read_metrics()]
    n = min(len(a), len(b))
    if n == 0:
        raise RunError(folder, "no finished generation to compare")
    return relative_performance(np.asarray(a[:n]), np.asarray(b[:n]))


@dataclass(frozen=True)
class Tournament:
    """A master tournament: ``first[i, j]`` / ``second[i, j]`` are the roles' mean fitness when
    champion ``generations[0][i]`` of ``names[0]`` met champion ``generations[1][j]`` of
    ``names[1]``."""

    names: tuple[str, str]
    first: np.ndarray
    second: np.ndarray
    generations: tuple[np.ndarray, np.ndarray]


def master_tournament(folder: str | Path, trials: int = 1, engine: str | None = None,
                      every: int = 1,
                      tick: Callable[[int, int], None] | None = None) -> Tournament:
    """Champion ``i`` of the first role against champion ``j`` of the second (every
    ``every``-th generation of each), ``trials`` tournaments each; ``tick(done, total)``
    after every world batch."""
    folder = Path(folder)
    experiment = load_run_roles(RunFolder(folder))
    first, second = two_roles(experiment, folder)
    a, b = read_champions(folder, first), read_champions(folder, second)
    ia, ib = np.arange(0, len(a.fitness), every), np.arange(0, len(b.fitness), every)
    setup = meeting_setup(experiment)
    if engine is not None:
        setup = setup.with_engine(engine)
    seed = experiment.spec.evolution.seed
    rows = [(i, j, t) for i in ia for j in ib for t in range(trials)]
    genes_a = a.genes[[i for i, _, _ in rows]]
    genes_b = b.genes[[j for _, j, _ in rows]]
    seeds = [np.random.SeedSequence([seed, CIAO_TAG, int(i), int(j), t]) for i, j, t in rows]
    evaluator = MeetingEvaluator(setup)
    out = np.empty((len(rows), 2))
    try:
        size = world_batch(setup.engine, setup.batch)
        for start in range(0, len(rows), size):
            stop = min(start + size, len(rows))
            out[start:stop] = evaluator.play([genes_a[start:stop], genes_b[start:stop]],
                                             seeds[start:stop])
            if tick is not None:
                tick(stop, len(rows))
    finally:
        evaluator.close()
    shape = (len(ia), len(ib), trials)
    return Tournament((first, second), out[:, 0].reshape(shape).mean(axis=2),
                      out[:, 1].reshape(shape).mean(axis=2), (a.generations[ia], b.generations[ib]))
