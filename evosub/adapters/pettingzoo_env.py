"""Several robots of one scene as a PettingZoo ``ParallelEnv``.

Every agent is a robot of a scene (``robot_0``, ``robot_1`` …), all stepped together in one
world: they sense each other (IR), bump into each other and share the scene's zones. Each
agent has the observation and action of the Gymnasium environments
(:class:`~evosub.adapters.gym_env.Layout`: its channels and actuators, float64) and its own
copy of the task, scoring it alone: its reward is the change of its fitness, it is
*terminated* when its task says nothing can change its fitness any more (its battery empty
off the charger) — the others go on, its body standing still where it died — and every agent
still there is *truncated* at the life limit.

What this rests on, and what it does not have yet: the World protocol and both engines step
any number of robots per scene (arrays ``(batch, robots, width)``, contacts and IR between
robots); the shipped experiments, the tasks and the episode runner score robot 0 only, and
multi-robot co-evolution is not built. So an episode here is one trial of ``steps`` control
steps scored by one task per robot (no reward/poison schedules, which switch zones for the
whole scene), and the bundled scene is :data:`PAIR`, two Kheperas sharing the recharge arena's
charger; any scene file with several robots of one model works.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from evosub.adapters.extras import missing_extra
from evosub.adapters.gym_env import Layout, episode_spec
from evosub.adapters.stepper import EpisodeSpec
from evosub.plots.trajectory import scene_frame
from evosub.worlds.engines import make_world
from evosub.worlds.episode import episode_streams, robot_view
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import arena_bounds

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
        task: The task scoring each robot (default Φ).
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
        self.world = make_world(self.spec_.world, 1, engine)
        self.layout = Layout.of(self.spec_)
        self.possible_agents = [f"robot_{i}" for i in range(self.world.n_robots)]
        self._obs_space, self._act_space = self.layout.spaces(scene=True)
        self.life = steps
        self.tasks = [self.spec_.task.build(life=steps) for _ in self.possible_agents]
        world = self.spec_.world
        assert isinstance(world, SceneSpec)
        self.bounds = arena_bounds(world.arena.segments())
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
        for task in self.tasks:
            task.reset(1, self.bounds)
            task.start_trial(0, np.zeros(1, dtype=np.int64))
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
        objects = None
        rewards, terminations, truncations = {}, {}, {}
        self.t += 1
        for agent in self.agents:
            r = self.possible_agents.index(agent)
            task = self.tasks[r]
            if task.needs_objects:
                objects = self.world.object_positions()
            task.step(robot_view(obs, r), {k: v[:, r] for k, v in commands.items()},
                      {k: v[:, r] for k, v in events.items()}, objects)
            fitness = float(task.fitness()[0])
            rewards[agent] = fitness - self._fitness[r]
            self._fitness[r] = fitness
            terminations[agent] = bool(task.done()[0])
            truncations[agent] = self.t >= self.life and not terminations[agent]
        observations = self._observations(obs)
        infos = self._infos()
        self.agents = [a for a in self.agents if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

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


def parallel_env(**kwargs: Any) -> EvosubParallelEnv:
    """PettingZoo's conventional constructor."""
    return EvosubParallelEnv(**kwargs)
