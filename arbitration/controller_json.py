"""JSON description of a built architecture, for saving evolved controllers and embedding.

The dict holds only JSON types: each module's class (a preset's registry name, ``module``,
or ``"package.module:Class"``), its config, its activation genes, its generator genes and
learned state (e.g. pretrained ``avoid`` weights) for one batch entry, and the links as
edges by name. Loading needs numpy and networkx only; the loaded controller steps any
batch size (usually 1).

This file knows the format, not the :class:`~evosub.arbitration.Controller`: it reads
what :class:`SavedController` lists and decodes into :class:`ControllerParts`, which
``Controller.from_dict`` assembles — so the import runs one way, controller → here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from evosub.behaviours import Module
from evosub.behaviours.codec import module_from_jsonable, module_to_jsonable

SCHEMA = "evosub.controller/2"
"""Version 2 (issue 11): avoid is idle where nothing is near (``near``) and recharge's latch is
exclusive. A version-1 file loads with its old behaviour: :data:`LEGACY_CONFIG` fills in, for
the stock modules whose meaning changed, the values that reproduce it."""

LEGACY_SCHEMAS = ("evosub.controller/1",)

LEGACY_CONFIG: Mapping[str, Mapping[str, Any]] = {
    "avoid": {"near": -1.0},  # never idle: version 1's avoid acted in free space too
    "recharge": {"exclusive": False},  # version 1's latch could be broken off by others
}
"""What a version-1 file's stock modules get where their config lacks the key."""


class SavedController(Protocol):
    """What :func:`controller_to_dict` reads of a controller."""

    modules: tuple[Module, ...]
    names: tuple[str, ...]
    sensors: dict[str, int]
    resources: tuple[str, ...]
    weighted: bool
    threshold: float

    @property
    def links(self) -> np.ndarray: ...  # noqa: D102


@dataclass(frozen=True)
class ControllerParts:
    """A decoded controller file: the arguments of ``Controller(...)``."""

    modules: list[Module]
    links: list[tuple[Any, ...]]
    sensors: dict[str, int]
    resources: Sequence[str]
    weighted: bool
    threshold: float


def _row(arr: np.ndarray, entry: int) -> np.ndarray:
    return arr[entry] if arr.shape[0] > 1 else arr[0]


def controller_to_dict(ctl: SavedController, entry: int = 0) -> dict[str, Any]:
    """See :meth:`Controller.to_dict`.

    Raises:
        TypeError: naming the module and key when a config value is not JSON-able (e.g. a
            :class:`~evosub.behaviours.FunctionGenerator` wrapping code).
    """
    modules = []
    for m in ctl.modules:
        cls, config = module_to_jsonable(m)
        config["name"] = m.name
        config.pop("activation_params", None)
        gen_state = {
            k: np.asarray(v)[entry if np.asarray(v).shape[0] > 1 else 0].tolist()
            for k, v in m.generator.export_state().items()
        }
        modules.append(
            {
                "class": cls,
                "config": config,
                "activation_params": _row(m.network.params, entry).tolist(),
                "generator_params": (
                    _row(m.generator.params, entry).tolist() if m.generator.n_params else None
                ),
                "generator_state": gen_state,
            }
        )
    links = ctl.links if ctl.links.ndim == 2 else ctl.links[entry]
    edges: list[list[Any]] = []
    for a, b in zip(*np.nonzero(links), strict=True):
        if a == b:
            continue
        edge: list[Any] = [ctl.names[a], ctl.names[b]]
        if ctl.weighted:
            edge.append(float(links[a, b]))
        edges.append(edge)
    return {
        "schema": SCHEMA,
        "weighted": ctl.weighted,
        "threshold": ctl.threshold,
        "sensors": dict(ctl.sensors),
        "resources": list(ctl.resources),
        "modules": modules,
        "links": edges,
    }


def decode_controller(data: Mapping[str, Any]) -> ControllerParts:
    """The modules (genes and learned state installed) and settings of a controller file.

    Raises:
        ValueError: for an unknown schema version.
    """
    schema = data.get("schema")
    if schema != SCHEMA and schema not in LEGACY_SCHEMAS:
        raise ValueError(f"unsupported controller schema {schema!r}; expected {SCHEMA}")
    modules = []
    for spec in data["modules"]:
        config = spec["config"]
        if schema in LEGACY_SCHEMAS and spec["class"] in LEGACY_CONFIG:
            config = {**LEGACY_CONFIG[spec["class"]], **config}
        mod = module_from_jsonable(spec["class"], config)
        mod.set_params(np.asarray(spec["activation_params"], dtype=float))
        if spec.get("generator_params") is not None:
            mod.set_generator_params(np.asarray(spec["generator_params"], dtype=float))
        state = {k: np.asarray(v, dtype=float)[None] for k, v in spec["generator_state"].items()}
        if state:
            mod.generator.import_state(state)
        modules.append(mod)
    return ControllerParts(
        modules,
        [tuple(e) for e in data["links"]],
        sensors=dict(data["sensors"]),
        resources=data["resources"],
        weighted=data["weighted"],
        threshold=data["threshold"],
    )


__all__ = ["LEGACY_CONFIG", "LEGACY_SCHEMAS", "SCHEMA", "ControllerParts", "SavedController",
           "controller_to_dict", "decode_controller"]
