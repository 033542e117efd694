"""Generated 3 × 3 m coverage layouts of the generality paper's three kinds, for held-out tests.

The paper measures generality only on the eight environments evolution saw. A study can also
test its champions on layouts no run trained in (``held_out`` in the study file): drawn here
from a seeded generator, of the same three kinds as the stock coverage scenes — large spaces
(stubs of wall jutting in from the outline, and blocks or pillars), narrow corridors (a
serpentine, horizontal or vertical, of 3 to 5 walls) and mixed (a serpentine in one half, an
open room in the other). Each layout is written as an ordinary scene file, so it can be
replayed and inspected, and is checked like any other (a draw that puts an obstacle on the start
is drawn again). Every layout keeps the stock scenes' robot, start, walls and timing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from evosub.errors import SpecError
from evosub.files import write_text
from evosub.spec.scenes import load_scene

KINDS = ("large", "corridors", "mixed")
HALF = 1.5  # the arena's half side (m)
START = (-1.3, 1.3)


def _wall(a: tuple[float, float], b: tuple[float, float]) -> dict:
    return {"from": [round(float(a[0]), 3), round(float(a[1]), 3)],
            "to": [round(float(b[0]), 3), round(float(b[1]), 3)]}


def _serpentine(rng: np.random.Generator, x0: float, x1: float, vertical: bool) -> list[dict]:
    """3–5 walls across ``[x0, x1]`` (or, ``vertical``, along the whole height) leaving a 0.6 m
    gap alternately at either end: one corridor winding through the region."""
    n = int(rng.integers(3, 6))
    walls = []
    if vertical:  # walls at evenly spaced x from the top or the bottom: corridors run up/down
        xs = np.linspace(x0, x1, n + 2)[1:-1]
        for k, x in enumerate(xs):
            a, b = ((x, HALF), (x, -HALF + 0.6)) if k % 2 == 0 else ((x, -HALF), (x, HALF - 0.6))
            walls.append(_wall(a, b))
    else:  # walls at evenly spaced y from the left or the right edge of the region
        ys = np.linspace(HALF, -HALF, n + 2)[1:-1]
        for k, y in enumerate(ys):
            a, b = ((x0, y), (x1 - 0.6, y)) if k % 2 == 0 else ((x0 + 0.6, y), (x1, y))
            walls.append(_wall(a, b))
    return walls


def _stubs(rng: np.random.Generator, count: int) -> list[dict]:
    """Walls jutting in from ``count`` distinct sides of the outline, none closing the start's
    corner: from the top only right of x = −0.3, from the left only below y = 0.3."""
    walls = []
    for side in rng.permutation(4)[:count]:
        length = float(rng.uniform(0.6, 1.2))
        if side == 0:  # top
            x = float(rng.uniform(-0.3, 1.1))
            walls.append(_wall((x, HALF), (x, HALF - length)))
        elif side == 1:  # bottom
            x = float(rng.uniform(-1.1, 1.1))
            walls.append(_wall((x, -HALF), (x, -HALF + length)))
        elif side == 2:  # left
            y = float(rng.uniform(-1.1, 0.3))
            walls.append(_wall((-HALF, y), (-HALF + length, y)))
        else:  # right
            y = float(rng.uniform(-1.1, 1.1))
            walls.append(_wall((HALF, y), (HALF - length, y)))
    return walls


def _obstacles(rng: np.random.Generator, count: int, x0: float = -1.1, x1: float = 1.1) -> list:
    out = []
    for _ in range(count):
        x, y = float(rng.uniform(x0, x1)), float(rng.uniform(-1.1, 0.8))
        if rng.random() < 0.5:
            side = round(float(rng.uniform(0.3, 0.6)), 2)
            out.append({"shape": "box", "position": [round(x, 3), round(y, 3)],
                        "size": [side, side], "height": 0.15})
        else:
            out.append({"shape": "cylinder", "position": [round(x, 3), round(y, 3)],
                        "radius": round(float(rng.uniform(0.1, 0.25)), 2), "height": 0.15})
    return out


def layout(kind: str, rng: np.random.Generator, name: str) -> dict:
    """One layout of ``kind`` as a scene mapping (see the module doc)."""
    if kind == "large":
        walls, obstacles = _stubs(rng, int(rng.integers(2, 5))), _obstacles(
            rng, int(rng.integers(0, 3)))
    elif kind == "corridors":
        walls, obstacles = _serpentine(rng, -HALF, HALF, bool(rng.random() < 0.5)), []
    elif kind == "mixed":
        split = round(float(rng.uniform(-0.3, 0.3)), 2)
        walls = [_wall((split, HALF), (split, -HALF + 0.6)),
                 *_serpentine(rng, -HALF, split, vertical=False)[:3]]
        obstacles = _obstacles(rng, int(rng.integers(0, 2)), split + 0.4, 1.1)
    else:
        raise ValueError(f"unknown layout kind {kind!r} (kinds: {', '.join(KINDS)})")
    scene: dict = {
        "name": name,
        "description": f"A generated {kind} coverage layout (held out from training).",
        "arena": {"size": [2 * HALF, 2 * HALF], "wall_height": 0.15, "wall_thickness": 0.05,
                  "walls": walls},
        "robots": [{"model": "type1", "pose": [START[0], START[1], 0]}],
        "control_dt": 0.1,
        "physics_dt": 0.025,
    }
    if obstacles:
        scene["obstacles"] = obstacles
    return scene


def write_layouts(folder: str | Path, count: int, seed: int) -> list[Path]:
    """``count`` layouts, the kinds in turn, written as ``folder/held_out_NN.yaml``.

    The same ``(count, seed)`` writes the same files. A draw the scene checks reject (an
    obstacle on the start) is drawn again from the same stream.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 2]))
    paths = []
    for k in range(count):
        kind = KINDS[k % len(KINDS)]
        path = folder / f"held_out_{k:02d}.yaml"
        for _ in range(100):
            text = yaml.safe_dump(layout(kind, rng, f"held_out_{k:02d}_{kind}"),
                                  sort_keys=False)
            write_text(path, text)
            try:
                load_scene(path)
            except SpecError:
                continue
            break
        else:  # pragma: no cover - a start free of obstacles is drawn well before 100 tries
            raise RuntimeError(f"no valid {kind} layout in 100 draws")
        paths.append(path)
    return paths
