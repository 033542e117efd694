"""Genome segments: one named, typed stretch of genes.

A genome is cut into segments so that each part of an architecture (an activation network, an
evolvable generator, a block of inhibitory links) owns its genes, can be decoded on its own, and can
be frozen on its own when incremental evolution appends new modules (the evolution-and-learning
chapter §1.5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

Encoding = Literal["binary", "gray", "real"]

#: The encodings a segment may use. Bits decode linearly ("binary") or through the reflected
#: binary Gray code ("gray") onto ``[low, high]``; "real" genes are bounded floats.
ENCODINGS: tuple[str, ...] = ("binary", "gray", "real")

#: Largest number of bits per parameter. 2**32 levels are far finer than any controller needs,
#: and keeping level indices well inside float64's exact-integer range is what makes
#: decode -> encode exact.
MAX_BITS = 32


class GenomeError(ValueError):
    """A genome, a layout or their serialised form is malformed or does not fit.

    A subclass of ``ValueError`` so callers that only know "bad value" still catch it, while the
    CLI can tell genome problems apart and report them with a hint instead of a traceback.
    """


@dataclass(frozen=True)
class Segment:
    """A named group of parameters sharing one encoding and one range.

    Attributes:
        name: Unique within a layout; the key of the decoded parameters.
        encoding: ``"binary"``, ``"gray"`` or ``"real"``.
        n_params: Number of decoded parameters (may be 0, e.g. an empty link block).
        bits: Bits per parameter for bit encodings; must be 0 for ``"real"``.
        low: Decoded value of the all-zeros bit pattern / lower bound of a real gene.
        high: Decoded value of the all-ones bit pattern / upper bound of a real gene.
        frozen: Masked: no variation operator may change these genes (the evolution-and-learning
        chapter §1.5).
    """

    name: str
    encoding: Encoding
    n_params: int
    bits: int = 0
    low: float = -1.0
    high: float = 1.0
    frozen: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise GenomeError(f"segment name must be a non-empty string, got {self.name!r}")
        where = f"segment {self.name!r}"
        if self.encoding not in ENCODINGS:
            raise GenomeError(
                f"{where}: unknown encoding {self.encoding!r}; expected one of {ENCODINGS}"
            )
        if isinstance(self.n_params, bool) or not isinstance(self.n_params, int | np.integer):
            raise GenomeError(f"{where}: n_params must be an int, got {self.n_params!r}")
        if self.n_params < 0:
            raise GenomeError(f"{where}: n_params must be >= 0, got {self.n_params}")
        if isinstance(self.bits, bool) or not isinstance(self.bits, int | np.integer):
            raise GenomeError(f"{where}: bits must be an int, got {self.bits!r}")
        if self.encoding == "real":
            if self.bits != 0:
                raise GenomeError(
                    f"{where}: bits applies only to binary/gray segments; "
                    f"a real segment needs bits=0, got {self.bits}"
                )
        elif not 1 <= self.bits <= MAX_BITS:
            raise GenomeError(
                f"{where}: a {self.encoding} segment needs 1 <= bits <= {MAX_BITS}, got {self.bits}"
            )
        for key in ("low", "high"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float | np.floating):
                raise GenomeError(f"{where}: {key} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise GenomeError(f"{where}: {key} must be finite, got {value!r}")
        if not self.low < self.high:
            raise GenomeError(f"{where}: need low < high, got low={self.low}, high={self.high}")
        if not math.isfinite(float(self.high) - float(self.low)):
            raise GenomeError(f"{where}: the range high - low overflows float64")
        if not isinstance(self.frozen, bool | np.bool_):
            raise GenomeError(f"{where}: frozen must be a bool, got {self.frozen!r}")
        # Normalise numpy scalars to Python types so equality, hashing and JSON are predictable.
        object.__setattr__(self, "n_params", int(self.n_params))
        object.__setattr__(self, "bits", int(self.bits))
        object.__setattr__(self, "low", float(self.low))
        object.__setattr__(self, "high", float(self.high))
        object.__setattr__(self, "frozen", bool(self.frozen))

    @property
    def is_bits(self) -> bool:
        """True for binary and Gray segments, whose genes are 0/1."""
        return self.encoding != "real"

    @property
    def size(self) -> int:
        """Raw gene count: ``n_params * bits`` for bit encodings, ``n_params`` for reals."""
        return self.n_params * self.bits if self.is_bits else self.n_params

    @property
    def levels(self) -> int:
        """Number of representable values per parameter (0 for reals: a continuum)."""
        return 2**self.bits if self.is_bits else 0

    def structure(self) -> tuple[Any, ...]:
        """Everything but the mask: what must agree for genes to mean the same thing."""
        return (self.name, self.encoding, self.n_params, self.bits, self.low, self.high)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able description (floats survive JSON exactly via ``repr``)."""
        return {
            "name": self.name,
            "encoding": self.encoding,
            "n_params": self.n_params,
            "bits": self.bits,
            "low": self.low,
            "high": self.high,
            "frozen": self.frozen,
        }

    @classmethod
    def from_dict(cls, data: Any) -> Segment:
        """Rebuild a segment, naming the missing or unknown key when the dict is malformed."""
        if not isinstance(data, dict):
            raise GenomeError(f"a segment must be a JSON object, got {type(data).__name__}")
        required = {"name", "encoding", "n_params"}
        allowed = required | {"bits", "low", "high", "frozen"}
        where = f"segment {data.get('name', '?')!r}"
        missing = required - data.keys()
        if missing:
            raise GenomeError(f"{where}: missing key(s) {sorted(missing)}")
        unknown = data.keys() - allowed
        if unknown:
            raise GenomeError(f"{where}: unknown key(s) {sorted(unknown)}")
        return cls(**data)

    # ----------------------------------------------------------------------------- decoding

    def decode(self, genes: np.ndarray) -> np.ndarray:
        """Decode this segment's raw genes ``(N, size)`` into parameters ``(N, n_params)``."""
        n = genes.shape[0]
        if not self.is_bits:
            return np.array(genes, dtype=np.float64, copy=True)
        bits = (genes >= 0.5).astype(np.int64).reshape(n, self.n_params, self.bits)
        if self.encoding == "gray":
            # Reflected Gray -> binary, MSB first: b_0 = g_0, b_i = b_{i-1} xor g_i.
            bits = np.bitwise_xor.accumulate(bits, axis=2)
        weights = np.left_shift(np.int64(1), np.arange(self.bits - 1, -1, -1, dtype=np.int64))
        level = bits @ weights
        return self.low + (self.high - self.low) * (level / float(self.levels - 1))

    def encode(self, params: np.ndarray) -> np.ndarray:
        """Encode parameters ``(N, n_params)`` into genes, rounding to the nearest level.

        Values outside ``[low, high]`` are clipped: the nearest representable value is the bound.
        Non-finite values are rejected because there is no nearest level to a NaN.
        """
        params = np.asarray(params, dtype=np.float64)
        if not np.all(np.isfinite(params)):
            raise GenomeError(f"segment {self.name!r}: cannot encode non-finite parameters")
        if not self.is_bits:
            return np.clip(params, self.low, self.high)
        n = params.shape[0]
        top = self.levels - 1
        scaled = (params - self.low) / (self.high - self.low) * top
        level = np.clip(np.rint(scaled), 0, top).astype(np.int64)
        if self.encoding == "gray":
            level = level ^ (level >> 1)
        shifts = np.arange(self.bits - 1, -1, -1, dtype=np.int64)
        bits = (level[..., None] >> shifts) & 1
        return bits.reshape(n, self.size).astype(np.float64)
