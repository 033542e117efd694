"""``evosub graph``: the inhibition graph as a picture (networkx + matplotlib).

Modules are nodes in columns by the actuators they drive, in declaration
order; a solid arrow a → b is a link (a, when active, inhibits b), a dashed
grey one an evolvable link that is currently absent.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import networkx as nx
import numpy as np

from evosub.plots.figure import plt, save_figure


def graph_png(
    path: str | Path,
    names: Sequence[str],
    drives: Sequence[Sequence[str]],
    present: np.ndarray,
    evolvable: np.ndarray | None = None,
    title: str = "",
) -> Path:
    """Draw the graph; ``present[a, b]`` / ``evolvable[a, b]`` for the link a → b."""
    groups: dict[str, list[int]] = {}
    for i, resources in enumerate(drives):
        groups.setdefault(" + ".join(resources) or "no actuator", []).append(i)
    pos = {}
    for col, members in enumerate(groups.values()):
        # each group on a circle of its own, so that links within it stay apart
        k = len(members)
        radius = 0.0 if k == 1 else 0.55 + 0.18 * k
        for j, i in enumerate(members):
            angle = np.pi / 2 - 2 * np.pi * j / k
            pos[names[i]] = (col * 3.2 + radius * np.cos(angle), radius * np.sin(angle))
    graph = nx.DiGraph()
    graph.add_nodes_from(names)
    m = len(names)
    solid = [(names[a], names[b]) for a in range(m) for b in range(m) if present[a, b]]
    dashed = []
    if evolvable is not None:
        dashed = [
            (names[a], names[b]) for a in range(m) for b in range(m)
            if evolvable[a, b] and not present[a, b]
        ]
    graph.add_edges_from(solid + dashed)
    size = max(map(len, groups.values()))
    fig, ax = plt.subplots(figsize=(1.5 + 3.3 * len(groups), 2.5 + 0.6 * size))
    cmap = plt.get_cmap("tab10")
    nx.draw_networkx_nodes(graph, pos, ax=ax, node_size=1700,
                           node_color=[cmap(i % 10) for i in range(m)], alpha=0.85)
    nx.draw_networkx_labels(graph, pos, ax=ax, font_size=8)
    nx.draw_networkx_edges(graph, pos, edgelist=solid, ax=ax, node_size=1700, arrowsize=16,
                           width=1.6, connectionstyle="arc3,rad=0.12")
    if dashed:
        nx.draw_networkx_edges(graph, pos, edgelist=dashed, ax=ax, node_size=1700, arrowsize=10,
                               width=0.8, style="dashed", edge_color="#aaaaaa",
                               connectionstyle="arc3,rad=0.12")
    top = max(y for _, y in pos.values()) + 0.6
    for col, label in enumerate(groups):
        ax.annotate(f"drives {label}", (col * 3.2, top), ha="center", fontsize=9, color="#444444")
    ax.set_title(title or "inhibition graph (a → b: a, when active, inhibits b)", fontsize=10)
    ax.axis("off")
    ax.margins(0.2)
    return save_figure(fig, path)
