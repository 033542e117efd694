"""``--set key.path=value``: change one setting of an experiment from the command line.

An override is applied to the experiment as parsed (every field present, defaults included), then
the whole spec is read again through the same checks as a file, so a bad value gets the same
message it would get in YAML. The key path is checked against the spec's *types*, not its data:
``evolution.selection_params.size=3`` may add a key to a free-form mapping, but
``evolution.populaton=10`` names a field that does not exist and is refused with the fields that
do. List items are picked by index (``stages.1.generations`` or ``stages[1].generations``) or by
their ``name`` (``stages.collect.generations``; modules also by ``type``).
"""

from __future__ import annotations

import dataclasses
import re
import types
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, get_args, get_origin

import yaml

from evosub.errors import SpecError, format_key
from evosub.spec import loads, to_plain

_INDEX = re.compile(r"\[(\d+)\]")


class OverrideError(SpecError):
    """A ``--set`` that names no setting or gives it a bad value: ``--set K=V: message``."""

    def __init__(self, assignment: str, message: str) -> None:
        self.assignment = assignment
        super().__init__("--set", 0, "", message)

    def __str__(self) -> str:
        return f"--set {self.assignment}: {self.message}"


def parse_assignment(text: str) -> tuple[tuple[str, ...], Any]:
    """``"a.b[1].c=3"`` → ``(("a", "b", "1", "c"), 3)``; the value is read as YAML."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise OverrideError(text, "expected key.path=value")
    parts = tuple(p for p in _INDEX.sub(r".\1", key.strip()).split(".") if p != "")
    try:
        parsed = yaml.safe_load(value) if value.strip() else ""
    except yaml.YAMLError as exc:
        raise OverrideError(text, f"the value is not valid YAML ({exc})") from None
    return parts, parsed


def _strip_optional(tp: Any) -> Any:
    if get_origin(tp) in (typing.Union, types.UnionType):
        args = [a for a in get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return args[0]
        for a in args:  # e.g. "tuple[...] | None": walk the structured alternative
            if dataclasses.is_dataclass(a) or get_origin(a) in (list, tuple, dict, Mapping):
                return a
    return tp


def _field_types(cls: type) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    aliases = getattr(cls, "__spec_aliases__", {})
    out = {f.name: hints[f.name] for f in dataclasses.fields(cls) if f.init}
    for alias, name in aliases.items():  # "from"/"to" are the keys a user writes
        out[alias] = out[name]
    return out


def _pick(items: list, part: str, assignment: str, where: str) -> int:
    if part.isdigit():
        index = int(part)
        if index >= len(items):
            raise OverrideError(assignment, f"{where} has {len(items)} item(s), no [{index}]")
        return index
    for i, item in enumerate(items):
        if isinstance(item, Mapping) and part in (item.get("name"), item.get("type")):
            return i
    names = [str(it.get("name") or it.get("type")) for it in items if isinstance(it, Mapping)]
    raise OverrideError(assignment, f"{where} has no item {part!r} (items: {', '.join(names)})")


def apply_override(
    data: dict, cls: type, parts: Sequence[str], value: Any, assignment: str
) -> None:
    """Set ``parts`` in the plain data of the spec dataclass ``cls`` (in place)."""
    node: Any = data
    tp: Any = cls
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = format_key(tuple(parts[:depth])) or "the experiment"
        tp = _strip_optional(tp)
        origin = get_origin(tp)
        if dataclasses.is_dataclass(tp):
            fields = _field_types(tp)  # type: ignore[arg-type]
            if part not in fields:
                raise OverrideError(
                    assignment,
                    f"unknown key {format_key(tuple(parts[: depth + 1]))!r} ({where} has: "
                    f"{', '.join(k for k in fields if k not in ('source', 'target'))})",
                )
            key: Any = getattr(tp, "__spec_aliases__", {}).get(part, part)
            child_tp = fields[part]
        elif origin in (list, tuple):
            if not isinstance(node, list):
                raise OverrideError(assignment, f"{where} is not set; set the whole list instead")
            key = _pick(node, part, assignment, where)
            args = get_args(tp)
            child_tp = args[0] if args else Any
        elif origin in (dict, Mapping) or tp is dict:
            key = part
            args = get_args(tp)
            child_tp = args[1] if len(args) == 2 else Any
        else:
            raise OverrideError(assignment, f"{where} is a value, it has no key {part!r}")
        if last:
            node[key] = value
            return
        child = node[key] if not isinstance(node, dict) or key in node else None
        if child is None:
            if isinstance(node, list):
                raise OverrideError(assignment, f"{where}[{key}] is empty")
            child = {}  # an unset optional section or a new key of a free-form mapping
            node[key] = child
        node, tp = child, child_tp


def with_overrides(spec: Any, assignments: Sequence[str], file: str | Path) -> tuple[Any, Any]:
    """The spec re-read with the assignments applied: ``(spec, source)``.

    Errors name the offending ``--set``; a value the spec rejects gets the spec's own message.
    """
    cls = type(spec)
    data = to_plain(spec)
    parsed = [(a, *parse_assignment(a)) for a in assignments]
    for assignment, parts, value in parsed:
        apply_override(data, cls, parts, value, assignment)
    text = yaml.safe_dump(data, sort_keys=False)
    try:
        return loads(cls, text, f"{file} (with --set)")
    except SpecError as exc:
        for assignment, parts, _ in parsed:
            wanted = format_key(tuple(int(p) if p.isdigit() else p for p in parts))
            if exc.key.startswith(wanted) or wanted.startswith(exc.key) and exc.key:
                raise OverrideError(assignment, f"{exc.key}: {exc.message}") from None
        raise OverrideError(", ".join(assignments), f"{exc.key}: {exc.message}") from None
