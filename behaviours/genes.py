"""Gene layout of a generator: what each of its ``n_params`` genes means and how it is encoded.

A flat controller's genes are not all alike: a CTRNN's time constants live in [1, 70] and its
weights in [−5, 5] (the CTRNN paper), a plastic synapse is a handful of 1- and 2-bit fields (the
evolution-and-learning chapter
Table 1.1). ``Generator.gene_spec()`` describes this as an ordered list of :class:`GeneBlock`
whose counts add up to ``n_params``; ``set_params`` receives the *decoded* values in exactly that
order. The genome glue turns the blocks into genome segments ``<module>.generator.<block>`` with
:func:`gene_segments` (a one-block spec keeps the plain ``<module>.generator``) and the decoded
segments back into one ``(N, n_params)`` array with :func:`join_gene_values`.

Contract of a block:

* ``low``/``high`` ``None``: no range of its own — the experiment's generator range applies.
* ``bits`` ``None``: the experiment's encoding and bits per parameter apply; an int means "this
  field is exactly this many bits" (binary, or Gray if the experiment uses Gray), whatever the
  experiment's default — a 2-bit Hebb-rule index must stay 2 bits even in a real-coded run.
* ``integer``: the decoded value is an index (rounded to the nearest int and clipped to
  ``[low, high]`` by the generator itself, so a real-coded segment works too).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from evosub.genomes import Segment


@dataclass(frozen=True, slots=True)
class GeneBlock:
    """A run of ``count`` genes sharing one range and encoding.

    Attributes:
        name: Suffix naming the block within its generator (unique there), e.g. ``"n0.tau"``.
        count: Number of decoded parameters in the block.
        low: Decoded value of the lowest gene value; ``None`` = the experiment's range.
        high: Decoded value of the highest gene value; ``None`` = the experiment's range.
        bits: Bits per parameter; ``None`` = the experiment's encoding and bits.
        integer: Whether decoded values are indices (rounded and clipped by the generator).
    """

    name: str
    count: int
    low: float | None = None
    high: float | None = None
    bits: int | None = None
    integer: bool = False

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("a gene block needs a name")
        if int(self.count) != self.count or self.count < 0:
            raise ValueError(f"gene block {self.name!r}: count must be an int >= 0")
        if (self.low is None) != (self.high is None):
            raise ValueError(f"gene block {self.name!r}: give both low and high, or neither")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"gene block {self.name!r}: need low < high")
        if self.bits is not None and not 1 <= self.bits <= 32:
            raise ValueError(f"gene block {self.name!r}: bits must be in [1, 32] or None")
        if self.integer and self.low is None:
            raise ValueError(f"gene block {self.name!r}: an integer block needs low and high")


def check_gene_spec(spec: Sequence[GeneBlock], n_params: int, owner: str) -> None:
    """Raise ``ValueError`` unless the blocks are uniquely named and total ``n_params``."""
    total = sum(b.count for b in spec)
    if total != n_params:
        raise ValueError(f"{owner}: gene_spec totals {total} genes, n_params is {n_params}")
    names = [b.name for b in spec]
    if len(set(names)) != len(names):
        raise ValueError(f"{owner}: duplicate gene block names in gene_spec")


def gene_ranges(spec: Sequence[GeneBlock], default: tuple[float, float]) -> np.ndarray:
    """``(n_params, 2)`` decoded ``[low, high]`` per gene, ``default`` where a block has none."""
    rows = []
    for b in spec:
        lo, hi = (b.low, b.high) if b.low is not None and b.high is not None else default
        rows += [(lo, hi)] * b.count
    return np.array(rows, dtype=float).reshape(-1, 2)


def gene_segments(
    spec: Sequence[GeneBlock],
    prefix: str,
    encoding: str,
    bits: int,
    low: float,
    high: float,
) -> list[Segment]:
    """Genome segments ``<prefix>.<block>`` for a generator's blocks, in gene order.

    Args:
        spec: The generator's ``gene_spec()``.
        prefix: Segment-name prefix, e.g. ``"brain.generator"``.
        encoding: The experiment's encoding (``binary``, ``gray`` or ``real``).
        bits: The experiment's bits per parameter (ignored for ``real``).
        low: The experiment's generator range, used by blocks without a range.
        high: Upper end of that range.

    A block with fixed ``bits`` is bit-encoded whatever ``encoding`` says (Gray only if the
    experiment is Gray), because its meaning is a bit field. Empty blocks are skipped. A spec
    of a single block keeps the plain name ``<prefix>`` (the one-segment-per-generator naming).
    """
    out = []
    for b in spec:
        if b.count == 0:
            continue
        name = segment_name(prefix, b, spec)
        lo, hi = (b.low, b.high) if b.low is not None and b.high is not None else (low, high)
        if b.bits is not None:
            enc = "gray" if encoding == "gray" else "binary"
            out.append(Segment(name, enc, b.count, b.bits, lo, hi))
        elif encoding == "real":
            out.append(Segment(name, "real", b.count, 0, lo, hi))
        else:
            out.append(Segment(name, encoding, b.count, bits, lo, hi))  # type: ignore[arg-type]
    return out


def segment_name(prefix: str, block: GeneBlock, spec: Sequence[GeneBlock]) -> str:
    """``<prefix>`` for a one-block spec, else ``<prefix>.<block name>``."""
    return prefix if len(spec) == 1 else f"{prefix}.{block.name}"


def join_gene_values(
    values: Mapping[str, np.ndarray], prefix: str, spec: Sequence[GeneBlock]
) -> np.ndarray:
    """Concatenate decoded segments ``<prefix>.<block>`` into ``(N, n_params)`` in spec order."""
    parts = [np.asarray(values[segment_name(prefix, b, spec)], dtype=float)
             for b in spec if b.count]
    if not parts:
        return np.zeros((0, 0))
    parts = [p[None, :] if p.ndim == 1 else p for p in parts]
    return np.concatenate(parts, axis=1)


def as_index(values: np.ndarray, low: int, high: int) -> np.ndarray:
    """Decoded index genes → ints in ``[low, high]`` (nearest level; robust to real coding)."""
    return np.clip(np.rint(values), low, high).astype(np.int64)


def reset_entries(
    mask: np.ndarray, scope: str, reset_on: str, fresh: np.ndarray | None = None
) -> np.ndarray:
    """Entries whose dynamic state a ``reset(mask, scope)`` must re-initialise.

    The rule every flat generator here follows: a ``"epoch"`` reset always resets; an
    ``"episode"`` (trial) reset resets only generators declared ``reset_on="episode"`` — and
    also any entry whose genes were replaced since its last reset (``fresh``), because new
    genes are a new individual whose life must not start in its predecessor's state.
    """
    if scope == "epoch" or reset_on == "episode":
        return mask.copy()
    if fresh is None:
        return np.zeros_like(mask)
    return mask & fresh


def check_reset_on(value: str, owner: str) -> str:
    """Validate a ``reset_on`` setting."""
    if value not in ("episode", "epoch"):
        raise ValueError(f"{owner}: reset_on must be 'episode' or 'epoch', got {value!r}")
    return value
