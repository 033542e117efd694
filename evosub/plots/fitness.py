"""Fitness curves from ``metrics.csv`` files: one run, or the median of several.

Each stage gets its own panel with its own y axis, because a later stage's fitness (the
evolution-and-learning chapter's
collect stage adds object bonuses) is not on the scale of the earlier one's. Generations are
counted from 1 within each stage, as the terminal prints them (``[collect] generation 3/10``).
With several runs the curves are the median over runs, with the interquartile range shaded
(replications of one experiment, different seeds).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.ticker import MaxNLocator

from evosub.plots.figure import plt, save_figure


def _stages(rows: Sequence[Mapping[str, Any]]) -> list[tuple[str, list[Mapping[str, Any]]]]:
    out: list[tuple[str, list[Mapping[str, Any]]]] = []
    for row in rows:
        if not out or out[-1][0] != row["stage"]:
            out.append((str(row["stage"]), []))
        out[-1][1].append(row)
    return out


def fitness_png(
    path: str | Path,
    runs: Sequence[Sequence[Mapping[str, Any]]],
    title: str = "",
    thresholds: Mapping[str, float] | None = None,
) -> Path:
    """Best and mean fitness per generation, per stage; median and IQR over several runs.

    Args:
        path: PNG to write.
        runs: The metrics rows of each run (the same experiment).
        title: Figure title.
        thresholds: Optional horizontal reference lines, label → fitness.
    """
    staged = [_stages(rows) for rows in runs]
    names = [name for name, _ in staged[0]] if staged else []
    panels = max(len(names), 1)
    fig, axes = plt.subplots(1, panels, figsize=(3.5 + 4.0 * panels, 4.2), squeeze=False)
    colours = {"best": "#1f77b4", "mean": "#ff7f0e", "validation": "#2ca02c"}
    keys = ["best", "mean"]
    if any("validation" in row for rows in runs for row in rows):
        keys.append("validation")  # the generation's best on the fixed validation episodes
    for s, name in enumerate(names):
        ax = axes[0, s]
        per_run = [dict(st)[name] for st in staged if name in dict(st)]
        length = max(len(rows) for rows in per_run)
        x = 1 + np.arange(length)
        for key in keys:
            values = np.full((len(per_run), length), np.nan)
            for r, rows in enumerate(per_run):
                values[r, : len(rows)] = [row.get(key, np.nan) for row in rows]
            seen = np.isfinite(values).any(axis=0)  # validation may skip generations (every)
            values, xs = values[:, seen], x[seen]
            if len(per_run) == 1:
                ax.plot(xs, values[0], color=colours[key], lw=1.6, label=key, marker=".")
            else:
                with np.errstate(all="ignore"):
                    med = np.nanmedian(values, axis=0)
                    lo, hi = np.nanpercentile(values, [25, 75], axis=0)
                ax.plot(xs, med, color=colours[key], lw=1.6,
                        label=f"{key}: median, IQR shaded")
                ax.fill_between(xs, lo, hi, color=colours[key], alpha=0.2, lw=0)
        for label, value in (thresholds or {}).items():
            ax.axhline(value, color="#2ca02c", ls="--", lw=0.9)
            ax.annotate(label, (1.0, value), xycoords=("axes fraction", "data"),
                        xytext=(-2, 2), textcoords="offset points", fontsize=7,
                        color="#2ca02c", ha="right")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlim(0.5, length + 0.5)
        ax.set_xlabel(f"generation of stage {name}" if len(names) > 1 else "generation")
        ax.set_title(f"stage {name}" + (f" ({len(per_run)} runs)" if len(per_run) > 1 else ""),
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    for ax in axes[0]:
        ax.set_ylabel("fitness")
    fig.suptitle(title or "fitness per generation", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
