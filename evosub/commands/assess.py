"""``evosub assess RUN_DIR``: a run's champion on fresh episodes — its fitness and what it did.

Fitness alone let a degenerate strategy pass as reproduced (issue 11): a recharge champion that
camps at the charger scores. ``assess`` plays the champion on ``episodes`` episodes evolution
never saw — seeds ``first_seed …  first_seed + episodes − 1`` (default from 1000, as the
reference tests' fresh episodes), epoch ``i mod epochs`` for episode ``i`` — all in one world
batch, scores each with the run's task exactly as evolution did, and measures its behaviour
(:mod:`evosub.worlds.behaviour`) from the same episodes. It prints a table, one row per episode
and the mean and standard deviation of every column, and writes ``RUN_DIR/assess.json``.

Episode ``i`` depends on its seed and epoch alone, never on how many episodes are played
beside it, so ``--episodes 5`` repeats the first five rows of ``--episodes 20`` and the same
command twice writes the same file.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from evosub.commands.arguments import ASSESS_EPISODES, FIRST_SEED, REPLAY_ENGINE
from evosub.errors import SpecError
from evosub.files import write_text
from evosub.run.champion import load_champion
from evosub.run.evaluate import ChunkEvaluator
from evosub.run.folder import RunError
from evosub.worlds.behaviour import CELL, FULL_CHARGE, Behaviour
from evosub.worlds.engines import ENGINES, unknown_engine
from evosub.worlds.scene import SceneSpec

ASSESS_FILE = "assess.json"
ASSESS_KIND = "evosub.assess"  # written into assess.json: never rename
ASSESS_SCHEMA = 1

_HEADERS = {
    "fitness": "fitness", "coverage": "coverage", "cells": "cells",
    "charger_visits": "visits", "full_recharges": "full", "charger_seconds": "on_chg_s",
    "charger_share": "on_chg", "laps": "laps", "winding": "winding", "grasps": "grasps",
    "objects_grasped": "grasped", "objects_outside": "outside",
}
_FORMATS = {"fitness": ".4f", "coverage": ".2f", "charger_seconds": ".1f",
            "charger_share": ".2f", "winding": "+.2f"}


@dataclass(frozen=True, eq=False)
class Assessment:
    """A champion's fitness and behaviour on fresh episodes (arrays are ``(episodes,)``)."""

    experiment: str
    stage: str
    task: str
    engine: str
    steps: int
    evolved_fitness: float
    seeds: tuple[int, ...]
    epochs: tuple[int, ...]
    fitness: np.ndarray
    behaviour: Behaviour | None

    def columns(self) -> dict[str, np.ndarray]:
        """``{metric: (episodes,)}``: the fitness, then the behaviour metrics of the scene."""
        return {"fitness": self.fitness, **(self.behaviour.table() if self.behaviour else {})}

    def summary(self) -> dict[str, dict[str, float]]:
        """Mean and standard deviation of every column over the episodes (``ddof=0``: the
        spread of these episodes, as the reference tests print it)."""
        return {k: {"mean": float(np.mean(v)), "sd": float(np.std(v))}
                for k, v in self.columns().items()}

    def lines(self) -> list[str]:
        """The printed report: a heading, one row per episode, then ``mean`` and ``sd``."""
        cols = self.columns()
        first, last = self.seeds[0], self.seeds[-1]
        fit = self.summary()["fitness"]
        out = [f"{self.experiment} champion (stage {self.stage}, evolved fitness "
               f"{self.evolved_fitness:.4f}) on {len(self.seeds)} fresh episode(s), seeds "
               f"{first}..{last}, {self.engine}: {self.task} {fit['mean']:.4f} ± "
               f"{fit['sd']:.4f} ({self.steps} steps at most)"]
        out += [f"  {entry}" for entry in self._legend(cols)]
        widths = {k: max(len(_HEADERS.get(k, k)), 8) for k in cols}
        out.append(f"{'episode':>7} {'seed':>6} {'epoch':>5} "
                   + " ".join(f"{_HEADERS.get(k, k):>{widths[k]}}" for k in cols))
        for i, (seed, epoch) in enumerate(zip(self.seeds, self.epochs)):
            cells = " ".join(f"{_cell(k, v[i]):>{widths[k]}}" for k, v in cols.items())
            out.append(f"{i:>7} {seed:>6} {epoch:>5} {cells}")
        for stat in ("mean", "sd"):
            cells = " ".join(f"{_cell(k, s[stat], stat=stat):>{widths[k]}}"
                             for k, s in self.summary().items())
            out.append(f"{stat:>7} {'':>6} {'':>5} {cells}")
        return out

    def _legend(self, cols: dict[str, np.ndarray]) -> list[str]:
        """What the short column names of this scene's metrics mean."""
        out = []
        if "coverage" in cols and self.behaviour is not None:
            out.append(f"coverage: share of the {self.behaviour.cells_total} cells of {CELL:g} m")
        if "full_recharges" in cols:
            out.append(f"full: recharges to {FULL_CHARGE:g}; on_chg: share of the episode on "
                       "the charger")
        if "laps" in cols:
            out.append("laps: whole laps either way; winding: net turns, + counter-clockwise")
        if "grasps" in cols:
            out.append("grasped: objects held; outside: of those, released outside the arena")
        return out

    def as_dict(self) -> dict[str, Any]:
        """What ``assess.json`` holds: JSON numbers only, no pickles."""
        cols = self.columns()
        rows = [{"seed": s, "epoch": e, **{k: v[i].item() for k, v in cols.items()}}
                for i, (s, e) in enumerate(zip(self.seeds, self.epochs))]
        out: dict[str, Any] = {
            "kind": ASSESS_KIND, "schema_version": ASSESS_SCHEMA,
            "experiment": self.experiment, "stage": self.stage, "task": self.task,
            "engine": self.engine, "steps": self.steps,
            "evolved_fitness": self.evolved_fitness,
            "first_seed": self.seeds[0], "episodes": len(self.seeds),
        }
        if self.behaviour is not None:
            out["behaviour"] = {"cell": CELL, "cells_total": self.behaviour.cells_total,
                                "full_charge": FULL_CHARGE,
                                "control_dt": self.behaviour.control_dt}
        out.update(per_episode=rows, summary=self.summary())
        return out


def _cell(key: str, value: Any, stat: str | None = None) -> str:
    """One table cell: an episode's value (counts as integers), or a column's mean or sd."""
    form = _FORMATS.get(key)
    if form is None:
        return f"{float(value):.2f}" if stat else str(int(value))
    return format(float(value), form.lstrip("+") if stat == "sd" else form)


def _check(folder: Path, episodes: int, engine: str, first_seed: int) -> None:
    """Bad input as one line each (a :class:`SpecError`), before anything is loaded."""
    if not folder.exists():
        raise RunError(folder, "no such folder (evosub assess takes a run folder)")
    if not folder.is_dir():
        raise RunError(folder, "not a folder: evosub assess takes a run folder, as written by "
                               "evosub evolve --out DIR")
    if episodes < 1:
        raise SpecError("--episodes", 0, "", f"must be >= 1, got {episodes}")
    if first_seed < 0:
        raise SpecError("--first-seed", 0, "", f"must be >= 0, got {first_seed}")
    if engine not in ENGINES:
        raise SpecError("--engine", 0, "", unknown_engine(engine))


def assess_run(
    folder: str | Path,
    episodes: int = ASSESS_EPISODES,
    engine: str = REPLAY_ENGINE,
    first_seed: int = FIRST_SEED,
) -> Assessment:
    """Play the champion of run folder ``folder`` on fresh episodes (see the module doc)."""
    path = Path(folder)
    _check(path, episodes, engine, first_seed)
    champion = load_champion(path)
    setup = replace(champion.setup, engine=engine)
    seeds = tuple(range(first_seed, first_seed + episodes))
    epochs = tuple(i % setup.plan.epochs for i in range(episodes))
    evaluator = ChunkEvaluator(setup)
    try:
        fitness, behaviour = evaluator.assess(
            np.tile(champion.genes, (episodes, 1)), list(seeds), list(epochs))
    finally:
        evaluator.close()
    record = champion.record
    return Assessment(
        experiment=str(record.get("experiment", champion.experiment.spec.name)),
        stage=str(record.get("stage", champion.stage)),
        task=setup.task.name,
        engine=engine if isinstance(setup.world, SceneSpec) else "its own numpy world",
        steps=setup.plan.steps,
        evolved_fitness=float(record["fitness"]),
        seeds=seeds,
        epochs=epochs,
        fitness=fitness,
        behaviour=behaviour,
    )


def write_assessment(assessment: Assessment, folder: str | Path) -> Path:
    """Write ``folder/assess.json`` atomically."""
    text = json.dumps(assessment.as_dict(), indent=2, allow_nan=False)
    return write_text(Path(folder) / ASSESS_FILE, text + "\n")


def cmd_assess(args: argparse.Namespace) -> int:
    """``evosub assess DIR``: print the table, write ``DIR/assess.json``."""
    result = assess_run(args.dir, episodes=args.episodes, engine=args.engine,
                        first_seed=args.first_seed)
    for line in result.lines():
        print(line)
    print(f"  wrote {write_assessment(result, args.dir)}")
    return 0
