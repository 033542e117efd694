"""``--set key.path=value``: change one setting of an experiment from the command line.

An override is applied to the file's parsed YAML tree before the tree is read — once, through
the same checks as the file — so a bad value gets the message it would get in YAML, and every
key the user did not override keeps its own line in error messages. The key path is checked
against the spec's *types*, not its data: ``evolution.selection_params.size=3`` may add a key
to a free-form mapping, but ``evolution.populaton=10`` names a field that does not exist and is
refused with the fields that do. List items are picked by index (``stages.1.generations`` or
``stages[1].generations``) or by their ``name`` (``stages.collect.generations``; modules also by
``type``).
"""

from __future__ import annotations

import dataclasses
import re
import types
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar, get_args, get_origin

import yaml

from evosub.errors import Source, SpecError, format_key
from evosub.spec.reader import Loader, compose, from_node, read_text

T = TypeVar("T")
_INDEX = re.compile(r"\[(\d+)\]")
_STR = "tag:yaml.org,2002:str"
_MAP = "tag:yaml.org,2002:map"


class OverrideError(SpecError):
    """A ``--set`` that names no setting or gives it a bad value: ``--set K=V: message``."""

    def __init__(self, assignment: str, message: str) -> None:
        self.assignment = assignment
        super().__init__("--set", 0, "", message)

    def __str__(self) -> str:
        return f"--set {self.assignment}: {self.message}"


def parse_assignment(text: str) -> tuple[tuple[str, ...], yaml.Node]:
    """``"a.b[1].c=3"`` → ``(("a", "b", "1", "c"), <node of 3>)``; the value is read as YAML."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise OverrideError(text, "expected key.path=value")
    parts = tuple(p for p in _INDEX.sub(r".\1", key.strip()).split(".") if p != "")
    try:
        node = yaml.compose(value, Loader=Loader) if value.strip() else None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise OverrideError(text, f"the value is not valid YAML ({problem})") from None
    return parts, node if node is not None else yaml.ScalarNode(_STR, "")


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


def _item_name(item: yaml.Node, key: str) -> str | None:
    if isinstance(item, yaml.MappingNode):
        for k, v in item.value:
            if k.value == key and isinstance(v, yaml.ScalarNode):
                return str(v.value)
    return None


def _pick(items: list, part: str, assignment: str, where: str) -> int:
    if part.isdigit():
        index = int(part)
        if index >= len(items):
            raise OverrideError(assignment, f"{where} has {len(items)} item(s), no [{index}]")
        return index
    for i, item in enumerate(items):
        if part in (_item_name(item, "name"), _item_name(item, "type")):
            return i
    names = [str(_item_name(it, "name") or _item_name(it, "type")) for it in items]
    raise OverrideError(assignment, f"{where} has no item {part!r} (items: {', '.join(names)})")


def _remark(node: yaml.Node, mark: Any) -> yaml.Node:
    """Give a value parsed from the command line the position of the key it overrides."""
    node.start_mark = node.end_mark = mark
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            _remark(k, mark)
            _remark(v, mark)
    elif isinstance(node, yaml.SequenceNode):
        for v in node.value:
            _remark(v, mark)
    return node


def apply_override(
    root: yaml.Node, cls: type, parts: Sequence[str], value: yaml.Node, assignment: str
) -> None:
    """Set ``parts`` in the YAML tree ``root`` of the spec dataclass ``cls`` (in place)."""
    node: Any = root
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
            child_tp = fields[part]
        elif origin in (list, tuple):
            if not isinstance(node, yaml.SequenceNode):
                raise OverrideError(assignment, f"{where} is not set; set the whole list instead")
            index = _pick(node.value, part, assignment, where)
            args = get_args(tp)
            if last:
                node.value[index] = _remark(value, node.value[index].start_mark)
                return
            node, tp = node.value[index], (args[0] if args else Any)
            continue
        elif origin in (dict, Mapping) or tp is dict:
            args = get_args(tp)
            child_tp = args[1] if len(args) == 2 else Any
        else:
            raise OverrideError(assignment, f"{where} is a value, it has no key {part!r}")
        if not isinstance(node, yaml.MappingNode):
            raise OverrideError(assignment, f"{where} is not a mapping in the file")
        pair = next((i for i, (k, _) in enumerate(node.value) if k.value == part), None)
        if last:
            if pair is None:
                key = yaml.ScalarNode(_STR, part, node.start_mark, node.start_mark)
                node.value.append((key, _remark(value, node.start_mark)))
            else:
                key = node.value[pair][0]
                node.value[pair] = (key, _remark(value, key.start_mark))
            return
        if pair is None or _is_null(node.value[pair][1]):
            child = yaml.MappingNode(_MAP, [], node.start_mark, node.start_mark)
            key = yaml.ScalarNode(_STR, part, node.start_mark, node.start_mark)
            if pair is None:
                node.value.append((key, child))
            else:
                node.value[pair] = (node.value[pair][0], child)
        else:
            child = node.value[pair][1]
        node, tp = child, child_tp


def _is_null(node: yaml.Node) -> bool:
    return isinstance(node, yaml.ScalarNode) and node.tag.endswith(":null")


def load_with_overrides(
    cls: type[T], path: str | Path, assignments: Sequence[str]
) -> tuple[T, Source]:
    """Read the YAML file ``path`` into ``cls`` with the ``--set`` assignments applied.

    Errors in an overridden value name its ``--set``; every other error points at the file's
    own line, exactly as without overrides.
    """
    file = str(path)
    root = compose(read_text(path), file)
    if root is None:
        raise SpecError(file, 1, "", f"empty file (expected a mapping for {cls.__name__})")
    parsed = [(a, *parse_assignment(a)) for a in assignments]
    for assignment, parts, value in parsed:
        apply_override(root, cls, parts, value, assignment)
    try:
        return from_node(cls, root, file)
    except SpecError as exc:
        for assignment, parts, _ in parsed:
            wanted = format_key(tuple(int(p) if p.isdigit() else p for p in parts))
            if exc.key and (exc.key.startswith(wanted) or wanted.startswith(exc.key)):
                raise OverrideError(assignment, f"{exc.key}: {exc.message}") from None
        raise
