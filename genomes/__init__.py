"""Segmented, masked, variable-length genomes for evolved behaviour architectures.

A population is one float64 array ``(N, layout.size)``; a :class:`GenomeLayout` gives its columns
meaning (segments, encodings, mask). Imports numpy, the standard library and the stdlib-only leaf
:mod:`evosub.registry` only, so evolved controllers can be decoded anywhere numpy runs
(docs/architecture.md, "Folders"). Variation operators are found by name in :data:`CROSSOVERS` and
:data:`MUTATIONS`.
"""

from .layout import GenomeLayout, extend_population
from .operators import (
    CROSSOVERS,
    MUTATIONS,
    bit_flip,
    gaussian,
    multipoint,
    single_point,
    uniform,
    uniform_replacement,
)
from .segments import ENCODINGS, MAX_BITS, GenomeError, Segment
from .serialise import (
    SCHEMA_VERSION,
    Genome,
    dumps_genome,
    genome_from_dict,
    genome_to_dict,
    load_genome,
    loads_genome,
    save_genome,
)

__all__ = [
    "CROSSOVERS",
    "ENCODINGS",
    "MAX_BITS",
    "MUTATIONS",
    "SCHEMA_VERSION",
    "Genome",
    "GenomeError",
    "GenomeLayout",
    "Segment",
    "bit_flip",
    "dumps_genome",
    "extend_population",
    "gaussian",
    "genome_from_dict",
    "genome_to_dict",
    "load_genome",
    "loads_genome",
    "multipoint",
    "save_genome",
    "single_point",
    "uniform",
    "uniform_replacement",
]
