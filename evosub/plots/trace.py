"""Pictures of a controller's inside: what ``evosub replay --trace`` draws.

One figure per traced module, time on a shared x axis, blocks stacked top to bottom in the
order the generator's ``trace()`` names its quantities:

* neuron activities as one panel per neuron, filled to the line (the CTRNN paper fig. 12: H0…H3,
  M0, M1), on 0..1 when the values stay there;
* synaptic strengths (a quantity named ``weights``) as heatmaps synapse × time, one per
  postsynaptic neuron (``into H0``, ``into M0`` …, each row a presynaptic unit), so that 27
  synapses stay readable (the evolution-and-learning chapter fig. 1.9's "all strengths changing"),
  above the lines of
  the few synapses that change most, which a heatmap cannot show precisely — or, when no
  strength changes at all, a note saying so instead of flat lines;
* the floor sensor ``F`` as the bottom panel when the robot has one and it reads anything
  during the episode, so changes in the network can be read against where the robot was
  (the CTRNN paper fig. 12); a floor that never changes is left out, not drawn as an empty panel.

A CTRNN's pre-sigmoid states γ are in ``trace.csv`` but not drawn: the activations carry the
same information on a bounded scale, which is what the seed plots.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from evosub.behaviours import Generator
from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.behaviours.gen_plastic import PlasticGenerator
from evosub.behaviours.generators import PerceptronGenerator
from evosub.plots.figure import plt, save_figure

MAX_PANELS = 12
"""A quantity with more components than this is drawn as a heatmap, not one panel each."""

CHANGING_LINES = 6
"""Synapses drawn as lines below the heatmap: the ones whose strength changes most."""


def neuron_labels(generator: Generator, quantity: str, n: int) -> list[str]:
    """Short names of the ``n`` components of ``quantity``: H0…, M0… where the layout is known."""
    hidden = None
    if isinstance(generator, CTRNNGenerator) and quantity in ("activation", "state"):
        hidden = generator.n_hidden
    elif isinstance(generator, PlasticGenerator) and quantity == "outputs":
        hidden = generator.n_hidden
    if hidden is not None and n >= hidden:
        return [f"H{i}" for i in range(hidden)] + [f"M{i}" for i in range(n - hidden)]
    if isinstance(generator, PerceptronGenerator) and quantity == "outputs":
        widths = {**generator.drives, **generator.signals}
        names = [f"{k}.{i}" if w > 1 else k for k, w in widths.items() for i in range(w)]
        if len(names) == n:
            return names
    return [f"{quantity[:1]}{i}" for i in range(n)]


def synapse_labels(generator: Generator, n: int) -> list[str]:
    """``pre→post`` per synapse for a plastic network (I inputs, H hidden, M motors), else s<k>.

    The order is the generator's synapse order, so ``s<k>`` matches its gene names.
    """
    if not isinstance(generator, PlasticGenerator) or generator.n_syn != n:
        return [f"s{k:02d}" for k in range(n)]
    g = generator
    pre = [f"I{i}" for i in range(g.n_in)] + [f"H{i}" for i in range(g.n_hidden)]
    pre += ["M0'", "M1'"] if g.recurrent_outputs else []  # previous motor outputs
    post = [f"H{i}" for i in range(g.n_hidden)] + ["M0", "M1"]
    rows, cols = np.nonzero(g.present)
    return [f"{pre[c]}→{post[r]}" for r, c in zip(rows, cols, strict=True)]


def _panel_limits(values: np.ndarray) -> tuple[float, float]:
    lo, hi = float(np.min(values)), float(np.max(values))
    if lo >= 0.0 and hi <= 1.0:
        return 0.0, 1.02
    pad = 0.05 * (hi - lo) or 0.5
    return lo - pad, hi + pad


def trace_png(
    path: str | Path,
    generator: Generator,
    quantities: Mapping[str, np.ndarray],
    dt: float,
    floor: np.ndarray | None = None,
    title: str = "",
) -> Path:
    """Draw one module's traced quantities ``name → (steps, n)`` over time (module docstring).

    Raises:
        ValueError: when there is nothing to draw (no quantities, or no steps), rather than
            writing an empty figure.
    """
    shown = {q: np.asarray(v, dtype=float) for q, v in quantities.items()
             if not (q == "state" and "activation" in quantities)}
    if not shown or any(v.ndim != 2 or v.shape[0] == 0 for v in shown.values()):
        raise ValueError("nothing to plot: no traced quantity with at least one step")
    blocks: list[tuple[str, str, float]] = []  # (quantity, kind, height)
    notes = []
    for q, v in shown.items():
        if q == "weights":
            groups = synapse_groups(synapse_labels(generator, v.shape[1]))
            blocks += [(q, f"heatmap:{post}", 0.3 + 0.16 * len(rows))
                       for post, rows in groups.items()]
            if np.ptp(v, axis=0).max() > 1e-9:
                blocks.append((q, "lines", 1.6))
            else:
                notes.append("no synaptic strength changed during this episode")
        elif v.shape[1] > MAX_PANELS:
            blocks.append((q, "heatmap", max(1.6, 0.09 * v.shape[1])))
        else:
            blocks += [(q, f"panel{i}", 0.75) for i in range(v.shape[1])]
    if floor is not None and np.ptp(floor) > 0:
        blocks.append(("floor", "panel0", 0.6))
    heights = [h for _, _, h in blocks]
    fig, axes = plt.subplots(
        len(blocks), 1, figsize=(9, 1.0 + sum(heights)), sharex=True, squeeze=False,
        gridspec_kw={"height_ratios": heights},
    )
    steps = next(iter(shown.values())).shape[0]
    t = np.arange(steps) * dt  # as episode.csv and activity.png: row k at k·dt
    cmap = plt.get_cmap("tab10")
    colour = 0
    first_map = True
    for ax, (q, kind, _) in zip(axes[:, 0], blocks, strict=True):
        if q == "floor":
            assert floor is not None
            _panel(ax, t, floor, "F\n(floor)", "#555555", _panel_limits(floor))
        elif kind.startswith("heatmap:"):
            post = kind.split(":", 1)[1]
            labels = synapse_labels(generator, shown[q].shape[1])
            rows = synapse_groups(labels)[post]
            _heatmap(fig, ax, t, shown[q], q, generator, rows=rows,
                     names=[labels[k].split("→")[0] for k in rows],
                     ylabel=f"synapses\ninto {post},\nfrom", colourbar=first_map)
            first_map = False
        elif kind == "heatmap":
            _heatmap(fig, ax, t, shown[q], q, generator)
        elif kind == "lines":
            _lines(ax, t, shown[q], synapse_labels(generator, shown[q].shape[1]))
        else:
            i = int(kind[5:])
            label = neuron_labels(generator, q, shown[q].shape[1])[i]
            _panel(ax, t, shown[q][:, i], f"{label}\n({q})", cmap(colour % 10),
                   _panel_limits(shown[q]))
            colour += 1
    axes[-1, 0].set_xlabel("time (s)")
    heading = title or "internal state over time"
    axes[0, 0].set_title("\n".join([heading, *notes]), fontsize=10)
    return save_figure(fig, path)


def _panel(ax: plt.Axes, t: np.ndarray, y: np.ndarray, label: str, colour: object,
           limits: tuple[float, float]) -> None:
    ax.fill_between(t, y, limits[0], color=colour, alpha=0.3, lw=0)
    ax.plot(t, y, color=colour, lw=1.0)
    ax.set_ylim(*limits)
    ax.set_ylabel(label, rotation=0, ha="right", va="center", fontsize=8)
    ax.tick_params(labelsize=7)


def _heatmap(fig: plt.Figure, ax: plt.Axes, t: np.ndarray, values: np.ndarray, quantity: str,
             generator: Generator, rows: Sequence[int] | None = None,
             names: Sequence[str] | None = None, ylabel: str | None = None,
             colourbar: bool = True) -> None:
    """``values`` (steps, n) as rows × time; ``rows`` picks some of them (one postsynaptic
    neuron's synapses), on the colour scale of all of them."""
    bounded = float(values.min()) >= 0.0 and float(values.max()) <= 1.0
    lo, hi = (0.0, 1.0) if bounded else (float(values.min()), float(values.max()))
    picked = values if rows is None else values[:, list(rows)]
    n = picked.shape[1]
    half = (t[1] - t[0]) / 2 if len(t) > 1 else 0.5
    image = ax.imshow(
        picked.T, aspect="auto", origin="upper", interpolation="nearest", cmap="viridis",
        extent=(t[0] - half, t[-1] + half, n - 0.5, -0.5),  # the first synapse on top
        vmin=lo, vmax=hi,
    )
    if names is None:
        names = (synapse_labels(generator, n) if quantity == "weights"
                 else neuron_labels(generator, quantity, n))
    every = max(1, int(np.ceil(n / 30)))
    ax.set_yticks(range(0, n, every), list(names)[::every], fontsize=7)
    ax.set_ylabel(ylabel or ("synapse" if quantity == "weights" else quantity), fontsize=8,
                  rotation=0, ha="right", va="center")
    if colourbar:
        # in an inset, so this axis keeps the width of the panels it shares x with
        fig.colorbar(image, cax=ax.inset_axes((1.01, 0.0, 0.015, 1.0)),
                     label="strength" if quantity == "weights" else quantity)


def synapse_groups(labels: Sequence[str]) -> dict[str, list[int]]:
    """Synapse indices by postsynaptic unit, from ``pre→post`` labels (``s<k>`` labels, whose
    layout is unknown, form one group ``all``)."""
    groups: dict[str, list[int]] = {}
    for k, label in enumerate(labels):
        post = label.split("→")[1] if "→" in label else "all"
        groups.setdefault(post, []).append(k)
    return groups


def _lines(ax: plt.Axes, t: np.ndarray, values: np.ndarray, labels: Sequence[str]) -> None:
    change = values.max(axis=0) - values.min(axis=0)
    for k in np.argsort(-change, kind="stable")[:CHANGING_LINES]:
        ax.plot(t, values[:, k], lw=1.0, label=labels[k])
    ax.set_ylim(*_panel_limits(values))
    ax.set_ylabel(f"strength of\nthe {min(CHANGING_LINES, values.shape[1])} most\nchanging",
                  rotation=0, ha="right", va="center", fontsize=7)
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=6, frameon=False)
    ax.tick_params(labelsize=7)
