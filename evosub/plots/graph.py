"""``evosub graph``: the inhibition graph as a picture (networkx + matplotlib).

Modules sit on one circle in declaration order, coloured by the actuators they drive, their
names inside the nodes. Links are curved, so that a → b and b → a are two separate arcs, and
with seven modules (42 possible links) every arrow can still be followed. A solid black arrow
a → b is a link (a, when active, inhibits b); a dashed grey one an evolvable link absent in
this genome. The legend saying so — and which colour drives what — is always drawn, below the
graph, whatever the title.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from pathlib import Path

import networkx as nx
import numpy as np
from matplotlib.artist import Artist
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from evosub.plots.figure import plt, save_figure

LINK = "a → b: a, when active, inhibits b"
ABSENT = "evolvable link, absent in this genome"


def _label(name: str) -> str:
    """A module name broken at underscores so that it fits inside its node."""
    return name.replace("_", "_\n") if len(name) > 8 else name


def graph_png(
    path: str | Path,
    names: Sequence[str],
    drives: Sequence[Sequence[str]],
    present: np.ndarray,
    evolvable: np.ndarray | None = None,
    title: str = "",
) -> Path:
    """Draw the graph; ``present[a, b]`` / ``evolvable[a, b]`` for the link a → b."""
    m = len(names)
    groups: dict[str, list[int]] = {}
    for i, resources in enumerate(drives):
        groups.setdefault(" + ".join(resources) or "no actuator (signals only)", []).append(i)
    colour_of = {}
    cmap = plt.get_cmap("tab10")
    for g, members in enumerate(groups.values()):
        for i in members:
            colour_of[i] = cmap(g % 10)
    angles = np.pi / 2 - 2 * np.pi * np.arange(m) / max(m, 1)
    radius = 1.0 if m > 1 else 0.0
    pos = {names[i]: (radius * np.cos(angles[i]), radius * np.sin(angles[i])) for i in range(m)}
    graph = nx.DiGraph()
    graph.add_nodes_from(names)
    solid = [(names[a], names[b]) for a in range(m) for b in range(m) if present[a, b]]
    dashed = []
    if evolvable is not None:
        dashed = [(names[a], names[b]) for a in range(m) for b in range(m)
                  if evolvable[a, b] and not present[a, b]]
    graph.add_edges_from(solid + dashed)
    side = 4.2 + 0.35 * m
    fig, ax = plt.subplots(figsize=(side, side + 0.9))
    node_size = 2600 if m <= 4 else 2200
    nx.draw_networkx_nodes(graph, pos, ax=ax, node_size=node_size,
                           node_color=[colour_of[i] for i in range(m)], alpha=0.9,
                           edgecolors="#333333", linewidths=0.8)
    nx.draw_networkx_labels(graph, pos, labels={n: _label(n) for n in names}, ax=ax,
                            font_size=8, font_color="white", font_weight="bold")
    common = {"ax": ax, "node_size": node_size, "connectionstyle": "arc3,rad=0.18",
              "min_source_margin": 6, "min_target_margin": 8}
    if dashed:
        nx.draw_networkx_edges(graph, pos, edgelist=dashed, arrowsize=10, width=0.8,
                               style="dashed", edge_color="#aaaaaa", **common)
    nx.draw_networkx_edges(graph, pos, edgelist=solid, arrowsize=15, width=1.5,
                           edge_color="#111111", **common)
    handles: list[Artist] = [Line2D([0], [0], color="#111111", lw=1.5, label=LINK)]
    if evolvable is not None:
        handles.append(Line2D([0], [0], color="#aaaaaa", lw=0.8, ls="--", label=ABSENT))
    handles += [Patch(color=colour_of[members[0]], label=f"drives {group}")
                for group, members in groups.items()]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.01), fontsize=8,
              frameon=False, ncol=1)
    ax.set_title(textwrap.fill(title or "inhibition graph", width=int(12 * side)), fontsize=10)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.margins(0.18)
    return save_figure(fig, path)
