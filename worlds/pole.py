"""Cart-pole balancing, single and double pole, batched over P — numpy only (no pybullet).

The standard neuroevolution benchmark ESP and NEAT report evaluation counts on. Equations of
motion: Wieland (1991), as coded by Sutton, Anderson and Gomez and carried into Stanley's NEAT
code (source read: neat-python's ``dpole_integrate.hpp``, "a direct ripoff from Stanley's C++
code … written by Richard Sutton, Charles Anderson, and Faustino Gomez"). For each pole ``i``
(half-length ``l_i``, mass ``m_i``, angle ``θ_i`` from upright) with ``g = −9.8``:

    t_i = μ_p θ̇_i / (m_i l_i)
    F̃_i = m_i l_i θ̇_i² sin θ_i + ¾ m_i cos θ_i (t_i + g sin θ_i)
    m̃_i = m_i (1 − ¾ cos² θ_i)
    ẍ   = (F − μ_c sgn ẋ + Σ F̃_i) / (M + Σ m̃_i)
    θ̈_i = −¾ (ẍ cos θ_i + g sin θ_i + t_i) / l_i

integrated by 4th-order Runge–Kutta with τ = 0.01 s, two steps per network action (as that
code does), force ``F = 10 N · u`` for an action ``u ∈ [−1, 1]``. Constants: cart 1 kg, poles
0.5 m and 0.05 m half-length, 0.1 kg and 0.01 kg, μ_p = 2·10⁻⁶; the NEAT code has no cart
friction (μ_c = 0, the default here; Wieland's 5·10⁻⁴ is an option). Failure: ``|x| > 2.4 m``
or a pole beyond 36° (double) / 12° (single, the classic bound). Start: long pole at 4.5°,
everything else at rest (the setting summarised for Gomez & Schmidhuber 2005 at
cybertronai.github.io/schmidhuber-problems/double-pole-no-velocity).

Observations are scaled as in the NEAT code: ``x/4.8, ẋ/2, θ_i/0.52, θ̇_i/2``; without
velocities only ``x/4.8, θ_i/0.52`` (the non-Markov task). Fitness is the number of actions the
poles stay up, up to ``max_steps`` (the papers count success at 100,000 steps for the double
pole with velocities).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np


@dataclass(frozen=True)
class PoleConfig:
    """One pole-balancing task.

    Attributes:
        n_poles: 1 or 2.
        velocities: Whether the observation includes the velocities (Markov task).
        half_lengths: Pole half-lengths (m), long pole first.
        masses: Pole masses (kg).
        cart_mass: Cart mass (kg).
        force: Force (N) of a full action.
        mu_p: Pole hinge friction.
        mu_c: Cart–track friction.
        gravity: As in the source code, negative.
        dt: Runge–Kutta step (s).
        substeps: Runge–Kutta steps per action.
        track: Half-length of the track (m).
        fail_angle_deg: Largest pole angle before failure.
        initial_angle_deg: Long pole's starting angle.
        initial_angle_spread_deg: Half-width of a uniform spread of that angle drawn from
            each episode's seed (0: the classic fixed start).
        max_steps: Actions after which an episode counts as balanced.
    """

    n_poles: int = 2
    velocities: bool = True
    half_lengths: tuple[float, ...] = (0.5, 0.05)
    masses: tuple[float, ...] = (0.1, 0.01)
    cart_mass: float = 1.0
    force: float = 10.0
    mu_p: float = 0.000002
    mu_c: float = 0.0
    gravity: float = -9.8
    dt: float = 0.01
    substeps: int = 2
    track: float = 2.4
    fail_angle_deg: float = 36.0
    initial_angle_deg: float = 4.5
    initial_angle_spread_deg: float = 0.0
    max_steps: int = 100_000

    @property
    def n_obs(self) -> int:
        """Observation width: 2 + 2·poles with velocities, 1 + poles without."""
        return (2 + 2 * self.n_poles) if self.velocities else (1 + self.n_poles)


def single_pole(**changes: object) -> PoleConfig:
    """The single long pole (12° bound), with velocities unless told otherwise."""
    base = PoleConfig(n_poles=1, half_lengths=(0.5,), masses=(0.1,), fail_angle_deg=12.0)
    return replace(base, **changes)  # type: ignore[arg-type]


def double_pole(**changes: object) -> PoleConfig:
    """Wieland's double pole (36° bound), with velocities unless told otherwise."""
    return replace(PoleConfig(), **changes)  # type: ignore[arg-type]


class PoleBalancing:
    """A batch of independent carts; failed entries freeze and keep their step count.

    State columns: ``x, ẋ, θ_1, θ̇_1[, θ_2, θ̇_2]``.
    """

    def __init__(self, config: PoleConfig) -> None:
        if config.n_poles not in (1, 2) or len(config.half_lengths) < config.n_poles:
            raise ValueError("pole balancing supports 1 or 2 poles with a length and mass each")
        self.config = config
        n = config.n_poles
        self._l = np.asarray(config.half_lengths[:n], dtype=float)
        self._m = np.asarray(config.masses[:n], dtype=float)
        self.state = np.zeros((0, 2 + 2 * n))
        self.steps = np.zeros(0, dtype=np.int64)
        self.failed = np.zeros(0, dtype=bool)

    def reset(self, batch: int, initial: np.ndarray | None = None) -> np.ndarray:
        """Start ``batch`` carts (from ``initial`` ``(P, 2+2n)`` if given); the observation."""
        n = self.config.n_poles
        if initial is None:
            self.state = np.zeros((batch, 2 + 2 * n))
            self.state[:, 2] = math.radians(self.config.initial_angle_deg)
        else:
            self.state = np.array(initial, dtype=float).reshape(batch, 2 + 2 * n)
        self.steps = np.zeros(batch, dtype=np.int64)
        self.failed = self._out_of_bounds(self.state)
        return self.observe()

    def observe(self) -> np.ndarray:
        """Scaled observation ``(P, n_obs)``."""
        s, n = self.state, self.config.n_poles
        cols = [s[:, 0] / 4.8]
        if self.config.velocities:
            cols.append(s[:, 1] / 2.0)
        for i in range(n):
            cols.append(s[:, 2 + 2 * i] / 0.52)
            if self.config.velocities:
                cols.append(s[:, 3 + 2 * i] / 2.0)
        return np.stack(cols, axis=1)

    def derivatives(self, s: np.ndarray, force: np.ndarray) -> np.ndarray:
        """Time derivative of states ``s (P, 2+2n)`` under forces ``(P,)`` (Wieland 1991)."""
        c, g = self.config, self.config.gravity
        theta, omega = s[:, 2::2], s[:, 3::2]
        sin, cos = np.sin(theta), np.cos(theta)
        ml = self._l * self._m
        t = c.mu_p * omega / ml
        f_eff = ml * omega**2 * sin + 0.75 * self._m * cos * (t + g * sin)
        m_eff = self._m * (1.0 - 0.75 * cos**2)
        acc = (force - c.mu_c * np.sign(s[:, 1]) + f_eff.sum(axis=1)) / (
            c.cart_mass + m_eff.sum(axis=1)
        )
        alpha = -0.75 * (acc[:, None] * cos + g * sin + t) / self._l
        d = np.empty_like(s)
        d[:, 0], d[:, 1] = s[:, 1], acc
        d[:, 2::2], d[:, 3::2] = omega, alpha
        return d

    def _rk4(self, s: np.ndarray, force: np.ndarray) -> np.ndarray:
        h = self.config.dt
        k1 = self.derivatives(s, force)
        k2 = self.derivatives(s + 0.5 * h * k1, force)
        k3 = self.derivatives(s + 0.5 * h * k2, force)
        k4 = self.derivatives(s + h * k3, force)
        return s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def _out_of_bounds(self, s: np.ndarray) -> np.ndarray:
        limit = math.radians(self.config.fail_angle_deg)
        return (np.abs(s[:, 0]) > self.config.track) | (np.abs(s[:, 2::2]) > limit).any(axis=1)

    def step(self, action: np.ndarray) -> np.ndarray:
        """Apply actions ``(P,)`` in [−1, 1] to the carts still up; returns the observation."""
        force = self.config.force * np.clip(np.asarray(action, dtype=float).reshape(-1), -1, 1)
        alive = ~self.failed
        s = self.state[alive]
        f = force[alive]
        for _ in range(self.config.substeps):
            s = self._rk4(s, f)
        self.state[alive] = s
        self.steps[alive] += 1
        self.failed[alive] = self._out_of_bounds(s)
        return self.observe()


class PoleWorld:
    """The cart-pole as a :class:`~evosub.worlds.protocol.World`: channel ``pole``, actuator
    ``force``.

    One "robot" per entry: the reading is ``(P, 1, n_obs)`` (the scaled observation), the
    command ``{"force": (P, 1, 1)}`` in [−1, 1] × ``config.force``. An entry's start depends on
    its seed alone (the long pole's angle, when ``initial_angle_spread_deg`` > 0), so the cart
    follows the World contract every engine follows. A failed cart freezes; ``events()`` says
    whether it has failed and how many actions it stayed up — all a balance task needs.
    """

    def __init__(self, config: PoleConfig, batch: int = 1) -> None:
        if batch < 1:
            raise ValueError(f"batch must be >= 1, got {batch}")
        self.config = config
        self.batch = batch
        self.n_robots = 1
        self.channels: dict[str, int] = {"pole": config.n_obs}
        self.actuators: tuple[str, ...] = ("force",)
        self.steps = 0
        self._cart = PoleBalancing(config)
        self._cart.reset(batch, self.initial_states([0] * batch))
        self._obs = self._cart.observe()

    def initial_states(self, seeds: Sequence[int | np.random.SeedSequence]) -> np.ndarray:
        """Start states ``(P, 2 + 2·poles)``: at rest, the long pole at its (spread) angle."""
        n = self.config.n_poles
        out = np.zeros((len(seeds), 2 + 2 * n))
        angle = np.full(len(seeds), self.config.initial_angle_deg)
        spread = self.config.initial_angle_spread_deg
        if spread > 0:
            angle += [np.random.default_rng(s).uniform(-spread, spread) for s in seeds]
        out[:, 2] = np.radians(angle)
        return out

    def reset(
        self, seeds: Sequence[int | np.random.SeedSequence], mask: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """Start the carts of every entry (or of ``mask``) from their seeds."""
        if len(seeds) != self.batch:
            raise ValueError(
                f"reset needs {self.batch} seeds (one per batch entry), got {len(seeds)}"
            )
        todo = np.ones(self.batch, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        fresh = PoleBalancing(self.config)
        fresh.reset(int(todo.sum()), self.initial_states([s for s, t in zip(seeds, todo) if t]))
        cart = self._cart
        cart.state, cart.steps, cart.failed = (
            cart.state.copy(),
            cart.steps.copy(),
            cart.failed.copy(),
        )
        cart.state[todo], cart.steps[todo], cart.failed[todo] = (
            fresh.state,
            fresh.steps,
            fresh.failed,
        )
        if todo.all():
            self.steps = 0
        self._obs = cart.observe()
        return self.observations()

    def step(self, commands: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Push every cart still up by ``commands["force"]`` ``(P, 1, 1)`` for one action."""
        unknown = set(commands) - set(self.actuators)
        if unknown:
            raise KeyError(f"unknown actuator(s) {sorted(unknown)} (this world has: force)")
        force = np.asarray(commands["force"], dtype=float)
        if force.shape != (self.batch, 1, 1):
            raise ValueError(f"force must be {(self.batch, 1, 1)}, got {force.shape}")
        if not np.isfinite(force).all():
            force = np.nan_to_num(force, nan=0.0, posinf=1.0, neginf=-1.0)
        self._obs = self._cart.step(force[:, 0, 0])
        self.steps += 1
        return self.observations()

    def observations(self) -> dict[str, np.ndarray]:
        """``{"pole": (P, 1, n_obs)}`` (a copy)."""
        return {"pole": self._obs[:, None, :].copy()}

    def poses(self) -> np.ndarray:
        """``(P, 1, 3)``: the cart's position, 0, and the long pole's angle (radians)."""
        out = np.zeros((self.batch, 1, 3))
        out[:, 0, 0] = self._cart.state[:, 0]
        out[:, 0, 2] = self._cart.state[:, 2]
        return out

    def events(self) -> dict[str, np.ndarray]:
        """``failed`` (a pole fell or the cart left the track) and ``balanced`` (actions up)."""
        return {
            "failed": self._cart.failed[:, None].copy(),
            "balanced": self._cart.steps[:, None].copy(),
        }

    def close(self) -> None:
        """Nothing to release: the carts are numpy arrays."""

    def __enter__(self) -> PoleWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
