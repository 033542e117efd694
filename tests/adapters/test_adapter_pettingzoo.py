"""The robots of a scene as a PettingZoo ParallelEnv: PettingZoo's API test, each agent
scored alone, an agent that dies leaves while the others go on, and the pursuit's rewards
for predator and prey."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from pettingzoo.test import parallel_api_test

from evosub.adapters.pettingzoo_env import PAIR, EvosubParallelEnv
from evosub.spec.scenes import load_scene
from evosub.worlds.contact import TOLERANCE
from evosub.worlds.tasks import PhiTask

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("engine", ["kinematic", "pybullet"])
def test_the_pair_passes_pettingzoo_s_parallel_api_test(engine):
    env = EvosubParallelEnv(engine=engine, steps=60)
    try:
        assert env.possible_agents == ["robot_0", "robot_1"]
        parallel_api_test(env, num_cycles=70)
    finally:
        env.close()


def test_each_agent_is_rewarded_for_its_own_robot_and_a_dead_one_leaves():
    env = EvosubParallelEnv(steps=100, render_mode="rgb_array")
    try:
        obs, infos = env.reset(seed=4)
        assert set(obs) == {"robot_0", "robot_1"} and not np.array_equal(
            obs["robot_0"], obs["robot_1"])
        phi = PhiTask(life=100)
        phi.reset(2)
        ended = {}
        for t in range(100):
            actions = {"robot_0": np.array([1.0, 1.0]), "robot_1": np.array([0.0, 0.0])}
            live = list(env.agents)
            obs, rewards, terminations, truncations, infos = env.step(actions)
            events = {k: v[0] for k, v in env.world.events().items()}
            readings = {k: v[0] for k, v in env.world.observations().items()}
            before = phi.fitness().copy()
            phi.step(readings, {}, events)
            for agent in live:  # the agent's reward is Φ of its own robot, nobody else's
                r = int(agent[-1])
                assert rewards[agent] == pytest.approx(phi.fitness()[r] - before[r], abs=1e-12)
                if terminations[agent] or truncations[agent]:
                    ended[agent] = (t, terminations[agent])
            if not env.agents:
                break
        frame = env.render()
    finally:
        env.close()
    # robot 0 drives flat out and empties its battery; robot 1 stands still, outlives it
    # and is truncated at the life limit
    assert ended["robot_0"][1] and ended["robot_0"][0] < 99
    assert ended["robot_1"] == (99, False)
    assert frame.shape[2] == 3


def test_any_scene_file_with_robots_is_an_environment():
    scene, _, _ = load_scene(PAIR)
    assert len(scene.robots) == 2
    env = EvosubParallelEnv(scene="recharge", steps=5)
    try:
        assert env.possible_agents == ["robot_0"]
        parallel_api_test(env, num_cycles=6)
    finally:
        env.close()


def test_the_predator_prey_arena_is_an_environment_of_two_agents():
    """The co-evolution chapter's arena (issue 12): the predator's observation carries its
    camera's 5 sectors beside the channels every robot has; both robots act and are scored."""
    env = EvosubParallelEnv(scene="predator_prey", steps=40)
    try:
        assert env.possible_agents == ["robot_0", "robot_1"]
        camera = env.layout.channels["camera"]
        assert camera.stop - camera.start == 5
        parallel_api_test(env, num_cycles=50)
        obs, _ = env.reset(seed=3)
        start = env.world.poses()[0, :, :2].copy()
        for _ in range(10):
            obs, rewards, *_ = env.step({a: np.ones(2, np.float32) for a in env.agents})
        moved = np.hypot(*(env.world.poses()[0, :, :2] - start).T)
        assert moved[1] > 1.5 * moved[0] > 0  # the prey's wheels turn twice as fast
    finally:
        env.close()


def test_the_pursuit_pays_predator_and_prey_the_task_s_rewards_and_ends_at_contact(tmp_path):
    """A hand-made contact episode: the two robots start facing each other on the arena's
    middle line (no random heading) and drive flat out. Until their bodies touch (centres no
    farther apart than their radii and the contact tolerance, checked here from the poses)
    nobody is terminated; at the step t they touch both are, and the rewards are the pursuit's
    — the predator 0 and then 1 − t/life, the prey 1 (its fitness while uncaught) and then
    t/life − 1 — so each side's rewards add up to its fitness: 1 − t/life and t/life."""
    scene = yaml.safe_load((ROOT / "worlds" / "scenes" / "predator_prey.yaml").read_text())
    for robot in scene["robots"]:
        del robot["randomise"]
    path = tmp_path / "head_on.yaml"
    path.write_text(yaml.safe_dump(scene))
    life = 60
    env = EvosubParallelEnv(scene=path, task="pursuit", steps=life)
    try:
        env.reset(seed=2)
        reach = sum(r.model.radius for r in env.spec_.world.robots) + TOLERANCE
        got: dict[str, list[float]] = {"robot_0": [], "robot_1": []}
        gaps, t = [], 0
        while env.agents:
            _, rewards, terminations, truncations, _ = env.step(
                {a: np.ones(2) for a in env.agents})
            t += 1
            for agent, reward in rewards.items():
                got[agent].append(reward)
            xy = env.world.poses()[0, :, :2]
            gaps.append(float(np.hypot(*(xy[0] - xy[1]))))
            touching = gaps[-1] <= reach
            assert terminations == {"robot_0": touching, "robot_1": touching}, (t, gaps[-1])
            assert not any(truncations.values()) or t == life
        fitness = env.fitness()
    finally:
        env.close()
    assert 2 < t < life and gaps[-2] > reach  # they met head-on, well before the life limit
    assert np.all(np.diff(gaps) < 0)  # closing in every step
    assert got["robot_0"] == pytest.approx([0.0] * (t - 1) + [1 - t / life], abs=1e-12)
    assert got["robot_1"] == pytest.approx([1.0] + [0.0] * (t - 2) + [t / life - 1], abs=1e-12)
    assert fitness == pytest.approx([1 - t / life, t / life], abs=1e-12)
