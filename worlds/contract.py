"""``check_world``: the World protocol's contract, checked on a real world.

In the spirit of Gymnasium's ``check_env``: given a way to build a world of any batch size, it
drives one with random commands and checks what every engine promises
(:mod:`evosub.worlds.protocol`) — readings of exactly the declared channels and widths, finite;
seeded resets that reproduce bit for bit; batch entries independent of each other (entry ``i``
of a batch equals the same seed alone); ``reset`` with a mask leaving the other entries alone;
arrays handed out never changed afterwards; events and poses of the promised shapes. Every
shipped scene on every engine, and the cart-pole, pass it in the test suite; a new engine or
world should too.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from evosub.worlds.protocol import World

ACTUATOR_WIDTHS = {"wheels": 2, "gripper": 2, "force": 1, "steering": 5, "throttle": 3,
                   "memory": 2}
"""Widths of the actuators an engine may declare (commands are ``(batch, robots, width)``)."""


class ContractError(AssertionError):
    """A world that breaks the World protocol; the message says which promise."""


def _fail(message: str) -> ContractError:
    return ContractError(message)


def random_commands(world: World, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Commands for every actuator: wheels and force in [−1, 1], gripper targets in [0, 1]."""
    out = {}
    for name in world.actuators:
        width = ACTUATOR_WIDTHS.get(name)
        if width is None:
            raise _fail(f"unknown actuator {name!r} (known: {', '.join(ACTUATOR_WIDTHS)})")
        low = 0.0 if name == "gripper" else -1.0
        out[name] = rng.uniform(low, 1.0, (world.batch, world.n_robots, width))
    return out


def _check_readings(world: World, readings: dict[str, np.ndarray], when: str) -> None:
    if set(readings) != set(world.channels):
        raise _fail(f"{when}: readings {sorted(readings)} but channels {sorted(world.channels)}")
    for name, width in world.channels.items():
        shape = (world.batch, world.n_robots, width)
        value = np.asarray(readings[name])
        if value.shape != shape:
            raise _fail(f"{when}: channel {name!r} has shape {value.shape}, expected {shape}")
        if not np.isfinite(value).all():
            raise _fail(f"{when}: channel {name!r} holds non-finite values")


def _check_events(world: World, when: str) -> None:
    for name, value in world.events().items():
        shape = np.shape(value)
        if shape[:2] != (world.batch, world.n_robots):
            raise _fail(f"{when}: event {name!r} has shape {shape}, expected (batch, robots, …)")
    poses = world.poses()
    if poses.shape != (world.batch, world.n_robots, 3) or not np.isfinite(poses).all():
        raise _fail(f"{when}: poses() must be finite (batch, robots, 3), got {poses.shape}")


def _episode(
    world: World, seeds: Sequence[int], commands: Sequence[dict[str, np.ndarray]]
) -> list[dict[str, np.ndarray]]:
    out = [world.reset(list(seeds))]
    for command in commands:
        out.append(world.step(command))
    return out


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray], rows: slice | int) -> bool:
    return all(np.array_equal(np.asarray(a[k])[rows], np.asarray(b[k])[rows]) for k in a)


def check_world(make: Callable[[int], World], steps: int = 8, seed: int = 0) -> None:
    """Check the World contract on worlds built by ``make(batch)``.

    Raises:
        ContractError: naming the first promise the world breaks.
    """
    rng = np.random.default_rng(seed)
    with make(3) as world:
        if world.batch != 3 or world.n_robots < 1:
            raise _fail(f"make(3) built batch {world.batch} with {world.n_robots} robot(s)")
        if not all(isinstance(w, int) and w > 0 for w in world.channels.values()):
            raise _fail(f"channel widths must be positive integers: {world.channels}")
        commands = [random_commands(world, rng) for _ in range(steps)]
        seeds = [seed + 11, seed + 12, seed + 13]
        first = _episode(world, seeds, commands)
        for t, readings in enumerate(first):
            _check_readings(world, readings, f"step {t}")
        _check_events(world, f"step {steps}")
        kept = {k: v.copy() for k, v in first[0].items()}
        again = _episode(world, seeds, commands)
        for t, (a, b) in enumerate(zip(first, again)):
            if not _same(a, b, slice(None)):
                raise _fail(f"step {t}: the same seeds and commands gave other readings")
        if not _same(kept, first[0], slice(None)):
            raise _fail("an array handed out by reset() changed later (return fresh arrays)")
        before = world.observations()
        mask = np.array([False, True, False])
        after = world.reset([seeds[0] + 100, seeds[1], seeds[2] + 100], mask=mask)
        if not (_same(before, after, 0) and _same(before, after, 2)):
            raise _fail("reset(seeds, mask) changed an entry outside the mask")
        if not _same(first[0], after, 1):
            raise _fail("reset(seeds, mask) did not restart the masked entry from its seed")
    with make(1) as alone:
        solo = _episode(alone, [seeds[1]], [{k: v[1:2] for k, v in c.items()} for c in commands])
    for t, (a, b) in enumerate(zip(first, solo)):
        if not all(np.array_equal(np.asarray(a[k])[1], np.asarray(b[k])[0]) for k in a):
            raise _fail(f"step {t}: entry 1 of a batch differs from the same seed alone")
