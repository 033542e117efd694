"""``evosub pretrain``: train the adaptive modules of an architecture before evolution.

The evolution-and-learning chapter trains its adaptive modules (wander, obstacle avoidance, object
identification) on their own before evolution starts. This runs an
experiment's architecture for a long episode in a batch of worlds with the
battery kept full (pretraining is not about energy), then, for each adaptive
module, picks the batch entry whose performance indicator ended highest and
writes its learned state — the ``pretrained:`` block a module takes in YAML.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evosub.arbitration import Controller
from evosub.behaviours import Generator, Module
from evosub.commands.episode import run_episode
from evosub.commands.progress import ProgressDisplay
from evosub.files import write_text
from evosub.spec.experiment import Experiment


@dataclass(frozen=True)
class Pretrained:
    module: str
    performance: float
    state: dict[str, list]
    path: Path
    curve: list[float]  # the chosen entry's indicator, sampled every `every` steps
    accuracy: float | None  # balanced accuracy on all the robots' experience, if kept


def adaptive_modules(controller: Controller) -> list[Module]:
    """The modules whose generators learn (they override ``export_state``)."""
    return [
        m for m in controller.modules
        if type(m.generator).export_state is not Generator.export_state
    ]


def pretrain(
    experiment: Experiment,
    out: str | Path,
    steps: int | None = None,
    batch: int = 8,
    seed: int | None = None,
    modules: list[str] | None = None,
    every: int = 100,
    display: ProgressDisplay | None = None,
) -> list[Pretrained]:
    """Pretrain and write ``OUT/<module>.json`` for every (chosen) adaptive module;
    ``display`` shows the steps done and the time left (a pretraining takes minutes)."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    steps = experiment.spec.episode.steps if steps is None else steps
    seed = experiment.spec.episode.seed if seed is None else seed
    with experiment.make_world(batch) as world:
        controller = experiment.make_controller()
        chosen = [m for m in adaptive_modules(controller) if modules is None or m.name in modules]
        if modules is not None:
            missing = set(modules) - {m.name for m in chosen}
            if missing:
                names = ", ".join(m.name for m in adaptive_modules(controller)) or "none"
                raise ValueError(
                    f"not adaptive modules here: {sorted(missing)} (adaptive: {names})"
                )
        curves: dict[str, list[np.ndarray]] = {m.name: [] for m in chosen}

        tick = None if display is None else display.counter("pretrain", steps, "steps")

        def keep_charged(t: int, obs: dict, commands: dict) -> None:
            world.set_battery(1.0)
            if tick is not None:
                tick(t + 1)
            if t % every == 0 or t == steps - 1:
                for m in chosen:
                    curves[m.name].append(_indicator(m, batch))

        for m in chosen:
            if hasattr(m.generator, "keep_experience"):
                m.generator.keep_experience = True
        seeds = [np.random.SeedSequence([seed, i]) for i in range(batch)]
        run_episode(world, controller, seeds, steps, on_step=keep_charged)
        if display is not None:
            display.finish()
        results = []
        for m in chosen:
            indicator = curves[m.name][-1]
            experience = getattr(m.generator, "experience", None)
            if experience and hasattr(m.generator, "consolidate"):
                state, accuracy, best = _consolidate(m, experience), None, -1
                accuracy = state.pop("held_out_accuracy")
                explored = state.pop("explored")
            else:
                best = int(np.argmax(indicator))
                state = {k: np.asarray(v)[best] for k, v in m.generator.export_state().items()}
                accuracy, explored = None, None
            state = {k: np.asarray(v, dtype=float).tolist() for k, v in state.items()}
            record = {
                "module": m.name,
                "experiment": experiment.spec.name,
                "steps": steps,
                "robots": batch,
                "entry": best,  # -1: consolidated from every robot's experience
                "performance": float(indicator.mean() if best < 0 else indicator[best]),
                "held_out_balanced_accuracy": accuracy,
                "explored": explored,
                "state": state,
            }
            path = write_text(folder / f"{m.name}.json", json.dumps(record, indent=1) + "\n")
            curve = [float(c.mean() if best < 0 else c[best]) for c in curves[m.name]]
            results.append(Pretrained(m.name, record["performance"], state, path, curve, accuracy))
    return results


def _consolidate(module: Module, experience: list) -> dict:
    """Weights fitted to every robot's experience; accuracy judged on held-out probes.

    Even-numbered probes fit a classifier whose balanced accuracy (both
    classes weighted equally) is measured on the odd ones; the weights kept
    are then fitted to all of them.
    """
    x = np.concatenate([e[0] for e in experience])
    y = np.concatenate([e[1] for e in experience]) > 0.5
    if y.all() or not y.any():
        raise ValueError(f"{module.name}: the robots explored only one kind of thing; "
                         "pretrain for more steps")
    learner = module.generator
    fit = learner.consolidate(x[0::2], y[0::2])
    predicted = x[1::2] @ fit > 0.0
    test = y[1::2]
    accuracy = 0.5 * (predicted[test].mean() + (~predicted[~test]).mean())
    return {
        "weights": learner.consolidate(x, y),
        "held_out_accuracy": float(accuracy),
        "explored": [int(y.sum()), int((~y).sum())],
    }


def _indicator(module: Module, batch: int) -> np.ndarray:
    window = getattr(module.generator, "window", None)
    if window is None:
        return np.zeros(batch)
    return np.asarray(window.mean, dtype=float).copy()
