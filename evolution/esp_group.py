"""Several ESP populations evolving side by side in one shared evaluation (the ESP robots paper).

The ESP robots paper trains eight robots at once in one world, each controlled by its own
independent ESP
population: while robot 0 tests its network ``j``, robots 1…7 test their networks ``j`` in the
same arena. :class:`ESPGroup` keeps that bookkeeping: ``ask()`` stacks every population's
networks (row ``r · N + j`` is robot ``r``'s network ``j``; :meth:`ESPGroup.episodes` gives, per
shared episode ``j``, the rows that run together), ``tell(fitness)`` splits the values back.

Outsiders: by default each population makes its own (perturbed copies of its best), so the robots
evolve independently (the ESP robots paper's obstacle-avoidance phase). With ``partners[r] = q``
robot ``r``'s
two outsiders are the two best members of each of robot ``q``'s sub-populations (the ESP robots
paper's later
phases: team mates share their best members). ``partners`` may be changed between generations.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .esp import ESP
from .stats import GenerationStats

STATE_KIND = "evosub.ESPGroup"
STATE_SCHEMA_VERSION = 1


class ESPGroup:
    """Independent ESP populations sharing evaluations.

    Args:
        members: The populations; all must ask the same number of networks.
        partners: Per member, the index of the population its outsiders come from, or None.
    """

    def __init__(self, members: Sequence[ESP], partners: Sequence[int | None] | None = None):
        self.members = list(members)
        if not self.members:
            raise ValueError("an ESPGroup needs at least one ESP")
        sizes = {m.n_networks for m in self.members}
        if len(sizes) != 1:
            raise ValueError(f"ESP members ask different numbers of networks: {sorted(sizes)}")
        self.partners: list[int | None] = (
            [None] * len(self.members) if partners is None else list(partners)
        )
        self._check_partners()

    def _check_partners(self) -> None:
        if len(self.partners) != len(self.members):
            raise ValueError("partners needs one entry per member")
        for r, q in enumerate(self.partners):
            if q is None:
                continue
            if not 0 <= q < len(self.members) or q == r:
                raise ValueError(f"member {r}: bad partner {q}")
            a, b = self.members[r], self.members[q]
            if a.segment_sizes != b.segment_sizes or a.outsiders > b.population_size:
                raise ValueError(f"member {r} and partner {q} have different chromosomes")

    @property
    def n_networks(self) -> int:
        """Networks per member per generation."""
        return self.members[0].n_networks

    def episodes(self) -> np.ndarray:
        """``(N, R)`` row indices into ``ask()``: episode ``j`` runs rows ``episodes()[j]``."""
        n, r = self.n_networks, len(self.members)
        return np.arange(r)[None, :] * n + np.arange(n)[:, None]

    def ask(self) -> np.ndarray:
        """Every member's networks stacked: ``(R · N, n_params)``.

        Raises:
            ValueError: when the members' networks have different lengths.
        """
        parts = [m.ask() for m in self.members]
        if len({p.shape[1] for p in parts}) != 1:
            raise ValueError("ESP members have different network lengths; ask them one by one")
        return np.concatenate(parts, axis=0)

    def tell(
        self, fitness: np.ndarray | Sequence[float], info: Any = None
    ) -> list[GenerationStats]:
        """Split ``(R · N,)`` fitness by member, credit all, exchange outsiders, breed all."""
        del info
        f = np.asarray(fitness, dtype=np.float64)
        n = self.n_networks
        if f.shape != (n * len(self.members),):
            raise ValueError(f"fitness must have shape ({n * len(self.members)},), got {f.shape}")
        self._check_partners()
        stats = [m._credit(f[r * n : (r + 1) * n]) for r, m in enumerate(self.members)]
        given = [
            None if q is None else self.members[q].best_members(self.members[r].outsiders)
            for r, q in enumerate(self.partners)
        ]
        for m, g in zip(self.members, given, strict=True):
            m._breed(g)
            m._advance()
        return stats

    def state_dict(self) -> dict[str, Any]:
        """Members' states with all arrays flattened under ``"arrays"`` as ``"<r>/<key>"``."""
        members, arrays = [], {}
        for r, m in enumerate(self.members):
            st = m.state_dict()
            for k, v in st.pop("arrays").items():
                arrays[f"{r}/{k}"] = v
            members.append(st)
        return {
            "schema_version": STATE_SCHEMA_VERSION,
            "kind": STATE_KIND,
            "partners": list(self.partners),
            "members": members,
            "arrays": arrays,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore a :meth:`state_dict` into a group of identically configured members."""
        if state.get("kind") != STATE_KIND or state.get("schema_version") != STATE_SCHEMA_VERSION:
            raise ValueError("not an ESPGroup state of a known version")
        if len(state["members"]) != len(self.members):
            raise ValueError("ESPGroup state has a different number of members")
        for r, (m, st) in enumerate(zip(self.members, state["members"], strict=True)):
            prefix = f"{r}/"
            arrays = {k[len(prefix):]: v for k, v in state["arrays"].items()
                      if k.startswith(prefix)}
            m.load_state_dict({**st, "arrays": arrays})
        self.partners = list(state["partners"])
        self._check_partners()

    @classmethod
    def from_state_dict(cls, state: Mapping[str, Any]) -> ESPGroup:
        """Build a group from a :meth:`state_dict` alone."""
        members = []
        for r, st in enumerate(state["members"]):
            prefix = f"{r}/"
            arrays = {k[len(prefix):]: v for k, v in state["arrays"].items()
                      if k.startswith(prefix)}
            members.append(ESP.from_state_dict({**st, "arrays": arrays}))
        return cls(members, state["partners"])
