"""JSON serialisation of one genome (its layout plus one row of genes).

Why JSON and not pickle: champions must be readable by other tools and by future versions of the
framework, and loading a file must never execute code. Bits are written as a
"0101…" string per segment so a human can read them; reals as base64 of their little-endian
float64 bytes, so the round trip is bit-identical (a decimal repr would be too, but base64 cannot be
broken by a JSON library that reformats floats).
"""

from __future__ import annotations

import base64
import binascii
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from evosub.files import write_text

from .layout import GenomeLayout
from .segments import GenomeError

#: Version of the genome JSON format written by :func:`genome_to_dict`.
SCHEMA_VERSION = 1
#: Versions :func:`genome_from_dict` can read.
SUPPORTED_SCHEMA_VERSIONS: tuple[int, ...] = (1,)
#: Marks a JSON object as a genome, so a wrong file is named as such rather than half-parsed.
KIND = "evosub.genome"


@dataclass(frozen=True, eq=False)
class Genome:
    """One loaded genome.

    Attributes:
        layout: The layout stored in the file.
        genes: ``(layout.size,)`` float64 genes.
        metadata: Free JSON-able extras stored alongside (fitness, generation, stage …).
    """

    layout: GenomeLayout
    genes: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)


def _encode_reals(values: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(values, dtype="<f8").tobytes()).decode("ascii")


def _decode_reals(text: Any, n: int, where: str) -> np.ndarray:
    if not isinstance(text, str):
        raise GenomeError(f"{where}: real genes must be a base64 string, got {type(text).__name__}")
    try:
        raw = base64.b64decode(text.encode("ascii"), validate=True)
    except (binascii.Error, UnicodeEncodeError) as exc:
        raise GenomeError(f"{where}: real genes are not valid base64 ({exc})") from None
    if len(raw) != 8 * n:
        raise GenomeError(f"{where}: expected {n} float64 values ({8 * n} bytes), got {len(raw)}")
    return np.frombuffer(raw, dtype="<f8").astype(np.float64)


def _decode_bits(text: Any, n: int, where: str) -> np.ndarray:
    if not isinstance(text, str):
        raise GenomeError(f"{where}: bit genes must be a '0101…' string, got {type(text).__name__}")
    if len(text) != n:
        raise GenomeError(f"{where}: expected {n} bits, got {len(text)}")
    if text.strip("01"):
        raise GenomeError(f"{where}: bit string may contain only '0' and '1'")
    return np.frombuffer(text.encode("ascii"), dtype=np.uint8).astype(np.float64) - ord("0")


def genome_to_dict(
    layout: GenomeLayout, genes: np.ndarray, metadata: dict[str, Any] | None = None
) -> dict[str, Any]:
    """A JSON-able description of one genome.

    Args:
        layout: The genome's layout.
        genes: One row ``(layout.size,)``; validated against the layout.
        metadata: Optional JSON-able extras (e.g. fitness) stored under ``"metadata"``.
    """
    row = np.asarray(genes, dtype=np.float64)
    if row.ndim != 1:
        raise GenomeError(f"a genome is one row of genes, got shape {row.shape}")
    row = layout.validate(row, what="genome to save")
    encoded: dict[str, str] = {}
    for seg in layout:
        block = row[layout.slices[seg.name]]
        if seg.is_bits:
            encoded[seg.name] = "".join("1" if b else "0" for b in block.astype(bool))
        else:
            encoded[seg.name] = _encode_reals(block)
    return {
        "schema_version": SCHEMA_VERSION,
        "kind": KIND,
        "layout": layout.to_dict(),
        "genes": encoded,
        "metadata": dict(metadata or {}),
    }


def genome_from_dict(data: Any, expected_layout: GenomeLayout | None = None) -> Genome:
    """Rebuild a genome from :func:`genome_to_dict` output.

    Args:
        data: The parsed JSON object.
        expected_layout: If given, the stored layout must match it in structure (names,
            encodings, sizes, bits, ranges; masks may differ, since a stage-1 champion is loaded
            into a stage-2 layout that freezes it). The returned genome then carries
            ``expected_layout``.

    Raises:
        GenomeError: unknown schema version, malformed content, or a layout mismatch, each named.
    """
    if not isinstance(data, dict):
        raise GenomeError(f"a genome must be a JSON object, got {type(data).__name__}")
    version = data.get("schema_version")
    if version is None:
        raise GenomeError("not a genome file: no 'schema_version' key")
    if version not in SUPPORTED_SCHEMA_VERSIONS:
        raise GenomeError(
            f"unknown genome schema_version {version!r}; this evosub reads "
            f"{list(SUPPORTED_SCHEMA_VERSIONS)}"
        )
    if data.get("kind") != KIND:
        raise GenomeError(f"not a genome: 'kind' is {data.get('kind')!r}, expected {KIND!r}")
    unknown = data.keys() - {"schema_version", "kind", "layout", "genes", "metadata"}
    if unknown:
        raise GenomeError(f"genome: unknown key(s) {sorted(unknown)}")
    for key in ("layout", "genes"):
        if key not in data:
            raise GenomeError(f"genome: missing key {key!r}")
    layout = GenomeLayout.from_dict(data["layout"])
    if expected_layout is not None:
        problems = layout.differences(expected_layout)
        if problems:
            raise GenomeError("genome does not fit the expected layout: " + "; ".join(problems))
    genes = data["genes"]
    if not isinstance(genes, dict):
        raise GenomeError("genome: 'genes' must be an object keyed by segment name")
    missing = [n for n in layout.names if n not in genes]
    extra = [n for n in genes if n not in layout]
    if missing or extra:
        raise GenomeError(f"genome genes: missing segment(s) {missing}, unknown segment(s) {extra}")
    row = np.empty(layout.size, dtype=np.float64)
    for seg in layout:
        where = f"genome segment {seg.name!r}"
        if seg.is_bits:
            row[layout.slices[seg.name]] = _decode_bits(genes[seg.name], seg.size, where)
        else:
            row[layout.slices[seg.name]] = _decode_reals(genes[seg.name], seg.size, where)
    layout.validate(row, what="loaded genome")
    metadata = data.get("metadata", {})
    if not isinstance(metadata, dict):
        raise GenomeError("genome: 'metadata' must be an object")
    return Genome(expected_layout if expected_layout is not None else layout, row, metadata)


def dumps_genome(
    layout: GenomeLayout, genes: np.ndarray, metadata: dict[str, Any] | None = None
) -> str:
    """Serialise one genome to a JSON string."""
    return json.dumps(genome_to_dict(layout, genes, metadata), indent=1, allow_nan=False)


def loads_genome(text: str, expected_layout: GenomeLayout | None = None) -> Genome:
    """Parse a JSON string written by :func:`dumps_genome`."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GenomeError(f"genome is not valid JSON: {exc}") from None
    return genome_from_dict(data, expected_layout)


def save_genome(
    path: str | os.PathLike[str],
    layout: GenomeLayout,
    genes: np.ndarray,
    metadata: dict[str, Any] | None = None,
) -> Path:
    """Write one genome as JSON atomically (:func:`evosub.files.write_text`)."""
    return write_text(path, dumps_genome(layout, genes, metadata))


def load_genome(
    path: str | os.PathLike[str], expected_layout: GenomeLayout | None = None
) -> Genome:
    """Read a genome JSON file; errors name the file and what is wrong with it."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise GenomeError(f"{path}: cannot read genome ({exc})") from None
    try:
        return loads_genome(text, expected_layout)
    except GenomeError as exc:
        raise GenomeError(f"{path}: {exc}") from None
