"""A hand-set predator against a still and a wandering prey in R4's world (the paper on evolution
and learning, §1.4), on both engines.

Usage::

    python benchmarks/r4_pursuit_check.py [--tournaments 20] [--engines kinematic pybullet]

Before co-evolving anything, the world and the task must pay what the chapter's predators
learn: a predator that locks the prey in its visual field and drives at it catches a prey
that stands still quickly, and one that runs about (at twice its speed) less quickly. The
predator here turns toward the darkest part of its camera's view — the prey is black on the
white walls — and goes straight at full speed when the prey is centred, spinning in place
when it sees nothing; the wandering prey drives at full speed and turns away from whatever
its IR sees (a Braitenberg avoider, which also shies from the predator at 3 cm). Each
tournament is ``predator_prey`` with its random start orientations and the ``pursuit`` task
(500 steps of 0.1 s, ended at contact); the same seeds on both engines. It prints, per engine
and prey, the time to contact (mean, median, in steps) and the share of tournaments caught.

Measured (17 Dec 2026, 20 tournaments, seeds ``SeedSequence([4000, k])``)::

    | engine | prey | mean TtC (steps) | median | caught |
    |---|---|---|---|---|
    | kinematic | still | 40.5 | 38 | 20/20 |
    | kinematic | wandering | 109.0 | 38 | 17/20 |
    | pybullet | still | 40.5 | 38 | 20/20 |
    | pybullet | wandering | 85.8 | 38 | 18/20 |

The still prey is caught at the same step by both engines in every tournament (18 cm between
the bodies at 8 cm/s is 23 steps; the rest is turning to find the prey). The wandering prey is
often caught about as soon — it runs into the predator's view or gets stuck in a corner — but
escapes for the whole tournament three times in 20 in the kinematic engine and twice in
pybullet, which carries the mean; per tournament the two engines differ by 0–2 steps except in
one, where pybullet's prey is caught at step 41 and the kinematic one never.
"""

from __future__ import annotations

import argparse

import numpy as np

from evosub.spec.scenes import load_scene
from evosub.worlds.engines import make_world
from evosub.worlds.tasks import PursuitTask

FIRST_SEED = 4000
SECTORS = np.array([1.0, 0.5, 0.0, -0.5, -1.0])  # sector centres, left (+) to right (-)


def predator(camera: np.ndarray) -> np.ndarray:
    """``(P, 2)`` wheels: steer toward the darkness-weighted centre of the view."""
    dark = 1.0 - camera
    seen = dark.sum(axis=1)
    offset = (dark @ SECTORS) / np.maximum(seen, 1e-9)  # + the prey is to the left
    turn = 1.5 * offset
    wheels = np.clip(np.stack([1.0 - turn, 1.0 + turn], axis=1), -1.0, 1.0)
    search = np.array([-0.6, 0.6])  # nothing in view: turn on the spot to look for it
    return np.where((seen > 0.1)[:, None], wheels, search)


def still(ir: np.ndarray) -> np.ndarray:
    return np.zeros((ir.shape[0], 2))


def wandering(ir: np.ndarray) -> np.ndarray:
    """Full speed ahead, turning away from the side whose front IR sees more."""
    left = ir[:, 0] + ir[:, 1] + 1.5 * ir[:, 2]
    right = ir[:, 5] + ir[:, 4] + 1.5 * ir[:, 3]
    return np.clip(np.stack([1.0 - 2.0 * right, 1.0 - 2.0 * left], axis=1), -1.0, 1.0)


PREY = {"still": still, "wandering": wandering}


def tournaments(prey: str, n: int, engine: str, life: int = 500) -> np.ndarray:
    """``(n,)`` time to contact of ``n`` seeded tournaments (``life`` when never caught)."""
    scene, _, _ = load_scene("predator_prey")
    task = PursuitTask(life=life)
    task.reset(n)
    task.start_trial(0, np.zeros(n, dtype=np.int64))
    seeds = [np.random.SeedSequence([FIRST_SEED, k]) for k in range(n)]
    with make_world(scene, n, engine) as world:
        obs = world.reset(seeds)
        for _ in range(life):
            if task.done().all():
                break
            wheels = np.stack([predator(obs["camera"][:, 0]), PREY[prey](obs["ir"][:, 1])], 1)
            # a tournament is over at contact: its robots stop (the others go on)
            wheels = np.where(task.done()[:, None, None], 0.0, wheels)
            obs = world.step({"wheels": wheels})
            task.step(obs, {"wheels": wheels}, world.events())
    return task.time_to_contact()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tournaments", type=int, default=20)
    ap.add_argument("--engines", nargs="+", default=["kinematic", "pybullet"])
    args = ap.parse_args(argv)
    print("| engine | prey | mean TtC (steps) | median | caught |")
    print("|---|---|---|---|---|")
    for engine in args.engines:
        for prey in PREY:
            ttc = tournaments(prey, args.tournaments, engine)
            print(f"| {engine} | {prey} | {ttc.mean():.1f} | {np.median(ttc):.0f} | "
                  f"{(ttc < 500).sum()}/{ttc.size} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
