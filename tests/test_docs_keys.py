"""Every key the spec reader accepts is documented: each field of the dataclasses an
experiment, a scene and a robot model are read into (and of those they contain) appears in
docs/ as a YAML key (``key:``) or in backticks — and so does every stock task and every trial
aggregation a file may name."""

from __future__ import annotations

import dataclasses
import re
import types
import typing
from pathlib import Path
from typing import get_args, get_origin

from evosub.robots.model import RobotModel
from evosub.spec.evolution import EvolutionSpec
from evosub.spec.experiment import ExperimentSpec
from evosub.spec.roles import RolesExperimentSpec
from evosub.worlds.scene import SceneSpec
from evosub.worlds.tasks import TASKS

ROOT = Path(__file__).resolve().parents[1]
DOCS = "\n".join(p.read_text() for p in sorted((ROOT / "docs").rglob("*.md")))


def _nested(tp: object) -> list[type]:
    """The spec dataclasses inside a field's type (optional, tuples, lists, dicts, unions)."""
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        return [tp]
    if get_origin(tp) in (typing.Union, types.UnionType, list, tuple, dict,
                          typing.get_origin(typing.Mapping[str, int])):
        return [c for a in get_args(tp) for c in _nested(a)]
    return []


def spec_keys() -> dict[str, set[str]]:
    """``class name -> the keys a file may write`` for every spec class reachable from the
    top-level file kinds (a roles experiment's too)."""
    seen: dict[str, set[str]] = {}
    todo: list[type] = [ExperimentSpec, RolesExperimentSpec, SceneSpec, RobotModel]
    while todo:
        cls = todo.pop()
        if cls.__name__ in seen:
            continue
        hints = typing.get_type_hints(cls)
        aliases = {v: k for k, v in getattr(cls, "__spec_aliases__", {}).items()}
        fields = [f for f in dataclasses.fields(cls) if f.init]
        seen[cls.__name__] = {aliases.get(f.name, f.name) for f in fields}
        for f in fields:
            todo += _nested(hints[f.name])
    return seen


def documented(key: str) -> bool:
    return bool(re.search(rf"(^|[\s{{,\-]){re.escape(key)}:|`{re.escape(key)}[`=.\[ ]", DOCS,
                          re.M))


def test_every_key_of_every_file_kind_is_documented():
    missing = sorted(f"{cls}.{key}" for cls, keys in spec_keys().items() for key in keys
                     if not documented(key))
    assert not missing, f"keys the reader accepts that docs/ never mention: {missing}"


def test_every_stock_task_and_aggregation_is_documented():
    aggregations = get_args(typing.get_type_hints(EvolutionSpec)["aggregate"])
    names = [*TASKS, *aggregations]
    assert {"phi", "collect", "mean", "worst"} <= set(names)
    missing = [n for n in names if f"`{n}`" not in DOCS]
    assert not missing, f"not in docs/: {missing}"
