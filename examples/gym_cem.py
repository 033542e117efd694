"""evosub through Gymnasium: train a linear policy with the cross-entropy method on the
batched environment, or evaluate an evolved champion through the single one.

    python examples/gym_cem.py [--env evosub/Recharge-v0] [--generations 8] [--population 48]
    python examples/gym_cem.py --champion docs/results/r5/seed0 --env evosub/CtrnnLine-v0

Training: each member of the population is a weight matrix ``W`` (observation + bias →
actuators), its action ``tanh([obs, 1] @ W)``. The whole population runs at once in one
:class:`~evosub.adapters.gym_env.EvosubVectorEnv` (``num_envs`` = population): one batched
world, one numpy product for every member's action — no Python loop over members. A member's
score is its first episode's return (= the task's fitness); the best fifth refit the sampling
distribution.

Evaluation: the champion's controller drives the env through
:class:`~evosub.adapters.gym_env.ControllerPolicy`; the return printed is the fitness evolution
gives the same seed.
"""

from __future__ import annotations

import argparse

import gymnasium
import numpy as np

import evosub.adapters.gym_env  # noqa: F401  (registers the evosub/… environments)
from evosub.adapters.controllers import load_controller
from evosub.adapters.gym_env import ControllerPolicy


def episode_returns(vec: gymnasium.vector.VectorEnv, weights: np.ndarray, seed: int) -> np.ndarray:
    """``(population,)`` each member's first-episode return; ``weights`` ``(P, O + 1, A)``."""
    obs, _ = vec.reset(seed=seed)
    n = vec.num_envs
    total, running = np.zeros(n), np.ones(n, dtype=bool)
    while running.any():
        features = np.concatenate([obs, np.ones((n, 1))], axis=1)
        actions = np.tanh(np.einsum("po,poa->pa", features, weights))
        low, high = vec.single_action_space.low, vec.single_action_space.high
        obs, reward, terminated, truncated, _ = vec.step(np.clip(actions, low, high))
        total += np.where(running, reward, 0.0)
        running &= ~(terminated | truncated)
    return total


def train(env_id: str, generations: int, population: int, seed: int = 0) -> list[float]:
    """CEM over linear policies; the best return of each generation."""
    vec = gymnasium.make_vec(env_id, num_envs=population, vectorization_mode="vector_entry_point")
    rng = np.random.default_rng(seed)
    n_obs = vec.single_observation_space.shape[0]
    n_act = vec.single_action_space.shape[0]
    mean, std = np.zeros((n_obs + 1, n_act)), np.ones((n_obs + 1, n_act))
    best: list[float] = []
    try:
        for g in range(generations):
            weights = mean + std * rng.standard_normal((population, n_obs + 1, n_act))
            returns = episode_returns(vec, weights, seed=1000 * g)
            elite = weights[np.argsort(returns)[-max(2, population // 5):]]
            mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.05
            best.append(float(returns.max()))
            print(f"generation {g}: best {returns.max():.3f}  mean {returns.mean():.3f}")
    finally:
        vec.close()
    return best


def evaluate(champion: str, env_id: str, seed: int = 0) -> float:
    """The champion's return over one episode of ``env_id`` with ``seed``."""
    loaded = load_controller(champion)
    env = gymnasium.make(env_id)
    try:
        policy = ControllerPolicy(loaded.policy, env.unwrapped.layout)
        obs, info = env.reset(seed=seed)
        policy.start(env)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy(obs, info))
            total += reward
            done = terminated or truncated
    finally:
        env.close()
    print(f"{champion} on {env_id} (seed {seed}): return {total:.4f}, "
          f"fitness {info['fitness']:.4f}")
    return info["fitness"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="evosub/Recharge-v0")
    parser.add_argument("--generations", type=int, default=8)
    parser.add_argument("--population", type=int, default=48)
    parser.add_argument("--champion", default=None, help="a run folder or champion.json")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if args.champion:
        evaluate(args.champion, args.env, args.seed)
    else:
        train(args.env, args.generations, args.population, args.seed)


if __name__ == "__main__":
    main()
