"""Genome layouts: the ordered list of segments that gives a flat gene array its meaning.

A population is ONE float64 array ``(N, layout.size)`` — bits stored as 0.0/1.0, reals as floats —
so every variation operator is a handful of vectorised numpy calls, and the layout carries the
per-gene facts operators need (mask, bit mask, bounds).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np

from .segments import GenomeError, Segment


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class GenomeLayout:
    """An ordered tuple of uniquely named segments.

    Attributes:
        segments: The segments, in gene order.
    """

    segments: tuple[Segment, ...]

    def __post_init__(self) -> None:
        segments = tuple(self.segments)
        for seg in segments:
            if not isinstance(seg, Segment):
                raise GenomeError(f"a layout holds Segment objects, got {type(seg).__name__}")
        seen: set[str] = set()
        for seg in segments:
            if seg.name in seen:
                raise GenomeError(f"duplicate segment name {seg.name!r} in layout")
            seen.add(seg.name)
        object.__setattr__(self, "segments", segments)

    # ------------------------------------------------------------------------ structure

    def __iter__(self) -> Iterator[Segment]:
        return iter(self.segments)

    def __len__(self) -> int:
        """Number of segments (use :attr:`size` for the number of genes)."""
        return len(self.segments)

    def __contains__(self, name: object) -> bool:
        return any(seg.name == name for seg in self.segments)

    def __getitem__(self, name: str) -> Segment:
        for seg in self.segments:
            if seg.name == name:
                return seg
        raise KeyError(f"no segment named {name!r}; layout has {list(self.names)}")

    @property
    def names(self) -> tuple[str, ...]:
        """Segment names in gene order."""
        return tuple(seg.name for seg in self.segments)

    @cached_property
    def size(self) -> int:
        """Number of raw genes (columns of a population array)."""
        return sum(seg.size for seg in self.segments)

    @cached_property
    def slices(self) -> dict[str, slice]:
        """Each segment's columns in the gene array."""
        out: dict[str, slice] = {}
        start = 0
        for seg in self.segments:
            out[seg.name] = slice(start, start + seg.size)
            start += seg.size
        return out

    def _per_gene(self, value: Any, dtype: type) -> np.ndarray:
        return _readonly(
            np.concatenate(
                [np.full(seg.size, value(seg), dtype=dtype) for seg in self.segments]
                or [np.zeros(0, dtype=dtype)]
            )
        )

    @cached_property
    def mask(self) -> np.ndarray:
        """Bool per gene: True where the gene is mutable, False where its segment is frozen."""
        return self._per_gene(lambda seg: not seg.frozen, bool)

    @cached_property
    def bit_mask(self) -> np.ndarray:
        """Bool per gene: True where the gene is a bit (binary or Gray segment)."""
        return self._per_gene(lambda seg: seg.is_bits, bool)

    @cached_property
    def gene_low(self) -> np.ndarray:
        """Lower bound per raw gene: 0 for bits, ``low`` for reals (what mutation may draw)."""
        return self._per_gene(lambda seg: 0.0 if seg.is_bits else seg.low, np.float64)

    @cached_property
    def gene_high(self) -> np.ndarray:
        """Upper bound per raw gene: 1 for bits, ``high`` for reals."""
        return self._per_gene(lambda seg: 1.0 if seg.is_bits else seg.high, np.float64)

    def structure(self) -> tuple[tuple[Any, ...], ...]:
        """The layout without its mask: equal structures mean genes are interchangeable."""
        return tuple(seg.structure() for seg in self.segments)

    def differences(self, other: GenomeLayout) -> list[str]:
        """Human-readable structural differences from ``other`` (masks ignored), empty if none.

        Why: "this genome does not fit" is useless without saying which segment and which field,
        and a champion saved at stage 1 (unfrozen) must still fit the stage-2 layout (frozen).
        """
        problems: list[str] = []
        mine, theirs = self.names, other.names
        if mine != theirs:
            missing = [n for n in theirs if n not in mine]
            extra = [n for n in mine if n not in theirs]
            if missing:
                problems.append(f"missing segment(s) {missing}")
            if extra:
                problems.append(f"unexpected segment(s) {extra}")
            if not missing and not extra:
                problems.append(f"segment order {list(mine)} != expected {list(theirs)}")
            return problems
        fields = ("name", "encoding", "n_params", "bits", "low", "high")
        for a, b in zip(self.segments, other.segments, strict=True):
            for field, va, vb in zip(fields, a.structure(), b.structure(), strict=True):
                if va != vb:
                    problems.append(f"segment {a.name!r}: {field} is {va!r}, expected {vb!r}")
        return problems

    # ------------------------------------------------------------------------ (de)coding

    def _as_population(self, genes: np.ndarray | Sequence[float]) -> tuple[np.ndarray, bool]:
        arr = np.asarray(genes, dtype=np.float64)
        single = arr.ndim == 1
        if single:
            arr = arr[None, :]
        if arr.ndim != 2 or arr.shape[1] != self.size:
            raise GenomeError(
                f"genes of shape {np.shape(genes)} do not fit this layout: expected "
                f"(N, {self.size}) or ({self.size},)"
            )
        return arr, single

    def decode(self, genes: np.ndarray | Sequence[float]) -> dict[str, np.ndarray]:
        """Decode genes into parameters per segment.

        Args:
            genes: A population ``(N, size)`` or one genome ``(size,)``.

        Returns:
            ``{segment name: float64 array (N, n_params)}`` (or ``(n_params,)`` for 1-D input).
        """
        pop, single = self._as_population(genes)
        out: dict[str, np.ndarray] = {}
        for seg in self.segments:
            values = seg.decode(pop[:, self.slices[seg.name]])
            out[seg.name] = values[0] if single else values
        return out

    def encode(self, params: Mapping[str, np.ndarray | Sequence[float] | float]) -> np.ndarray:
        """Encode parameters per segment into genes on the representable grid.

        Args:
            params: ``{segment name: (N, n_params) or (n_params,)}`` for every segment.

        Returns:
            Genes ``(N, size)``, or ``(size,)`` when every value was 1-D.
        """
        missing = [n for n in self.names if n not in params]
        unknown = [n for n in params if n not in self]
        if missing or unknown:
            raise GenomeError(
                f"cannot encode: missing segment(s) {missing}, unknown segment(s) {unknown}"
            )
        arrays = {name: np.asarray(params[name], dtype=np.float64) for name in self.names}
        single = all(a.ndim <= 1 for a in arrays.values())
        rows = {a.shape[0] for a in arrays.values() if a.ndim == 2}
        if len(rows) > 1:
            raise GenomeError(f"cannot encode: segments disagree on the number of rows {rows}")
        n = rows.pop() if rows else 1
        out = np.empty((n, self.size), dtype=np.float64)
        for seg in self.segments:
            arr = arrays[seg.name]
            if arr.ndim == 0 and seg.n_params == 1:
                arr = arr.reshape(1)
            if arr.ndim == 1 and arr.shape[0] == seg.n_params:
                arr = np.broadcast_to(arr, (n, seg.n_params))
            if arr.shape != (n, seg.n_params):
                raise GenomeError(
                    f"segment {seg.name!r}: parameters of shape {arr.shape} do not fit "
                    f"({n}, {seg.n_params})"
                )
            out[:, self.slices[seg.name]] = seg.encode(arr)
        return out[0] if single else out

    def validate(self, genes: np.ndarray | Sequence[float], what: str = "genes") -> np.ndarray:
        """Check genes fit the layout (bits are 0/1, reals finite and in bounds).

        Returns:
            The genes as a float64 array of the same dimensionality.

        Raises:
            GenomeError: naming the segment and what is wrong.
        """
        pop, single = self._as_population(genes)
        for seg in self.segments:
            block = pop[:, self.slices[seg.name]]
            if seg.is_bits:
                bad = ~((block == 0.0) | (block == 1.0))
                if bad.any():
                    raise GenomeError(f"{what}: segment {seg.name!r} has bit genes not in {{0, 1}}")
            else:
                if not np.all(np.isfinite(block)):
                    raise GenomeError(f"{what}: segment {seg.name!r} has non-finite real genes")
                if np.any(block < seg.low) or np.any(block > seg.high):
                    raise GenomeError(
                        f"{what}: segment {seg.name!r} has real genes outside "
                        f"[{seg.low}, {seg.high}]"
                    )
        return pop[0] if single else pop

    def random(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """A random population ``(n, size)``: bits uniform in {0, 1}, reals uniform in bounds."""
        if n < 0:
            raise ValueError(f"population size must be >= 0, got {n}")
        u = rng.random((n, self.size))
        bits = self.bit_mask
        out = self.gene_low + u * (self.gene_high - self.gene_low)
        out[:, bits] = (u[:, bits] < 0.5).astype(np.float64)
        return out

    # ------------------------------------------------------------------------ growth

    def grow(self, new_segments: Iterable[Segment]) -> GenomeLayout:
        """Append segments and freeze every existing one (incremental evolution, the
        evolution-and-learning chapter §1.5).

        Why: a later stage adds modules (their activation networks and the links between new and
        old modules) while the competences already evolved must stay exactly as they were.
        """
        new = tuple(new_segments)
        clash = [seg.name for seg in new if seg.name in self]
        if clash:
            raise GenomeError(f"grow: segment name(s) {clash} already in the layout")
        frozen = tuple(replace(seg, frozen=True) for seg in self.segments)
        return GenomeLayout(frozen + new)

    # ------------------------------------------------------------------------ JSON-able

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able description of the layout."""
        return {"segments": [seg.to_dict() for seg in self.segments]}

    @classmethod
    def from_dict(cls, data: Any) -> GenomeLayout:
        """Rebuild a layout from :meth:`to_dict` output, with a clear error when malformed."""
        if not isinstance(data, dict) or not isinstance(data.get("segments"), list):
            raise GenomeError("a layout must be a JSON object with a 'segments' list")
        unknown = data.keys() - {"segments"}
        if unknown:
            raise GenomeError(f"layout: unknown key(s) {sorted(unknown)}")
        return cls(tuple(Segment.from_dict(s) for s in data["segments"]))


def extend_population(
    old_layout: GenomeLayout,
    new_layout: GenomeLayout,
    genes: np.ndarray,
    rng: np.random.Generator,
    n: int | None = None,
) -> np.ndarray:
    """Carry a population (or one champion) into a grown layout.

    Old segments' columns are copied unchanged (matched by name, so their place may move); the
    columns of segments new to ``new_layout`` are drawn at random. This is how a later stage starts
    from the previous stage's final population or champion, new genes random (issue 4).

    Args:
        old_layout: The layout ``genes`` were made for.
        new_layout: Usually ``old_layout.grow(...)``; must contain every old segment unchanged
            in structure (masks may differ).
        genes: ``(M, old_layout.size)`` or one genome ``(old_layout.size,)``.
        rng: Source of the new random genes.
        n: Rows wanted; the old rows are repeated cyclically (e.g. one champion into a whole
            population, each row with its own random new genes). Defaults to ``M``.

    Returns:
        ``(n, new_layout.size)`` float64.
    """
    old = old_layout.validate(genes, what="population to extend")
    if old.ndim == 1:
        old = old[None, :]
    m = old.shape[0]
    if m == 0:
        raise GenomeError("cannot extend an empty population")
    n = m if n is None else int(n)
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    for seg in old_layout:
        if seg.name not in new_layout:
            raise GenomeError(f"extend: old segment {seg.name!r} missing from the new layout")
        if new_layout[seg.name].structure() != seg.structure():
            raise GenomeError(f"extend: segment {seg.name!r} changed structure between layouts")
    rows = old[np.arange(n) % m]
    added = GenomeLayout(tuple(seg for seg in new_layout if seg.name not in old_layout))
    fresh = added.random(rng, n)
    out = np.empty((n, new_layout.size), dtype=np.float64)
    for seg in new_layout:
        dst = new_layout.slices[seg.name]
        if seg.name in old_layout:
            out[:, dst] = rows[:, old_layout.slices[seg.name]]
        else:
            out[:, dst] = fresh[:, added.slices[seg.name]]
    return out
