"""The arbitration rule: who drives which actuator this step (docs/architecture.md, "Concepts", the
evolution-and-learning chapter §1.5).

Semantics, for one batch entry (everything below is vectorised over the batch axis):

1. A module is *active* when its activation is strictly above the threshold (0.5); a
   non-finite activation counts as inactive.
2. Inhibition edges are the links ``a → b`` between two active modules (self-links are
   ignored: a module does not inhibit itself).
3. Cycles are resolved by activation: inside a strongly connected component of the active
   inhibition graph (a set of modules inhibiting each other, directly or round a cycle) an
   edge ``a → b`` only takes effect if ``a`` *outranks* ``b``: higher activation, or equal
   activation and lower declaration index. Edges between different components always take
   effect. This breaks every cycle, so the outcome never depends on evaluation order.
4. A module is *suppressed* when an effective edge points at it. Suppressed modules still
   inhibit others (an active module inhibits everything it links to).
5. For each resource the winner is the unsuppressed active module driving it with the
   highest activation, ties to the lower index; ``-1`` when there is none (the resource
   then takes its default).
6. A *locked* module (an exclusive latch holds it: recharge on the charger until full) is
   never suppressed and wins every resource it drives, before any unlocked module.

Consequences worth knowing: with mutual inhibition between two candidates, the stronger
wins; a module inhibited from outside its cycle is suppressed whatever its activation; a
resource can be left to its default when its only candidates are all suppressed by modules
that drive other resources (that is what inhibition means).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evosub.behaviours.activation import ACTIVE_THRESHOLD


@dataclass(frozen=True, slots=True)
class Arbitration:
    """Everything the rule computed for a batch, for logs, plots and tests.

    Attributes:
        winners: ``(P, R)`` int, module index per resource, ``-1`` for nobody.
        active: ``(P, M)`` bool.
        suppressed: ``(P, M)`` bool (only meaningful for active modules).
        effective: ``(P, M, M)`` bool, the inhibition edges that took effect.
    """

    winners: np.ndarray
    active: np.ndarray
    suppressed: np.ndarray
    effective: np.ndarray


def transitive_closure(adj: np.ndarray) -> np.ndarray:
    """Reachability by one or more edges, ``(P, M, M)`` bool (Warshall's algorithm).

    One vectorised update per intermediate module ``k`` — M whole-batch operations, none over
    batch entries; for the few modules of an architecture this is several times faster than
    repeated boolean squaring, which builds ``(P, M, M, M)`` intermediates.
    """
    reach = np.array(adj, dtype=bool, copy=True)
    for k in range(reach.shape[-1]):
        reach |= reach[:, :, k, None] & reach[:, None, k, :]
    return reach


def outranks(activations: np.ndarray) -> np.ndarray:
    """``(P, M, M)`` bool: ``[p, a, b]`` = a beats b (higher activation, then lower index)."""
    a = activations[:, :, None]
    b = activations[:, None, :]
    m = activations.shape[1]
    idx = np.arange(m)
    lower = (idx[:, None] < idx[None, :])[None, :, :]
    return (a > b) | ((a == b) & lower)


def _as_links(links: np.ndarray | None, p: int, m: int) -> np.ndarray:
    if links is None:
        return np.zeros((p, m, m), dtype=bool)
    arr = np.asarray(links).astype(bool)
    if arr.shape == (m, m):
        arr = np.broadcast_to(arr, (p, m, m))
    if arr.shape != (p, m, m):
        raise ValueError(
            f"links must have shape (P, M, M) = {(p, m, m)} or (M, M), got {arr.shape}"
        )
    return arr


def arbitrate_details(
    activations: np.ndarray,
    links: np.ndarray | None,
    drives: np.ndarray,
    threshold: float = ACTIVE_THRESHOLD,
    locked: np.ndarray | None = None,
) -> Arbitration:
    """Apply the rule of the module docstring; see :func:`arbitrate`."""
    act = np.asarray(activations, dtype=float)
    if act.ndim != 2:
        raise ValueError(f"activations must be (P, M), got shape {act.shape}")
    p, m = act.shape
    drv = np.asarray(drives, dtype=bool)
    if drv.ndim != 2 or drv.shape[0] != m:
        raise ValueError(f"drives must be (M, R) with M = {m}, got shape {drv.shape}")
    lk = _as_links(links, p, m)
    finite = np.isfinite(act)
    active = finite & (np.where(finite, act, 0.0) > threshold)
    lock = None if locked is None else np.asarray(locked, dtype=bool) & active
    edges = active_edges(lk & ~np.eye(m, dtype=bool)[None], active, lock)
    reach = transitive_closure(edges)
    return decide(act, active, edges, reach & np.swapaxes(reach, 1, 2), drv, lock)


def active_edges(links: np.ndarray, active: np.ndarray, lock: np.ndarray | None) -> np.ndarray:
    """Rules 2 and 6: the links between two active modules, none into a locked one.

    ``links`` is ``(P, M, M)`` or ``(M, M)`` bool without self-links.
    """
    edges = links & active[:, :, None] & active[:, None, :]
    return edges if lock is None else edges & ~lock[:, None, :]


def decide(
    act: np.ndarray, active: np.ndarray, edges: np.ndarray, same: np.ndarray,
    drives: np.ndarray, lock: np.ndarray | None,
) -> Arbitration:
    """Rules 3-6 once the active edges and their strongly connected components are known.

    ``same[p, a, b]``: a and b lie in one strongly connected component of ``edges[p]`` (a
    cycle joins them). Shared by :func:`arbitrate_details`, which finds ``same`` by
    transitive closure, and :class:`~evosub.arbitration.arbiter.Arbiter`, which looks it up.
    """
    score = np.where(active, act, -np.inf)
    if lock is not None:
        score = np.where(lock, 2.0, score)  # above every activation level (at most 1)
    effective = edges & (~same | outranks(score)) if same.any() else edges
    suppressed = _any_over_modules(effective)
    eligible = (active & ~suppressed)[:, :, None] & drives[None, :, :]
    masked = np.where(eligible, score[:, :, None], -np.inf)
    best = masked.argmax(axis=1)
    winners = np.where(_any_over_modules(eligible), best, -1).astype(np.int64)
    return Arbitration(winners, active, suppressed, effective)


def _any_over_modules(x: np.ndarray) -> np.ndarray:
    """``x.any(axis=1)`` for ``(P, M, K)`` bool: for the few modules of an architecture,
    M − 1 whole-batch ORs are several times faster than numpy's reduction over a short
    middle axis."""
    if x.shape[1] > 16 or x.shape[1] == 0:
        return np.asarray(x.any(axis=1))
    out = x[:, 0].copy()
    for i in range(1, x.shape[1]):
        out |= x[:, i]
    return out


def arbitrate(
    activations: np.ndarray,
    links: np.ndarray | None,
    drives: np.ndarray,
    threshold: float = ACTIVE_THRESHOLD,
    locked: np.ndarray | None = None,
) -> np.ndarray:
    """Winners per resource for a batch.

    Args:
        activations: ``(P, M)`` activation levels in [0, 1].
        links: ``(P, M, M)`` (or shared ``(M, M)``) bool, ``links[p, a, b]``: a inhibits b;
            ``None`` for no links.
        drives: ``(M, R)`` bool, module m drives resource r.
        threshold: Activity threshold (active when strictly above).
        locked: ``(P, M)`` bool, modules an exclusive latch holds (rule 6); ``None``: none.

    Returns:
        ``(P, R)`` int64 module index per resource, ``-1`` for nobody.
    """
    return arbitrate_details(activations, links, drives, threshold, locked).winners
