"""The fleet world's eight robots as a PettingZoo ParallelEnv: PettingZoo's API test (its
warnings are failures), each agent's 26 inputs and 10 outputs, rewards from the scenario's
task, and a robot that dies leaving ``agents`` while the others go on."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from evosub.adapters.fleet_env import FLEETS, SCENARIOS, FleetParallelEnv
from evosub.spec.evolution import TaskSpec
from evosub.worlds.engines import make_world
from evosub.worlds.episode import episode_streams

LIFE = 40


@pytest.fixture(scope="module")
def env():
    env = FleetParallelEnv("office_predator_prey", steps=LIFE)
    yield env
    env.close()


def test_the_fleet_passes_pettingzoo_s_parallel_api_test(env):
    assert env.possible_agents == [f"robot_{i}" for i in range(8)]
    assert env.observation_space("robot_3").shape == (26,)
    assert env.action_space("robot_3").shape == (10,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # "live agent was not given …" and the like
        parallel_api_test(env, num_cycles=LIFE + 5)


def test_every_shipped_fleet_world_has_its_scenario_s_task():
    assert {p.stem for p in FLEETS.glob("*.yaml")} == set(SCENARIOS)


def test_agents_act_their_own_robots_are_paid_the_task_s_rewards_and_the_dead_leave(env):
    """The env's episode is the world's own, stepped with each agent's 10 outputs at its
    robot; each reward is that robot's change of the scenario task's fitness, computed here
    beside it; a robot is terminated the step it dies and gone from ``agents`` after."""
    seed = 5
    obs, _ = env.reset(seed=seed)
    world = make_world(env.scene, 1, "kinematic")
    direct = world.reset(episode_streams([seed])[0])
    task = TaskSpec(name="fleet_predator_prey").build(life=LIFE)
    task.reset(1, env.scene.grid.grid.bounds)
    task.see_poses(world.poses())  # the new-ground term reads the poses
    rng = np.random.default_rng(0)
    space = env.observation_space("robot_0")
    died, truncated, before = {}, set(), np.zeros(8)
    for t in range(LIFE):
        for agent, o in obs.items():
            r = int(agent.split("_")[1])
            assert space.contains(o)
            np.testing.assert_array_equal(o, np.concatenate([direct[c][0, r] for c in direct]))
        live = list(env.agents)
        actions = {a: rng.normal(size=10) for a in live}
        commands = {name: np.zeros((1, 8, w)) for name, w in
                    (("steering", 5), ("throttle", 3), ("memory", 2))}
        for agent, action in actions.items():
            r = int(agent.split("_")[1])
            commands["steering"][0, r] = action[:5]
            commands["throttle"][0, r] = action[5:8]
            commands["memory"][0, r] = action[8:]
        obs, rewards, terminations, truncations, _ = env.step(actions)
        direct = world.step(commands)
        events = world.events()
        task.step(direct, commands, events)
        task.see_poses(world.poses())
        after = task.fitness()[0]
        assert set(rewards) == set(terminations) == set(live)
        for agent in live:
            r = int(agent.split("_")[1])
            assert rewards[agent] == pytest.approx(after[r] - before[r], abs=1e-12)
            assert terminations[agent] == (not events["alive"][0, r])
            if terminations[agent]:
                died[agent] = t
            if truncations[agent]:
                truncated.add(agent)
        before = after
        assert env.agents == [a for a in live if a not in died and a not in truncated]
        np.testing.assert_array_equal(env.world.poses(), world.poses())
        if not env.agents:
            break
    # random outputs crash some robots in the corridors; the others last the whole episode
    assert died and truncated and set(died).isdisjoint(truncated)
    assert set(died) | truncated == set(env.possible_agents)
