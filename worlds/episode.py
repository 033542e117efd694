"""Episodes made of trials, and the one loop that plays them (the CTRNN paper's epochs × trials).

The CTRNN paper tests a CTRNN for several *epochs* of several *trials*: the network is
re-initialised
at the start of each epoch but not between its trials, so what it learnt in trial 1 (where the
reward is) can be used in trials 2…n, and the world changes between trials — the robot is
re-placed, the reward zone switches side after k trials (§3), a poison zone appears from the
second trial on (§4), a trial can be longer than the others (the T-maze's first).

Epochs are independent of each other (every state is re-initialised), so they run side by side
as batch entries; the trials of an epoch run one after the other in its entry. One entry's
episode = one epoch:

- trial 0 starts with a full reset of world and controller (scope ``"epoch"``);
- trial k > 0 re-places the robot (``World.reset`` of that entry with the trial's seed, which
  also refills the battery and restores the scene's zones) and resets the controller with scope
  ``"episode"``: arbitration and reactive modules start afresh, generators declared
  ``reset_on: epoch`` (the CTRNN) keep their state;
- before each trial the reward schedule enables one of its zones per entry (and, from
  ``poison.from_trial`` on, the matching poison zone) and tells the task which side is on.

An entry's seed is split into a world stream (trial k > 0 get children of it), a controller
stream and a schedule stream (the random first side), so an entry's episode never depends on
its batch, its place in it, or the worker that ran it — nor on having been played before: the
seed objects passed in are not spawned from (:mod:`evosub.worlds.seeds`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np

from evosub.errors import SpecValueError, bad_value
from evosub.worlds.protocol import Seed, World
from evosub.worlds.seed_batch import SeedBatch
from evosub.worlds.seeds import as_sequences, children

_all = np.logical_and.reduce  # ``x.all()`` of a (P,) array, in one C call
StepHook = Callable[[int, dict[str, np.ndarray], dict[str, np.ndarray]], None]
TrialHook = Callable[[int, np.ndarray], None]


class Policy(Protocol):
    """What drives a world: :class:`evosub.arbitration.Controller` is one.

    ``reset(mask_or_batch, rngs, scope)`` starts the entries of a boolean mask (or a whole
    batch of that size) with one generator each; ``scope`` is ``"epoch"`` (every state) or
    ``"episode"`` (a new trial: state declared ``reset_on: epoch`` is kept). ``step`` maps one
    robot's readings ``{channel: (P, width)}`` to commands ``{actuator: (P, width)}``.
    """

    def reset(self, mask: np.ndarray | int, rng: Any = None, scope: Any = "episode") -> None: ...

    def step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]: ...


class SignalActuators:
    """A policy whose commands also drive actuators from named signals of the controller.

    The cart-pole's ``force`` is a module's signal (``brain.force``), not an arbitrated
    resource like the wheels: this wrapper adds ``{actuator: info.signals[signal]}`` to the
    controller's commands, so the episode runner sees one policy either way.
    """

    def __init__(self, controller: Any, signals: Mapping[str, str]) -> None:
        self.controller = controller
        self.signals = dict(signals)

    @property
    def info(self) -> Any:
        return self.controller.info

    def reset(self, mask: np.ndarray | int, rng: Any = None, scope: Any = "episode") -> None:
        self.controller.reset(mask, rng, scope=scope)

    def step(self, obs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        commands = self.controller.step(obs)
        signals = self.controller.info.signals
        return {**commands, **{a: signals[s] for a, s in self.signals.items()}}


@dataclass(frozen=True)
class RewardSchedule:
    """Which of a world's zones is the reward, per epoch and trial.

    Attributes:
        zones: The alternatives (``[reward_left, reward_right]``); exactly one is enabled.
        first: ``random``: each epoch starts on a side drawn from its schedule stream (seed
            004 §3); ``by_epoch``: epoch ``e`` starts on side ``e // (epochs / sides)`` so the
            sides get equally many epochs in order (§4: "two epochs with the reward-zone in
            each arm").
        switch_after: Trials after which the reward moves to the next alternative (§3: 3);
            ``None``: it stays for the whole epoch.
    """

    zones: tuple[str, ...]
    first: Literal["random", "by_epoch"] = "random"
    switch_after: int | None = None

    def __post_init__(self) -> None:
        if len(self.zones) < 2:
            raise SpecValueError("zones", "a reward schedule needs at least two zones")
        if self.switch_after is not None and self.switch_after < 1:
            raise bad_value("switch_after", self.switch_after, ">= 1")


@dataclass(frozen=True)
class PoisonSchedule:
    """Poison zones: ``zones[k]`` is enabled while reward alternative ``k`` is, from a trial on.

    Attributes:
        zones: One per reward alternative (the T-maze's: the zone in the *opposite* arm).
        from_trial: First trial (1-based) with poison (the CTRNN paper §4: 2).
    """

    zones: tuple[str, ...]
    from_trial: int = 2

    def __post_init__(self) -> None:
        if self.from_trial < 1:
            raise bad_value("from_trial", self.from_trial, ">= 1")


@dataclass(frozen=True)
class TrialPlan:
    """What one epoch is: trial lengths and the zone schedule.

    Attributes:
        trial_steps: Control steps of each trial, in order.
        epochs: Epochs per evaluation (each its own batch entry).
        reward: The reward schedule, or ``None``.
        poison: The poison schedule, or ``None``.
    """

    trial_steps: tuple[int, ...]
    epochs: int = 1
    reward: RewardSchedule | None = None
    poison: PoisonSchedule | None = None

    @property
    def draws_sides(self) -> bool:
        """Whether :meth:`first_sides` draws from the schedule streams (a random first side)."""
        return self.reward is not None and self.reward.first == "random"

    @property
    def trials(self) -> int:
        return len(self.trial_steps)

    @property
    def steps(self) -> int:
        """Control steps of a whole epoch (the life a task normalises by)."""
        return int(sum(self.trial_steps))

    def first_sides(self, epochs: np.ndarray, rngs: Sequence[np.random.Generator]) -> np.ndarray:
        """``(P,)`` the reward alternative each entry's epoch starts on."""
        if self.reward is None:
            return np.zeros(len(epochs), dtype=np.int64)
        n = len(self.reward.zones)
        if self.reward.first == "by_epoch":
            per_side = max(1, self.epochs // n)
            return np.minimum(np.asarray(epochs) // per_side, n - 1).astype(np.int64)
        return np.array([int(rng.integers(n)) for rng in rngs], dtype=np.int64)

    def side(self, first: np.ndarray, trial: int | np.ndarray) -> np.ndarray:
        """``(P,)`` the reward alternative during ``trial`` (0-based; or ``(P,)``, per entry)."""
        if self.reward is None or self.reward.switch_after is None:
            return first
        n = len(self.reward.zones)
        return (first + trial // self.reward.switch_after) % n

    def apply_zones(self, world: World, side: np.ndarray, trial: int | np.ndarray) -> None:
        """Enable the reward (and poison) zone of each entry's side for ``trial`` (one for the
        batch, or ``(P,)``: each entry's own, as a stepped environment's entries are)."""
        if self.reward is not None:
            for k, name in enumerate(self.reward.zones):
                world.set_zone_enabled(name, side == k)
        if self.poison is not None:
            on = trial + 1 >= self.poison.from_trial
            for k, name in enumerate(self.poison.zones):
                world.set_zone_enabled(name, (side == k) & on)


def single_trial(steps: int) -> TrialPlan:
    """A plain episode: one trial of ``steps``, nothing switched."""
    return TrialPlan((int(steps),))


class EpisodeTask(Protocol):
    """What :func:`play` drives (:class:`evosub.worlds.tasks.Task` and its kin)."""

    needs_objects: bool
    needs_poses: bool

    def start_trial(self, trial: int, side: np.ndarray) -> None: ...

    def step(self, obs: dict, commands: dict, events: dict, objects: np.ndarray | None) -> None: ...

    def see_poses(self, poses: np.ndarray) -> None: ...

    def end_trial(self, trial: int) -> None: ...

    def done(self) -> np.ndarray:
        """``(P,)``: nothing can change the entry's fitness before the next trial starts."""
        ...


def episode_streams(seeds: Sequence[Seed], schedules: bool = True) -> tuple[list, list, list]:
    """Per entry: the world's seed, the controller's generator, the schedule's generator.

    They come from the seed's first three children (``spawn(3)``'s, made without spawning:
    :func:`evosub.worlds.seeds.children`, so playing the same seed object twice plays the same
    episode). With ``schedules`` false the schedule generators are not made (an empty list): a
    plan that draws no side (:attr:`TrialPlan.draws_sides`) never reads them, and a generation
    makes hundreds.
    """
    triples = [children(s, 3 if schedules else 2) for s in as_sequences(seeds)]
    return ([t[0] for t in triples], [np.random.default_rng(t[1]) for t in triples],
            [np.random.default_rng(t[2]) for t in triples] if schedules else [])


def _play_streams(
    seeds: Sequence[Seed], plan: TrialPlan
) -> tuple[Sequence, Sequence, Sequence, Callable[[int], Sequence]]:
    """:func:`episode_streams` for :func:`play`, and each later trial's world seeds
    (``trial_seeds(k)``: the world seeds' ``k``-th children).

    As a :class:`~evosub.worlds.seed_batch.SeedBatch` when the seeds allow it (the same seeds
    and generators, their pools and states made for the whole batch at once), otherwise one
    by one."""
    held = SeedBatch.of(seeds)
    if held is None:
        world_seeds, rngs, schedule_rngs = episode_streams(seeds, schedules=plan.draws_sides)
        later = [children(s, plan.trials - 1) if plan.trials > 1 else [] for s in world_seeds]
        return world_seeds, rngs, schedule_rngs, lambda k: [s[k] for s in later]
    worlds = held.child(0)
    schedules = held.child(2).generators() if plan.draws_sides else []
    return worlds, held.child(1).generators(), schedules, worlds.child


class _StepEvents(dict):
    """Robot 0's events of the step just taken: those the task :attr:`reads`, and any other it
    asks for after all, fetched from the world then (it is still at that step)."""

    def __init__(self, world: World, events: Mapping[str, np.ndarray]) -> None:
        super().__init__(events)
        self._world = world

    def __missing__(self, key: str) -> np.ndarray:
        for k, v in self._world.events().items():
            self.setdefault(k, v[:, 0])
        if not dict.__contains__(self, key):
            raise KeyError(key)
        return dict.__getitem__(self, key)


def _step_events(world: World, reads: frozenset[str] | None) -> dict[str, np.ndarray]:
    """Robot 0's events for the task: all of them, or those it reads where the world can make
    just those (``events_of``)."""
    pick = None if reads is None else getattr(world, "events_of", None)
    if pick is None:
        return {k: v[:, 0] for k, v in world.events().items()}
    return _StepEvents(world, {k: v[:, 0] for k, v in pick(reads).items()})


def robot_view(obs: dict[str, np.ndarray], robot: int = 0) -> dict[str, np.ndarray]:
    """One robot's channels, ``(P, width)``, from the world's ``(P, robots, width)``."""
    return {k: v[:, robot] for k, v in obs.items()}


def play(
    world: World,
    controller: Policy,
    seeds: Sequence[Seed],
    plan: TrialPlan,
    epochs: Sequence[int] | None = None,
    task: EpisodeTask | None = None,
    on_step: StepHook | None = None,
    on_trial: TrialHook | None = None,
    after_step: Callable[[], None] | None = None,
) -> dict[str, np.ndarray]:
    """Play one epoch per entry (``seeds[k]``, epoch index ``epochs[k]``); see the module doc.

    ``on_step(t, obs, commands)`` sees every observation and the commands that led to it, ``t``
    counted over the epoch; ``on_trial(trial, side)`` runs after each trial's set-up;
    ``after_step()`` right after each world step (the controller's info is then current).
    With a task, a trial stops early once ``task.done()`` holds for every entry: nothing can
    change any fitness in it any more (every battery empty off a charger; every robot killed
    by poison, which the task keeps done for the rest of the epoch). Returns the last
    observation.
    """
    batch = len(seeds)
    world_seeds, rngs, schedule_rngs, trial_seeds = _play_streams(seeds, plan)
    index = np.zeros(batch, dtype=np.int64) if epochs is None else np.asarray(epochs)
    first = plan.first_sides(index, schedule_rngs)
    obs = world.reset(world_seeds)
    controller.reset(batch, rngs, scope="epoch")
    t = 0
    for trial, length in enumerate(plan.trial_steps):
        if trial > 0:
            obs = world.reset(trial_seeds(trial - 1))
            controller.reset(np.ones(batch, dtype=bool), scope="episode")
        side = plan.side(first, trial)
        if plan.reward is not None or plan.poison is not None:
            plan.apply_zones(world, side, trial)
            obs = world.observations()  # the floor as the switched zones make it
        poses = task is not None and getattr(task, "needs_poses", False)
        reads = None if task is None else getattr(task, "reads", None)
        if task is not None:
            objects_too, done = task.needs_objects, task.done  # read once a trial, not a step
            task.start_trial(trial, side)
            if poses:
                task.see_poses(world.poses()[:, 0])
        if on_trial is not None:
            on_trial(trial, side)
        view = robot_view(obs)
        for _ in range(length):
            if task is not None and _all(done()):  # ndarray.all without its Python wrapper
                break  # nothing can change any fitness in this trial any more
            commands = controller.step(view)
            obs = world.step({r: c[:, None] for r, c in commands.items()})
            view = robot_view(obs)  # the task's now, the controller's next step (read only)
            if after_step is not None:
                after_step()
            if task is not None:
                events = _step_events(world, reads)
                objects = world.object_positions() if objects_too else None
                if poses:
                    task.see_poses(world.poses()[:, 0])
                task.step(view, commands, events, objects)
            if on_step is not None:
                on_step(t, obs, commands)
            t += 1
        if task is not None:
            task.end_trial(trial)
    return obs
