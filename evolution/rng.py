"""Random generators that are always passed in, and their JSON-able state.

Nothing here touches numpy's global RNG: optimisers own a ``numpy.random.Generator`` built from an
explicit seed, and a checkpoint stores its bit generator's state so a resumed run draws exactly
the numbers the uninterrupted run would have drawn (docs/architecture.md, "Files and reliability").
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from evosub.registry import Registry

#: Bit generators a saved state may name. Explicit, so loading a state never looks up an
#: arbitrary attribute of ``numpy.random`` — and never ``resolve``s a class path: a name read
#: from a checkpoint must not import anything.
BIT_GENERATORS: Registry[type[np.random.BitGenerator]] = Registry("bit generator", {
    "PCG64": np.random.PCG64,
    "PCG64DXSM": np.random.PCG64DXSM,
    "MT19937": np.random.MT19937,
    "Philox": np.random.Philox,
    "SFC64": np.random.SFC64,
})

SeedLike = int | np.random.SeedSequence | np.random.Generator


def make_rng(seed: SeedLike) -> np.random.Generator:
    """A Generator from an int or a ``SeedSequence``; a Generator is used as given.

    ``None`` is refused: OS entropy would make the run impossible to reproduce.
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, np.random.SeedSequence):
        return np.random.default_rng(seed)
    if isinstance(seed, int | np.integer) and not isinstance(seed, bool):
        return np.random.default_rng(np.random.SeedSequence(int(seed)))
    raise TypeError(
        f"rng must be a numpy Generator, a SeedSequence or an int seed, got {type(seed).__name__}"
    )


def _to_jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return {"__ndarray__": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, dict):
        return {k: _to_jsonable(v) for k, v in value.items()}
    if isinstance(value, np.integer):
        return int(value)
    return value


def _from_jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        if "__ndarray__" in value:
            return np.asarray(value["__ndarray__"], dtype=value["dtype"])
        return {k: _from_jsonable(v) for k, v in value.items()}
    return value


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    """The generator's full state as JSON-able values (Python ints may exceed 64 bits)."""
    return _to_jsonable(rng.bit_generator.state)


def rng_from_state(state: Mapping[str, Any]) -> np.random.Generator:
    """Rebuild a Generator from :func:`rng_state` output."""
    name = str(state.get("bit_generator")) if isinstance(state, Mapping) else ""
    if name not in BIT_GENERATORS:
        raise ValueError(
            f"RNG state names bit generator {name!r}; known: {sorted(BIT_GENERATORS)}"
        )
    bit_gen = BIT_GENERATORS[name]()
    bit_gen.state = _from_jsonable(dict(state))
    return np.random.Generator(bit_gen)
