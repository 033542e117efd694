"""Co-evolution's figures: population fitness per role, and the master tournament (CIAO plot).

- :func:`population_png` draws each role's population mean (thick for the first role, as the
  evolution-and-learning chapter's fig. 1.13 draws the predator) and its best per generation.
  In co-evolution a falling curve need not mean a worse population — the other may have
  improved — which is why the master tournament exists.
- :func:`ciao_png` draws the master tournament (Cliff and Miller's "current individual vs.
  ancestral opponents"): cell (i, j) is the first role's fitness when generation i's champion
  meets generation j of the other role's. An arms race that progresses shows a gradient across
  the diagonal (a champion beats its opponents' ancestors); cycling shows as stripes and
  checks.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evosub.plots.figure import plt, save_figure


def population_png(path: str | Path, metrics: Mapping[str, Sequence[Mapping[str, Any]]],
                   title: str = "") -> Path:
    """Each role's population mean (solid) and best (dotted) fitness per generation."""
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for k, (name, rows) in enumerate(metrics.items()):
        gens = [int(r["generation"]) for r in rows]
        mean = [float(r["mean"]) for r in rows]
        best = [float(r["best"]) for r in rows]
        (line,) = ax.plot(gens, mean, lw=2.4 if k == 0 else 1.0, label=f"{name}: mean")
        ax.plot(gens, best, ls=":", lw=1.0, color=line.get_color(), label=f"{name}: best")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def _extent(generations: np.ndarray) -> tuple[float, float]:
    """Cell edges around evenly spaced generations (every k-th champion)."""
    step = float(generations[1] - generations[0]) if len(generations) > 1 else 1.0
    return float(generations[0]) - step / 2, float(generations[-1]) + step / 2


def ciao_png(path: str | Path, matrix: np.ndarray, names: Sequence[str], title: str = "",
             generations: tuple[np.ndarray, np.ndarray] | None = None) -> Path:
    """The master tournament: ``matrix[i, j]`` is ``names[0]``'s fitness when its champion of
    generation ``generations[0][i]`` meets ``names[1]``'s of ``generations[1][j]`` (default:
    generations 0, 1, 2 …), from 0 to 1."""
    rows, cols = (np.arange(n) for n in matrix.shape) if generations is None else generations
    fig, ax = plt.subplots(figsize=(5.6, 4.8))
    image = ax.imshow(matrix, origin="lower", cmap="viridis", vmin=0.0, vmax=1.0,
                      aspect="auto", interpolation="nearest",
                      extent=(*_extent(np.asarray(cols)), *_extent(np.asarray(rows))))
    ax.set_xlabel(f"{names[1]} champion of generation")
    ax.set_ylabel(f"{names[0]} champion of generation")
    top = float(min(rows[-1], cols[-1]))
    ax.plot([0, top], [0, top], color="white", lw=0.6, alpha=0.6)
    fig.colorbar(image, ax=ax, label=f"{names[0]} fitness")
    ax.set_title(title, fontsize=9)
    return save_figure(fig, path)
