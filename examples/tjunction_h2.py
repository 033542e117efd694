"""The CTRNN paper §4.1: set one hidden neuron's initial state and watch the T-junction choice flip.

Usage (after evolving the T-maze, e.g. ``evosub evolve experiments/ctrnn_tmaze.yaml --out
runs/tmaze``):

    python examples/tjunction_h2.py runs/tmaze [--neuron 2] [--low -2.5] [--high 2.5]
        [--step 0.1] [--reward 0] [--steps 360] [--out runs/tmaze/h2_sweep.png]

It runs one trial per initial value of the neuron (every other neuron starts at 0, as in
evolution), all side by side from the same start, and prints which arm the robot entered
first and when; the seed's champion turned left for H2(0) < −0.3 and right above −0.1. The
figure plots the arm against the initial value. Which neuron carries the memory differs from
champion to champion: look at ``evosub replay DIR --trace`` first (the neuron whose end-of-trial
state differs most between an epoch with the reward left and one with it right).

The CTRNN paper §4.1 analyses a successful T-maze CTRNN: the hidden neuron H2 ends trial 1 at −1.27
when the reward was left and at 2.11 when it was right, and "51 epochs of the robot moving in
the maze for 1 trial were performed. Every neuron state was set to 0 ... except for neuron H2
which initial state value was increased by 0.1 for each epoch, starting at −2.5 and ending at
+2.5 ... the robot turned left at the T-junction whenever the initial state value of H2 was set
below −0.3, and it turned right every time when the value was above −0.1." :func:`sweep` runs
exactly that, all initial values side by side as one batch (same start, same sensor noise:
only the state differs), and :func:`first_arm` reads the turn off the path.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.plots.figure import save_figure
from evosub.run.champion import RunChampion, load_champion
from evosub.worlds.engines import make_world
from evosub.worlds.episode import RewardSchedule, TrialPlan, play


@dataclass(frozen=True)
class Choice:
    """One epoch of the sweep: the initial state, the arm taken, and when."""

    value: float
    arm: str  # "left", "right" or "none" (never left the stem)
    step: int  # first step in that arm, -1 for none
    ended_on_reward: bool


def first_arm(
    xy: np.ndarray, arm_x: float = 0.10, junction_y: float = 0.10
) -> tuple[list[str], np.ndarray]:
    """Per entry, the first arm the path ``xy (T, P, 2)`` enters, and the step it does.

    An arm is entered when the centre is above the junction (``y > junction_y``) and more than
    ``arm_x`` to the side — past the stem's walls (±0.06 m in the stock ``tmaze``) by more than
    the robot's radius.
    """
    x, y = xy[..., 0], xy[..., 1]
    left = (y > junction_y) & (x < -arm_x)
    right = (y > junction_y) & (x > arm_x)
    arms, steps = [], np.full(xy.shape[1], -1)
    for p in range(xy.shape[1]):
        first_left = np.flatnonzero(left[:, p])
        first_right = np.flatnonzero(right[:, p])
        t_left = first_left[0] if first_left.size else np.inf
        t_right = first_right[0] if first_right.size else np.inf
        if t_left == t_right == np.inf:
            arms.append("none")
        elif t_left < t_right:
            arms.append("left")
            steps[p] = int(t_left)
        else:
            arms.append("right")
            steps[p] = int(t_right)
    return arms, steps


def sweep(
    champion: RunChampion,
    values: Sequence[float],
    neuron: int = 2,
    module: str | None = None,
    reward: int = 0,
    steps: int = 360,
    seed: int = 0,
) -> list[Choice]:
    """One trial per initial value of ``neuron``'s state (every other neuron starts at 0).

    Args:
        champion: A T-maze run's champion (:func:`evosub.run.champion.load_champion`).
        values: Initial states to try (the CTRNN paper: −2.5, −2.4, …, 2.5).
        neuron: The neuron (hidden first: H2 is 2).
        module: The module whose generator is the CTRNN; default the only one that is.
        reward: Reward alternative of the trial (0: the experiment's first reward zone).
        steps: Length of the trial (the CTRNN paper: 360, a first trial's).
        seed: Episode seed shared by every entry, so that only the initial state differs.

    Raises:
        ValueError: no (or more than one, without ``module``) CTRNN in the architecture.
    """
    values = [float(v) for v in values]
    episode = champion.experiment.spec.episode
    setup = champion.setup
    with make_world(setup.world, len(values), setup.engine) as world:
        controller = champion.controller(len(values))
        ctrnns = [
            m
            for m in controller.modules
            if isinstance(m.generator, CTRNNGenerator) and (module is None or m.name == module)
        ]
        if len(ctrnns) != 1:
            names = ", ".join(m.name for m in ctrnns) or "none"
            raise ValueError(f"need exactly one CTRNN module (found: {names}); pass module=")
        brain = ctrnns[0].generator
        assert isinstance(brain, CTRNNGenerator)
        brain.set_initial_state(np.asarray(values), neuron)
        schedule = None
        if episode.reward is not None:
            schedule = RewardSchedule(episode.reward.zones, "by_epoch")
        n_sides = 1 if schedule is None else len(schedule.zones)
        plan = TrialPlan((int(steps),), epochs=n_sides, reward=schedule)
        path: list[np.ndarray] = []
        play(
            world,
            controller,
            [seed] * len(values),
            plan,
            epochs=[reward] * len(values),
            on_step=lambda t, obs, commands: path.append(world.poses()[:, 0, :2]),
        )
        on_reward = world.events()["on_reward"][:, 0]
    arms, first = first_arm(np.array(path))
    return [Choice(v, a, int(s), bool(r)) for v, a, s, r in zip(values, arms, first, on_reward)]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="a T-maze run folder")
    parser.add_argument("--neuron", type=int, default=2, help="neuron index (hidden first)")
    parser.add_argument("--low", type=float, default=-2.5)
    parser.add_argument("--high", type=float, default=2.5)
    parser.add_argument("--step", type=float, default=0.1)
    parser.add_argument("--reward", type=int, default=0, help="reward zone index (0 = left)")
    parser.add_argument("--steps", type=int, default=360, help="trial length")
    parser.add_argument("--out", default=None, help="figure (default RUN/h2_sweep.png)")
    args = parser.parse_args(argv)

    champion = load_champion(args.run)
    values = np.round(np.arange(args.low, args.high + args.step / 2, args.step), 6)
    choices = sweep(champion, values, neuron=args.neuron, reward=args.reward, steps=args.steps)
    print(f"neuron {args.neuron}: initial state -> first arm entered (step), ended on reward")
    for c in choices:
        print(f"  {c.value:+.2f}  {c.arm:5s} ({c.step:4d})  {'yes' if c.ended_on_reward else 'no'}")
    left = [c.value for c in choices if c.arm == "left"]
    right = [c.value for c in choices if c.arm == "right"]
    print(
        f"left for {len(left)} values, right for {len(right)}, "
        f"neither for {len(choices) - len(left) - len(right)}"
    )
    if left and right:
        print(f"left below {max(left):+.2f}? right above {min(right):+.2f}?")

    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 2.6))
    level = {"left": 0, "none": 0.5, "right": 1}
    ax.step([c.value for c in choices], [level[c.arm] for c in choices], where="mid")
    ax.set_yticks([0, 0.5, 1], ["left", "none", "right"])
    ax.set_ylim(-0.15, 1.15)
    ax.set_xlabel(f"initial state of neuron {args.neuron}")
    ax.set_title(f"{champion.record['experiment']}: arm taken at the T-junction")
    out = Path(args.out) if args.out else Path(args.run) / "h2_sweep.png"
    print(f"wrote {save_figure(fig, out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
