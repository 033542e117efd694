"""Several robots of one scene as a PettingZoo ``ParallelEnv``.

Every agent is a robot of a scene (``robot_0``, ``robot_1`` …), all stepped together in one
world: they sense each other (IR), bump into each other and share the scene's zones. Each
agent has the observation and action of the Gymnasium environments
(:class:`~evosub.adapters.gym_env.Layout`: its channels and actuators, float64). Its reward is
the change of its own fitness over the step, so an agent's rewards add up to the fitness the
task gives its robot (``infos[agent]["fitness"]``). The task is scored as co-evolution scores
a meeting (:class:`~evosub.worlds.meeting.MeetingScore`):

- a task that scores every robot at once (``per_robot``, e.g. ``pursuit``) is one instance
  seeing the whole world; every agent is *terminated* when it says the episode is over (the
  predator touched the prey) — a task cannot end one robot's part alone, except a world that
  reports robots dead (``alive``), whose dead robots leave;
- any other task (Φ, the default) is one copy per robot, scoring it alone: an agent is
  *terminated* when its own copy says nothing can change its fitness any more (its battery
  empty off the charger) — the others go on, its body standing still where it died.

Every agent still there is *truncated* at the life limit.

What this rests on, and what it does not have yet: the World protocol and both engines step
any number of robots per scene (arrays ``(batch, robots, width)``, contacts and IR between
robots). An episode here is one trial of ``steps`` control steps (no reward/poison
schedules, which switch zones for the whole scene). The bundled scene is :data:`PAIR`, two
Kheperas sharing the recharge arena's charger; the co-evolution chapter's arena is
``EvosubParallelEnv(scene="predator_prey", task="pursuit", steps=500)``; any scene file with
several robots works. The fleet worlds' eight robots are :mod:`evosub.adapters.fleet_env`.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from evosub.adapters.extras import missing_extra
from evosub.adapters.gym_env import Layout, episode_spec
from evosub.adapters.stepper import EpisodeSpec
from evosub.plots.trajectory import scene_frame
from evosub.worlds.engines import make_world
from evosub.worlds.episode import episode_streams, robot_view
from evosub.worlds.meeting import MeetingScore
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import Bounds, Task, arena_bounds, scene_walls

try:
    from gymnasium import spaces
    from pettingzoo import ParallelEnv
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "gym") from None

PAIR = Path(__file__).parent / "scenes" / "pair.yaml"
"""Two Kheperas in the recharge arena, one charger between them."""


class EvosubParallelEnv(ParallelEnv):  # type: ignore[misc]
    """The robots of a scene as agents (see the module docstring).

    Args:
        scene: A scene name or file with one or more robots (default :data:`PAIR`).
        task: The task: one that scores every robot (``pursuit``), or one copied per robot
            (default Φ).
        steps: Control steps of an episode (the life limit).
        engine: ``kinematic`` (default) or ``pybullet``.
        render_mode: ``None`` or ``"rgb_array"``.
    """

    metadata = {"name": "evosub_pair_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(self, scene: str | Path = PAIR, task: str = "phi", steps: int = 200,
                 engine: str = "kinematic", render_mode: str | None = None) -> None:
        self.spec_: EpisodeSpec = episode_spec(scene=scene, task=task, steps=steps,
                                               engine=engine)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r} is not available (rgb_array)")
        self.render_mode = render_mode
        self.layout = Layout.of(self.spec_)
        world = self.spec_.world
        assert isinstance(world, SceneSpec)
        self._setup(make_world(world, 1, engine), self.layout.spaces(scene=True),
                    lambda: self.spec_.task.build(life=steps), steps,
                    arena_bounds(world.arena.segments()), scene_walls(world))

    def _setup(self, world: World, spaces_: tuple[spaces.Box, spaces.Box],
               make_task: Callable[[], Task], steps: int, bounds: Bounds | None,
               walls: np.ndarray | None = None) -> None:
        """What every multi-robot environment holds: the world, one agent per robot, the
        spaces (the same objects every call, as PettingZoo requires) and the scoring."""
        self.world = world
        self.possible_agents = [f"robot_{i}" for i in range(self.world.n_robots)]
        self._obs_space, self._act_space = spaces_
        self.life = steps
        self.bounds = bounds
        self.walls = walls
        self._make_task = make_task
        self.score = MeetingScore(make_task, range(self.world.n_robots), 1, bounds, walls)
        self.agents: list[str] = []
        self.t = 0
        self._fitness = np.zeros(len(self.possible_agents))
        self._np_random = np.random.default_rng()

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._act_space

    def _observations(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {a: self.layout.observation(robot_view(obs, self.possible_agents.index(a)))[0]
                for a in self.agents}

    def _infos(self) -> dict[str, dict[str, Any]]:
        return {a: {"fitness": float(self._fitness[self.possible_agents.index(a)])}
                for a in self.agents}

    def reset(self, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start an episode: with ``seed``, the same one every time; without, a new one."""
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
        episode = seed if seed is not None else int(self._np_random.integers(2**63))
        world_seeds, _, _ = episode_streams([episode])
        obs = self.world.reset(world_seeds)
        self.score = MeetingScore(self._make_task, range(self.world.n_robots), 1, self.bounds,
                                  self.walls)
        self.score.start_trial(0, np.zeros(1, dtype=np.int64))
        if self.score.needs_poses:
            self.score.see_poses(self.world.poses())
        self.agents = list(self.possible_agents)
        self.t = 0
        self._fitness = np.zeros(len(self.possible_agents))
        return self._observations(obs), self._infos()

    def step(self, actions: dict[str, np.ndarray]) -> tuple[dict, dict, dict, dict, dict]:
        """Apply each live agent's action (robots no longer in play stand still)."""
        n = len(self.possible_agents)
        commands = {a: np.zeros((1, n, s.stop - s.start))
                    for a, s in self.layout.actuators.items()}
        for agent, action in actions.items():
            if agent in self.agents:
                for name, value in self.layout.commands(action).items():
                    commands[name][0, self.possible_agents.index(agent)] = value[0]
        obs = self.world.step(commands)
        events = self.world.events()
        objects = self.world.object_positions() if self.score.needs_objects else None
        self.score.step(obs, commands, events, objects)
        if self.score.needs_poses:
            self.score.see_poses(self.world.poses())
        fitness = self.score.fitness()[0]
        ended = agents_ended(self.score, events)
        self.t += 1
        rewards, terminations, truncations = {}, {}, {}
        for agent in self.agents:
            r = self.possible_agents.index(agent)
            rewards[agent] = float(fitness[r] - self._fitness[r])
            terminations[agent] = bool(ended[r])
            truncations[agent] = self.t >= self.life and not terminations[agent]
        self._fitness = fitness.copy()
        observations = self._observations(obs)
        infos = self._infos()
        self.agents = [a for a in self.agents if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

    def fitness(self) -> np.ndarray:
        """``(robots,)``: every robot's fitness so far, the agents that left included."""
        return self._fitness.copy()

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        world = self.spec_.world
        assert isinstance(world, SceneSpec)
        objects = self.world.object_positions()[0] if world.objects else None
        return scene_frame(world, self.world.poses()[0], objects, f"step {self.t}")

    def state(self) -> np.ndarray:
        """Every robot's pose ``(robots × 3,)``: x, y, heading."""
        return self.world.poses()[0].reshape(-1).copy()

    def close(self) -> None:
        self.world.close()


def agents_ended(score: MeetingScore, events: dict[str, np.ndarray]) -> np.ndarray:
    """``(robots,)`` bool of entry 0: which robots' agents are terminated after this step.

    A task that scores every robot ends them all at once (``score.done()``: the tournament is
    over); copies scoring one robot each end their own. A robot its world reports dead
    (``alive``: the fleet worlds) is ended whatever the task says: it can never act again.
    """
    if score.shared:
        ended = np.repeat(np.asarray(score.done(), dtype=bool)[:1], len(score.robots))
    else:
        ended = np.array([bool(np.asarray(t.done())[0]) for t in score.tasks])
    if "alive" in events:
        ended = ended | ~np.asarray(events["alive"], dtype=bool)[0, score.robots]
    return ended


def parallel_env(**kwargs: Any) -> EvosubParallelEnv:
    """PettingZoo's conventional constructor."""
    return EvosubParallelEnv(**kwargs)
