"""evosub's experiments as Gymnasium environments, one robot or a whole batch.

``import evosub.adapters.gym_env`` registers :data:`ENVIRONMENTS` with Gymnasium, so that
``gymnasium.make("evosub/Recharge-v0")`` works (or, without the import,
``gymnasium.make("evosub.adapters.gym_env:evosub/Recharge-v0")``), and
``gymnasium.make_vec("evosub/Recharge-v0", num_envs=64, vectorization_mode="vector_entry_point")``
gives the batched :class:`EvosubVectorEnv`.
An environment is an experiment's world, task and episode (:class:`EpisodeSpec`), stepped by
:class:`~evosub.adapters.stepper.SteppedEpisodes`; the evolved architecture is not part of
it — the agent is.

- observation: a ``Box`` of the world's channels concatenated in the world's order
  (``env.unwrapped.layout.channels``: ``ir[8]``, ``light[8]``, ``floor[1]``, ``battery[1]``
  …), each in [0, 1] for a scene (the cart-pole's scaled state is unbounded);
- action: a ``Box`` of the world's actuators concatenated (``wheels[2]`` in [−1, 1] of the
  top speed; ``gripper[2]`` in [0, 1]; the cart's ``force[1]`` in [−1, 1]);
- both in float64, the precision the engines and controllers compute in: an evolved
  controller stepped on these observations sees exactly what it saw in evolution;
- reward: the change of the task's fitness over the step, so an episode's rewards add up to
  the fitness evolution gives it (``info["fitness"]`` is that sum, exactly);
- ``terminated``: the episode ended with the task done (battery empty off the charger,
  killed by poison, the poles fell); ``truncated``: its last trial reached the life limit;
- ``reset(seed=s)`` plays the episode ``evosub`` itself plays with seed ``s``;
- ``render_mode="rgb_array"``: a top-down frame of the scene.

:class:`EvosubVectorEnv` is a ``gymnasium.vector.VectorEnv`` over the world's batch axis: one
engine call steps every entry (on the kinematic engine, one compiled call), and an entry
that ends is restarted in the same step (``AutoresetMode.SAME_STEP``), alone.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evosub.adapters.extras import missing_extra
from evosub.adapters.stepper import EpisodeSpec, SteppedEpisodes
from evosub.behaviours import RESOURCES
from evosub.plots.trajectory import scene_frame
from evosub.spec.evolution import TaskSpec
from evosub.spec.experiment import load_experiment
from evosub.spec.scenes import load_scene
from evosub.worlds.engines import interface
from evosub.worlds.episode import single_trial
from evosub.worlds.scene import SceneSpec

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ModuleNotFoundError as exc:
    raise missing_extra(exc, "gym") from None

FORCE_BOUNDS = (-1.0, 1.0)
"""The cart's action range (:class:`~evosub.worlds.pole.PoleWorld` clips it); the other
actuators are resources, whose widths and ranges :data:`~evosub.behaviours.RESOURCES` holds."""


def _actuator(name: str) -> tuple[int, float, float]:
    """Width, low and high of an actuator's command."""
    if name in RESOURCES:
        res = RESOURCES[name]
        return res.width, res.low, res.high
    return 1, *FORCE_BOUNDS

ENVIRONMENTS: dict[str, dict[str, Any]] = {
    "evosub/Recharge-v0": {"experiment": "recharge"},
    "evosub/Collect-v0": {"experiment": "collect", "stage": "collect"},
    "evosub/PlasticCorridor-v0": {"experiment": "plastic_corridor"},
    "evosub/CtrnnLine-v0": {"experiment": "ctrnn_line"},
    "evosub/CtrnnTmaze-v0": {"experiment": "ctrnn_tmaze"},
    "evosub/EspAvoid-v0": {"experiment": "esp_avoid"},
    "evosub/DoublePole-v0": {"experiment": "esp_double_pole"},
    "evosub/DoublePoleNoVelocity-v0": {"experiment": "esp_double_pole_nv"},
    "evosub/Discrim-v0": {"scene": "discrim"},
    "evosub/Coverage-v0": {"scene": "coverage_a"},
}
"""Registered ids → keyword arguments of :func:`episode_spec`: every stock experiment that
has a task to score, and with Φ the stock scenes no experiment uses yet."""


def episode_spec(
    experiment: str | Path | None = None,
    stage: str | int | None = None,
    scene: str | Path | None = None,
    task: str = "phi",
    steps: int = 200,
    engine: str | None = None,
) -> EpisodeSpec:
    """What an environment plays: an experiment's stage (default its last), or a ``scene``
    scored by ``task`` over ``steps`` control steps (on the kinematic engine by default).
    Bad files raise :class:`~evosub.errors.SpecError`, as the CLI's commands do."""
    if experiment is not None:
        exp = load_experiment(experiment)
        index = (len(exp.spec.stages) - 1 if stage is None
                 else exp.stage(stage) if isinstance(stage, str) else int(stage))
        stage_spec = exp.spec.stages[index]
        return EpisodeSpec(
            name=exp.spec.name if len(exp.spec.stages) == 1 else
            f"{exp.spec.name}/{stage_spec.name}",
            world=exp.stage_worlds[index],
            task=stage_spec.task or exp.spec.task,
            plan=exp.plan(index),
            engine=engine or exp.spec.episode.engine,
        )
    if scene is None:
        raise ValueError("name an experiment or a scene")
    world, _, _ = load_scene(scene)
    return EpisodeSpec(
        name=Path(str(scene)).stem, world=world, task=TaskSpec(name=task),
        plan=single_trial(steps), engine=engine or "kinematic",
    )


@dataclass(frozen=True)
class Layout:
    """Where each channel and actuator lies in the flat observation and action vectors."""

    channels: dict[str, slice]
    actuators: dict[str, slice]

    @classmethod
    def of(cls, spec: EpisodeSpec) -> Layout:
        channels, actuators = interface(spec.world)
        return cls.of_widths(channels, {a: _actuator(a)[0] for a in actuators})

    @classmethod
    def of_widths(cls, channels: Mapping[str, int], actuators: Mapping[str, int]) -> Layout:
        """Channels and actuators laid end to end in the order given."""
        return cls(_slices(channels), _slices(actuators))

    def observation(self, readings: Mapping[str, np.ndarray]) -> np.ndarray:
        """``(P, O)`` float64 from ``{channel: (P, width)}``."""
        return np.concatenate([readings[c] for c in self.channels], axis=-1).astype(np.float64)

    def readings(self, observation: np.ndarray) -> dict[str, np.ndarray]:
        """``{channel: (P, width)}`` from ``(O,)`` or ``(P, O)``: what a controller steps on."""
        obs = np.atleast_2d(np.asarray(observation, dtype=np.float64))
        return {c: obs[:, s] for c, s in self.channels.items()}

    def commands(self, action: np.ndarray) -> dict[str, np.ndarray]:
        """``{actuator: (P, width)}`` from ``(A,)`` or ``(P, A)``."""
        act = np.atleast_2d(np.asarray(action, dtype=np.float64))
        return {a: act[:, s] for a, s in self.actuators.items()}

    def action(self, commands: Mapping[str, np.ndarray]) -> np.ndarray:
        """``(P, A)`` float64 from ``{actuator: (P, width)}`` (a controller's output)."""
        return np.concatenate(
            [np.atleast_2d(commands[a]) for a in self.actuators], axis=-1
        ).astype(np.float64)

    def spaces(self, scene: bool) -> tuple[spaces.Box, spaces.Box]:
        """The observation and action spaces of one entry."""
        n_obs = sum(s.stop - s.start for s in self.channels.values())
        low, high = (0.0, 1.0) if scene else (-np.inf, np.inf)
        obs = spaces.Box(low, high, (n_obs,), np.float64)
        lows = np.concatenate([np.full(s.stop - s.start, _actuator(a)[1])
                               for a, s in self.actuators.items()])
        highs = np.concatenate([np.full(s.stop - s.start, _actuator(a)[2])
                                for a, s in self.actuators.items()])
        return obs, spaces.Box(lows.astype(np.float64), highs.astype(np.float64), dtype=np.float64)


def _slices(widths: Mapping[str, int]) -> dict[str, slice]:
    out, start = {}, 0
    for name, width in widths.items():
        out[name] = slice(start, start + width)
        start += width
    return out


def _spec(spec: EpisodeSpec | None, kwargs: dict[str, Any]) -> EpisodeSpec:
    return spec if spec is not None else episode_spec(**kwargs)


def _frame(episodes: SteppedEpisodes, entry: int, caption: str) -> np.ndarray:
    """A top-down RGB frame of one entry (the same picture ``evosub replay`` draws)."""
    scene = episodes.spec.world
    assert isinstance(scene, SceneSpec)
    objects = episodes.world.object_positions()[entry] if scene.objects else None
    return scene_frame(scene, episodes.world.poses()[entry], objects, caption)


class EvosubEnv(gymnasium.Env):  # type: ignore[misc]
    """One robot in an experiment's world, scored by its task (see the module docstring).

    Build it with ``gymnasium.make("evosub/Recharge-v0")``, or directly from an
    :class:`EpisodeSpec` or the arguments of :func:`episode_spec` (``experiment=``,
    ``stage=``, ``scene=``, ``task=``, ``steps=``, ``engine=``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(
        self, spec: EpisodeSpec | None = None, render_mode: str | None = None, **kwargs: Any
    ) -> None:
        self.spec_ = _spec(spec, kwargs)
        scene = isinstance(self.spec_.world, SceneSpec)
        if render_mode is not None and (render_mode not in self.metadata["render_modes"]
                                        or not scene):
            raise ValueError(f"render_mode {render_mode!r} is not available for "
                             f"{self.spec_.name} (rgb_array: scenes only)")
        self.render_mode = render_mode
        self.layout = Layout.of(self.spec_)
        self.observation_space, self.action_space = self.layout.spaces(scene)
        dt = self.spec_.control_dt
        self.metadata = {**self.metadata, "render_fps": 1.0 / dt if dt else 50}
        self.episodes = SteppedEpisodes(self.spec_, 1)

    @property
    def controller_rng(self) -> np.random.Generator | None:
        """The controller stream of this episode's seed: resetting an evolved controller with
        it makes the episode the one ``evosub`` plays with that seed."""
        return self.episodes.controller_rngs[0]

    def _info(self) -> dict[str, Any]:
        e = self.episodes
        return {"fitness": float(e.fitness[0]), "trial": int(e.trial[0]),
                "new_trial": bool(e.new_trial[0])}

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: with ``seed``, the one evosub plays with that seed; without, a
        seed drawn from ``np_random``. ``options={"epoch": k}`` picks the plan's epoch (its
        reward schedule's first side)."""
        super().reset(seed=seed)
        episode_seed = seed if seed is not None else int(self.np_random.integers(2**63))
        epoch = int((options or {}).get("epoch", 0))
        obs = self.episodes.reset([episode_seed], epochs=[epoch])
        return self.layout.observation({k: v[:, 0] for k, v in obs.items()})[0], self._info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        commands = {k: v[:, None] for k, v in self.layout.commands(action).items()}
        obs, reward, terminated, truncated = self.episodes.step(commands)
        flat = self.layout.observation({k: v[:, 0] for k, v in obs.items()})[0]
        return flat, float(reward[0]), bool(terminated[0]), bool(truncated[0]), self._info()

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        e = self.episodes
        return _frame(e, 0, f"{self.spec_.name}  step {int(e.t[0])}  trial {int(e.trial[0])}")

    def close(self) -> None:
        self.episodes.close()


class EvosubVectorEnv(VectorEnv):  # type: ignore[misc]
    """``num_envs`` robots of one experiment in one batched world (see the module docstring).

    ``reset(seed=s)`` starts entry ``k`` with seed ``s + k`` (Gymnasium's convention); an
    entry that ends is restarted at once with the seed :meth:`episode_seed` gives, so every
    entry's sequence of episodes depends on ``s`` and its index alone. ``infos`` hold
    ``fitness``, ``trial`` and ``new_trial`` ``(num_envs,)``, and for the entries that ended
    ``final_obs`` and ``final_info`` (masks ``_final_obs``, ``_final_info``).
    """

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self, num_envs: int, spec: EpisodeSpec | None = None, render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        self.spec_ = _spec(spec, kwargs)
        scene = isinstance(self.spec_.world, SceneSpec)
        if render_mode is not None and (render_mode != "rgb_array" or not scene):
            raise ValueError(f"render_mode {render_mode!r} is not available for "
                             f"{self.spec_.name} (rgb_array: scenes only)")
        self.render_mode = render_mode
        self.num_envs = int(num_envs)
        self.layout = Layout.of(self.spec_)
        self.single_observation_space, self.single_action_space = self.layout.spaces(scene)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.episodes = SteppedEpisodes(self.spec_, self.num_envs)
        self._base = 0
        self._count = np.zeros(self.num_envs, dtype=np.int64)

    def episode_seed(self, entry: int, count: int) -> int:
        """The seed of entry ``entry``'s episode number ``count`` (0: the one ``reset`` set)."""
        if count == 0:
            return self._base + entry
        state = np.random.SeedSequence([self._base, entry, count]).generate_state(2, np.uint32)
        return int(state[0]) << 31 | int(state[1]) >> 1

    def _infos(self) -> dict[str, Any]:
        e = self.episodes
        return {"fitness": e.fitness.copy(), "trial": e.trial.copy(),
                "new_trial": e.new_trial.copy()}

    def _flat(self, obs: Mapping[str, np.ndarray]) -> np.ndarray:
        return self.layout.observation({k: v[:, 0] for k, v in obs.items()})

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start every entry (or those of ``options["reset_mask"]``)."""
        if seed is not None:
            self._np_random, self._np_random_seed = seeding.np_random(seed)
            self._base = int(seed)
        else:
            self._base = int(self.np_random.integers(2**31))
        mask = (options or {}).get("reset_mask")
        todo = np.ones(self.num_envs, dtype=bool) if mask is None else np.asarray(mask, bool)
        self._count[todo] = 0
        seeds = [self.episode_seed(k, 0) for k in range(self.num_envs)]
        obs = self.episodes.reset(seeds, todo)
        return self._flat(obs), self._infos()

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        commands = {k: v[:, None] for k, v in self.layout.commands(actions).items()}
        obs, reward, terminated, truncated = self.episodes.step(commands)
        flat = self._flat(obs)
        infos = self._infos()
        ended = terminated | truncated
        if ended.any():
            final_infos = self._infos()
            infos["final_obs"] = np.where(ended[:, None], flat, 0.0).astype(np.float64)
            infos["_final_obs"] = ended.copy()
            infos["final_info"] = final_infos
            infos["_final_info"] = ended.copy()
            self._count[ended] += 1
            seeds = [self.episode_seed(k, int(self._count[k])) if ended[k] else 0
                     for k in range(self.num_envs)]
            flat = self._flat(self.episodes.reset(seeds, ended))
            infos.update(self._infos())
        return flat, reward.astype(np.float64), terminated, truncated, infos

    def render(self) -> tuple[np.ndarray, ...] | None:
        if self.render_mode != "rgb_array":
            return None
        return tuple(_frame(self.episodes, k, f"{self.spec_.name}  entry {k}")
                     for k in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        self.episodes.close()


class ControllerPolicy:
    """An evosub controller (or any :class:`~evosub.worlds.episode.Policy`) driving a
    single :class:`EvosubEnv`: what ``play`` does with it, done from the outside.

    ``start(env)`` after each ``env.reset``: the controller starts with the episode's
    controller stream; ``__call__(obs, info)`` gives the action, first restarting the
    controller (scope ``episode``) when the env says a new trial began. Driven this way, a
    champion scores in the env exactly what evolution scored it.
    """

    def __init__(self, controller: Any, layout: Layout) -> None:
        self.controller = controller
        self.layout = layout

    def start(self, env: gymnasium.Env) -> None:
        unwrapped: EvosubEnv = env.unwrapped  # type: ignore[assignment]
        self.controller.reset(1, [unwrapped.controller_rng], scope="epoch")

    def __call__(self, observation: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        if info.get("new_trial") and info.get("trial", 0) > 0:
            self.controller.reset(np.ones(1, dtype=bool), scope="episode")
        commands = self.controller.step(self.layout.readings(observation))
        return self.layout.action(commands)[0]


def register_envs() -> None:
    """Register :data:`ENVIRONMENTS` with Gymnasium (again is harmless)."""
    for env_id, kwargs in ENVIRONMENTS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="evosub.adapters.gym_env:EvosubEnv",
            vector_entry_point="evosub.adapters.gym_env:EvosubVectorEnv",
            kwargs=dict(kwargs),
            disable_env_checker=False,
        )


register_envs()
