"""The Gymnasium adapter: every registered environment passes Gymnasium's checker, an evolved
controller driven through an environment scores what evolution scores, and the vector
environment's entries are the single environment's episodes."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from evosub.adapters.gym_env import (
    ENVIRONMENTS,
    ControllerPolicy,
    EvosubEnv,
    EvosubVectorEnv,
)
from evosub.adapters.stepper import EpisodeSpec
from evosub.run.champion import load_champion
from evosub.run.setup import install, stage_setup
from evosub.spec.experiment import load_experiment
from evosub.worlds.engines import make_world
from evosub.worlds.episode import SignalActuators, play
from evosub.worlds.tasks import arena_bounds

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("env_id", sorted(ENVIRONMENTS))
def test_every_registered_environment_passes_gymnasium_s_checker(env_id):
    scene = "Pole" not in env_id
    env = gymnasium.make(env_id, render_mode="rgb_array" if scene else None)
    try:
        check_env(env.unwrapped, skip_render_check=not scene)
        obs, info = env.reset(seed=3)
        assert env.observation_space.contains(obs)
        assert info["fitness"] == 0.0 and info["trial"] == 0
        if scene:
            frame = env.render()
            assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
            assert frame.std() > 0  # a picture, not a blank
    finally:
        env.close()


def _drive(env: EvosubEnv, policy: ControllerPolicy, seed: int) -> tuple:
    """Total reward, last info, steps taken, terminated, truncated of one episode."""
    obs, info = env.reset(seed=seed)
    policy.start(env)
    total, steps, terminated, truncated = 0.0, 0, False, False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        assert env.observation_space.contains(obs)
        total += reward
        steps += 1
    return total, info, steps, terminated, truncated


def _played(setup, genes: np.ndarray, seed: int) -> tuple[float, int, tuple]:
    """Fitness, control steps and last pose of ``play``'s episode (what evolution runs)."""
    world = make_world(setup.world, 1, setup.engine)
    controller = setup.controller()
    install(controller, setup.gmap, genes[None])
    task = setup.task.build(life=setup.plan.steps)
    task.reset(1, arena_bounds(setup.world.arena.segments()) if hasattr(setup.world, "arena")
               else None)
    steps = []
    policy = SignalActuators(controller, setup.signals) if setup.signals else controller
    try:
        play(world, policy, [seed], setup.plan, task=task, on_step=lambda t, o, c: steps.append(t))
        pose = tuple(world.poses()[0, 0])
    finally:
        world.close()
    return float(task.fitness()[0]), len(steps), pose


CASES = {
    "recharge": None,
    "ctrnn_line": ROOT / "docs" / "results" / "r5" / "seed0",  # R5's champion: it scores
    "ctrnn_tmaze": None,
    "esp_double_pole": None,
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_controller_driven_through_the_env_scores_what_evolution_scores(name):
    """``play``'s episode of a genome with seed s — what the evaluator scores — is the env's
    episode with seed s: fitness, steps and where the robot ends (the line: six trials and a
    switching reward; the T-maze: five trials and poison; the cart-pole: a force from a
    controller signal)."""
    if CASES[name] is None:
        setup = stage_setup(load_experiment(name), 0, trials=1, batch=1)
        genes = setup.gmap.layout.random(np.random.default_rng(5), 3)
    else:
        champion = load_champion(CASES[name])
        setup, genes = champion.setup, np.stack([champion.genes] * 3)
    if setup.plan.trials > 1:  # every trial of the plan, shorter: seconds, not a minute
        setup = replace(setup, plan=replace(setup.plan, trial_steps=(60,) * setup.plan.trials))
    seeds = [11, 12, 13]
    played = [_played(setup, row, seed) for row, seed in zip(genes, seeds)]
    env = EvosubEnv(EpisodeSpec.of_setup(setup, name))
    try:
        got = []
        for row, seed in zip(genes, seeds):
            controller = setup.controller()
            install(controller, setup.gmap, row[None])
            policy = ControllerPolicy(
                SignalActuators(controller, setup.signals) if setup.signals else controller,
                env.layout,
            )
            total, info, steps, terminated, truncated = _drive(env, policy, seed)
            assert terminated != truncated
            assert total == pytest.approx(info["fitness"], abs=1e-9)
            got.append((info["fitness"], steps, tuple(env.episodes.world.poses()[0, 0])))
    finally:
        env.close()
    assert got == played
    assert len(set(got)) == 3  # three different episodes: a real comparison


def test_terminated_means_the_battery_ran_out_and_truncated_the_life_limit():
    env = gymnasium.make("evosub/Recharge-v0")
    try:
        env.reset(seed=0)
        steps, terminated, truncated = 0, False, False
        while not (terminated or truncated):  # full speed ahead: the battery runs out
            _, _, terminated, truncated, _ = env.step(np.array([1.0, 1.0], np.float64))
            steps += 1
        life = env.unwrapped.spec_.plan.steps
        assert terminated and not truncated and steps < life
        assert env.unwrapped.episodes.world.events()["battery_empty"][0, 0]
    finally:
        env.close()
    env = gymnasium.make("evosub/EspAvoid-v0")  # its battery outlives the episode
    try:
        env.reset(seed=0)
        life = env.unwrapped.spec_.plan.steps
        for k in range(life):  # standing still: Φ = 0 each step, and the life limit ends it
            _, reward, terminated, truncated, _ = env.step(np.zeros(2, np.float64))
            assert reward == 0.0 and not terminated
            assert truncated == (k == life - 1)
    finally:
        env.close()


@pytest.mark.parametrize("name", ["recharge", "ctrnn_tmaze"])
def test_vector_entries_are_the_single_env_s_episodes_whatever_their_neighbours(name):
    """Entries end at different steps and restart alone; each entry's rewards, observations
    and ends are those of a single env playing the same seeds with the same actions."""
    spec = EpisodeSpec.of_setup(stage_setup(load_experiment(name), 0, trials=1, batch=1), name)
    if spec.plan.trials > 1:  # five shorter trials: entries restart within the test
        spec = replace(spec, plan=replace(spec.plan, trial_steps=(40,) * spec.plan.trials))
    n, steps = 3, 400
    rng = np.random.default_rng(2)
    vec = EvosubVectorEnv(n, spec)
    single = EvosubEnv(spec)
    try:
        actions = rng.uniform(-1, 1, (steps, n, 2)).astype(np.float64)
        actions[:, 0] = 1.0  # entry 0 drives flat out: its battery ends episodes early
        obs, _ = vec.reset(seed=40)
        rows = [obs]
        rewards, ends = [], []
        for t in range(steps):
            obs, reward, terminated, truncated, infos = vec.step(actions[t])
            assert vec.observation_space.contains(obs)
            rewards.append(reward)
            ends.append(terminated | 2 * truncated)
            rows.append(obs)
        rewards, ends = np.array(rewards), np.array(ends)
        assert (ends[:, 0] > 0).sum() >= 2  # entry 0 restarted at least twice
        for k in range(n):
            episode = 0
            obs, _ = single.reset(seed=vec.episode_seed(k, episode))
            np.testing.assert_array_equal(obs, rows[0][k])
            for t in range(steps):
                obs, reward, terminated, truncated, _ = single.step(actions[t, k])
                assert reward == rewards[t, k]
                assert int(terminated) | 2 * int(truncated) == ends[t, k]
                if terminated or truncated:
                    episode += 1
                    obs, _ = single.reset(seed=vec.episode_seed(k, episode))
                np.testing.assert_array_equal(obs, rows[t + 1][k])
    finally:
        vec.close()
        single.close()


def test_make_vec_gives_the_batched_env_and_gymnasium_s_vector_checks_pass():
    vec = gymnasium.make_vec("evosub/EspAvoid-v0", num_envs=4,
                             vectorization_mode="vector_entry_point")
    try:
        assert isinstance(vec, EvosubVectorEnv) and vec.num_envs == 4
        obs, infos = vec.reset(seed=1)
        assert obs.shape == (4, 18) and vec.observation_space.contains(obs)
        again, _ = vec.reset(seed=1)
        np.testing.assert_array_equal(obs, again)
        assert not np.array_equal(obs[0], obs[1])  # entries have their own seeds
        obs, reward, terminated, truncated, infos = vec.step(vec.action_space.sample())
        assert reward.shape == terminated.shape == truncated.shape == (4,)
    finally:
        vec.close()


def test_the_engine_is_an_option():
    env = gymnasium.make("evosub/Recharge-v0", engine="pybullet")
    try:
        assert type(env.unwrapped.episodes.world).__name__ == "BulletWorld"
        check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()
