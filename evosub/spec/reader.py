"""YAML specs that know where they came from.

Every file a user writes (worlds, robots, architectures, experiments) is read
into a frozen dataclass by :func:`load`.  The reader walks PyYAML's node tree
rather than the plain Python objects so that every key keeps its line number;
any problem — an unknown key, a wrong type, a missing field, an impossible
value found by a dataclass's own checks, or later by the code that builds a
world — is reported as one line, ``FILE:LINE: key.path: what is wrong
(expected …)``, which the CLI prints before exiting with status 2.

Dataclasses take part by declaring typed fields (defaults make a key optional)
and, for value checks, raising :class:`SpecValueError` from ``__post_init__``
with the offending field's name: the reader turns that into the field's line.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin

import yaml

from evosub.errors import KeyPath, Source, SpecError, SpecValueError

T = TypeVar("T")

MAX_MAGNITUDE = 1e12
"""No quantity in a spec is larger (metres, seconds, weights, fitness targets): a bigger number
is a typo, and squaring one must not overflow to infinity."""
MAX_INT = 2**63 - 1
"""Integers past 63 bits overflow numpy (``OverflowError`` deep inside a run); counts have
tighter bounds of their own."""
MAX_DEPTH = 64
"""Spec files nest a few levels; 64 leaves room and keeps recursion far from Python's limit."""

_FLOAT = "tag:yaml.org,2002:float"
_PLAIN_TAGS = {f"tag:yaml.org,2002:{t}" for t in ("null", "bool", "int", "float", "str", "seq",
                                                  "map")}
_NUMBER_TAGS = {"tag:yaml.org,2002:int", _FLOAT}
_FLOAT_TEXT = re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)


_SAFE_LOADER: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""LibYAML's parser when PyYAML has it: the same node tree, lines and tags as the pure-Python
one (resolving stays in Python, with the resolvers below), ten times faster — ``validate``
reads an experiment's scene and robot models too, and the fuzz suite reads thousands."""


class Loader(_SAFE_LOADER):  # type: ignore[misc,valid-type]
    """PyYAML's safe loader, reading floats the way people write them.

    YAML 1.1's resolver takes ``1.0e+308`` for a number but ``1.0e308`` and ``1e5`` for
    strings, so a user's ``mass: 1e-3`` was "not a number". Every spec text (files and
    ``--set`` values) is composed with this loader.
    """

    yaml_implicit_resolvers = {
        first: [(tag, rx) for tag, rx in resolvers if tag != _FLOAT]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }


Loader.add_implicit_resolver(_FLOAT, _FLOAT_TEXT, list("-+0123456789."))


def _constructor() -> yaml.constructor.SafeConstructor:
    return yaml.constructor.SafeConstructor()


_YAML_EXPECTED = "expected YAML: `key: value` lines, lists as [a, b] or `- item` lines"


def compose(text: str, file: str) -> yaml.Node | None:
    """Parse YAML text into a node tree; syntax errors become :class:`SpecError`."""
    _check_brackets(text, file)
    try:
        node = yaml.compose(text, Loader=Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        raise SpecError(file, line, "", f"invalid YAML: {exc.problem} ({_YAML_EXPECTED})"
                        ) from None
    except yaml.YAMLError as exc:  # pragma: no cover - PyYAML always marks its errors
        raise SpecError(file, 1, "", f"invalid YAML: {exc} ({_YAML_EXPECTED})") from None
    except RecursionError:
        raise SpecError(file, 1, "", f"nested too deeply (expected at most {MAX_DEPTH} "
                        "levels)") from None
    if node is not None:
        _check_depth(node, file)
    return node


def _check_brackets(text: str, file: str) -> None:
    """Refuse ``[[[[…`` thousands deep before PyYAML's composer, which takes a minute on it."""
    depth, quote, line = 0, "", 1
    for i, char in enumerate(text):
        if char == "\n":
            line += 1
            if quote != '"':
                quote = ""
        elif quote:
            if char == quote:
                quote = ""
        elif char in "'\"":
            quote = char
        elif char == "#" and (i == 0 or text[i - 1] in " \t\n"):
            quote = "\n"  # a comment runs to the end of the line
        elif char in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                raise SpecError(file, line, "", f"nested too deeply (expected at most "
                                                f"{MAX_DEPTH} levels)")
        elif char in "]}":
            depth = max(depth - 1, 0)


def _check_depth(root: yaml.Node, file: str) -> None:
    """Refuse absurd nesting before any recursive walk of the tree can overflow the stack."""
    level = [root]
    for _ in range(MAX_DEPTH + 1):
        level = [c for n in level for c in _children(n)]
        if not level:
            return
    raise SpecError(file, level[0].start_mark.line + 1, "",
                    f"nested too deeply (expected at most {MAX_DEPTH} levels)")


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def read_text(path: str | Path) -> str:
    """A spec file's text; a file that cannot be read is a :class:`SpecError`."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SpecError(str(path), 0, "", f"cannot read file: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        line = path.read_bytes()[: exc.start].count(b"\n") + 1
        raise SpecError(
            str(path), line, "", f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at "
            f"offset {exc.start}; expected a UTF-8 YAML file)"
        ) from None


def load(cls: type[T], path: str | Path) -> tuple[T, Source]:
    """Read the YAML file at ``path`` into the dataclass ``cls``."""
    return loads(cls, read_text(path), str(path))


def loads(cls: type[T], text: str, file: str = "<string>") -> tuple[T, Source]:
    """Read YAML ``text`` into the dataclass ``cls``; ``file`` names it in errors."""
    node = compose(text, file)
    if node is None:
        raise SpecError(file, 1, "", f"empty file (expected a mapping for {cls.__name__})")
    reader = _Reader(file)
    value = reader.read(cls, node, ())
    return value, Source(file, reader.lines)


def from_node(cls: type[T], node: yaml.Node, file: str, path: KeyPath = ()) -> tuple[T, Source]:
    """Read an already-composed node (a part of a larger file) into ``cls``."""
    reader = _Reader(file)
    return reader.read(cls, node, path), Source(file, reader.lines)


def to_plain(value: Any) -> Any:
    """A spec dataclass as plain YAML-able data, every default filled in."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, tuple | list):
        return [to_plain(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    return value


def dump(value: Any) -> str:
    """A spec dataclass as YAML text (the resolved spec written with every run)."""
    return yaml.safe_dump(to_plain(value), sort_keys=False, default_flow_style=None)


_TYPE_NAMES = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}


def _describe(tp: Any) -> str:
    origin = get_origin(tp)
    if tp in _TYPE_NAMES:
        return _TYPE_NAMES[tp]
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(tp))
    if origin in (list, tuple):
        args = get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            return f"a list of {len(args)} values"
        return "a list"
    if origin in (dict, Mapping):
        return "a mapping"
    if dataclasses.is_dataclass(tp):
        return "a mapping"
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_describe(a) for a in get_args(tp) if a is not type(None))
    return getattr(tp, "__name__", str(tp))


class _Reader:
    """One pass over a node tree, collecting line numbers as it goes."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.lines: dict[KeyPath, int] = {}

    def fail(self, node: yaml.Node, path: KeyPath, message: str) -> SpecError:
        return SpecError(self.file, node.start_mark.line + 1, path, message)

    def read(self, tp: Any, node: yaml.Node, path: KeyPath) -> Any:
        self.lines.setdefault(path, node.start_mark.line + 1)
        if not isinstance(node, yaml.ScalarNode) and node.tag not in _PLAIN_TAGS:
            raise self.fail(node, path, f"YAML tags such as {node.tag!r} are not allowed "
                                        f"(expected {_describe(tp)})")
        origin = get_origin(tp)
        if tp is Any:
            return self._plain(node, path)
        if origin in (typing.Union, types.UnionType):
            return self._union(tp, node, path)
        if dataclasses.is_dataclass(tp):
            return self._dataclass(tp, node, path)
        if origin in (list, tuple):
            return self._sequence(tp, node, path)
        if origin in (dict, Mapping):
            return self._mapping(tp, node, path)
        if origin is Literal:
            value = self._scalar(node, path, tp)
            if value not in get_args(tp):
                close = difflib.get_close_matches(str(value), [str(a) for a in get_args(tp)], n=1)
                hint = f"did you mean {close[0]!r}? " if close else ""
                raise self.fail(node, path, f"{value!r} is not allowed ({hint}expected "
                                            f"{_describe(tp)})")
            return value
        if tp in (bool, int, float, str):
            return self._primitive(tp, node, path)
        raise TypeError(f"spec reader cannot read type {tp!r}")  # a bug in a spec class

    def _scalar(self, node: yaml.Node, path: KeyPath, tp: Any) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise self.fail(node, path, f"expected {_describe(tp)}, got a {_kind(node)}")
        return self._value(node, path, _describe(tp))

    def _value(self, node: yaml.ScalarNode, path: KeyPath, expected: str) -> Any:
        """A plain scalar: no tags but YAML's own, numbers finite and within bounds."""
        if node.tag not in _PLAIN_TAGS:
            raise self.fail(node, path, f"YAML tags such as {node.tag!r} are not allowed "
                                        f"(expected {expected})")
        try:
            value = _constructor().construct_object(node)
        except (ValueError, yaml.YAMLError):
            raise self.fail(node, path, f"{node.value!r} is not a {node.tag.rsplit(':', 1)[-1]} "
                                        f"(expected {expected})") from None
        if isinstance(value, float) and not (math.isfinite(value)
                                             and abs(value) <= MAX_MAGNITUDE):
            raise self.fail(node, path, f"expected a finite number of magnitude at most "
                                        f"{MAX_MAGNITUDE:g}, got {node.value}")
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
            raise self.fail(node, path, f"expected an integer of at most 63 bits (|n| <= "
                                        f"{MAX_INT}), got {node.value}")
        return value

    def _plain(self, node: yaml.Node, path: KeyPath) -> Any:
        """Free-form data (a module's ``config``, a task's ``params``), checked like the rest:
        no tags, finite bounded numbers, plain keys; its consumer checks names and ranges."""
        self.lines.setdefault(path, node.start_mark.line + 1)
        if not isinstance(node, yaml.ScalarNode) and node.tag not in _PLAIN_TAGS:
            raise self.fail(node, path, f"YAML tags such as {node.tag!r} are not allowed "
                                        "(expected a plain list or mapping)")
        if isinstance(node, yaml.SequenceNode):
            return [self._plain(n, (*path, i)) for i, n in enumerate(node.value)]
        if isinstance(node, yaml.MappingNode):
            out: dict[str, Any] = {}
            for key_node, value_node in self._pairs(node, path, dict):
                key = key_node.value
                self.lines[(*path, key)] = key_node.start_mark.line + 1
                out[key] = self._plain(value_node, (*path, key))
            return out
        assert isinstance(node, yaml.ScalarNode)
        return self._value(node, path, "a plain number, string, list or mapping")

    def _primitive(self, tp: type, node: yaml.Node, path: KeyPath) -> Any:
        if (tp is str and isinstance(node, yaml.ScalarNode) and node.tag in _NUMBER_TAGS
                and node.tag == Loader.resolve(Loader, yaml.ScalarNode, node.value, (True, False))):
            return node.value  # a name that looks like a number (no tag): keep it as written
        value = self._scalar(node, path, tp)
        if tp is float and isinstance(value, int) and not isinstance(value, bool):
            return float(value)
        if tp is str and isinstance(value, int | float) and not isinstance(value, bool):
            return str(value)
        if type(value) is not tp:
            raise self.fail(node, path, f"expected {_describe(tp)}, got {value!r}")
        if tp is float and value != value:  # NaN never makes sense in a spec
            raise self.fail(node, path, "expected a finite number, got nan")
        return value

    def _union(self, tp: Any, node: yaml.Node, path: KeyPath) -> Any:
        args = get_args(tp)
        if type(None) in args and isinstance(node, yaml.ScalarNode) and node.tag.endswith(":null"):
            return None
        errors: list[SpecError] = []
        for arg in args:
            if arg is type(None):
                continue
            trial = _Reader(self.file)  # a failed alternative must leave no lines behind
            try:
                value = trial.read(arg, node, path)
            except SpecError as exc:
                errors.append(exc)
                continue
            self.lines.update(trial.lines)
            return value
        if len(errors) == 1:
            raise errors[0]
        if isinstance(node, yaml.MappingNode):  # the one mapping alternative says what is wrong
            mappings = [e for a, e in zip([a for a in args if a is not type(None)], errors,
                                          strict=True) if _takes_mapping(a)]
            if len(mappings) == 1:  # inside it (an inline robot model's radius: -1)
                raise mappings[0]
        raise self.fail(node, path, f"expected {_describe(tp)}")

    def _sequence(self, tp: Any, node: yaml.Node, path: KeyPath) -> Any:
        args = get_args(tp)
        if not isinstance(node, yaml.SequenceNode):
            raise self.fail(node, path, f"expected {_describe(tp)}, got a {_kind(node)}")
        items = node.value
        if get_origin(tp) is tuple and args and args[-1] is not Ellipsis:
            if len(items) != len(args):
                raise self.fail(
                    node, path, f"expected a list of {len(args)} values, got {len(items)}"
                )
            return tuple(self.read(a, n, (*path, i)) for i, (a, n) in enumerate(zip(args, items)))
        item_tp = args[0] if args else Any
        values = [self.read(item_tp, n, (*path, i)) for i, n in enumerate(items)]
        return tuple(values) if get_origin(tp) is tuple else values

    def _mapping(self, tp: Any, node: yaml.Node, path: KeyPath) -> dict[str, Any]:
        args = get_args(tp)
        value_tp = args[1] if len(args) == 2 else Any
        out: dict[str, Any] = {}
        for key_node, value_node in self._pairs(node, path, tp):
            key = key_node.value
            self.lines[(*path, key)] = key_node.start_mark.line + 1
            out[key] = self.read(value_tp, value_node, (*path, key))
        return out

    def _pairs(self, node: yaml.Node, path: KeyPath, tp: Any) -> list[tuple[Any, Any]]:
        if not isinstance(node, yaml.MappingNode):
            raise self.fail(node, path, f"expected {_describe(tp)}, got a {_kind(node)}")
        seen: set[str] = set()
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise self.fail(key_node, path, "keys must be plain names")
            if key_node.value in seen:
                raise self.fail(key_node, (*path, key_node.value), "duplicate key")
            seen.add(key_node.value)
        return list(node.value)

    def _dataclass(self, cls: Any, node: yaml.Node, path: KeyPath) -> Any:
        hints = typing.get_type_hints(cls)
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        aliases = getattr(cls, "__spec_aliases__", {})
        kwargs: dict[str, Any] = {}
        for key_node, value_node in self._pairs(node, path, cls):
            key = key_node.value
            name = aliases.get(key, key)
            key_path = (*path, key)
            if name not in fields or name.startswith("_"):
                expected = ", ".join(k for k in (*aliases, *fields) if k not in aliases.values())
                raise self.fail(key_node, key_path, f"unknown key (expected one of: {expected})")
            self.lines[key_path] = key_node.start_mark.line + 1
            kwargs[name] = self.read(hints[name], value_node, key_path)
        for name, f in fields.items():
            if (
                name not in kwargs
                and f.default is dataclasses.MISSING
                and (f.default_factory is dataclasses.MISSING)
            ):
                key = next((k for k, v in aliases.items() if v == name), name)
                raise self.fail(
                    node, (*path, key), f"missing required key (expected {_describe(hints[name])})"
                )
        try:
            return cls(**kwargs)
        except SpecValueError as exc:
            key = next((k for k, v in aliases.items() if v == exc.field_name), exc.field_name)
            line = self.lines.get((*path, key), node.start_mark.line + 1)
            raise SpecError(self.file, line, (*path, key), str(exc)) from None


def _takes_mapping(tp: Any) -> bool:
    """Whether a YAML mapping is what type ``tp`` reads (a spec dataclass or a dict)."""
    return dataclasses.is_dataclass(tp) or get_origin(tp) in (dict, Mapping) or tp is dict


def _kind(node: yaml.Node) -> str:
    if isinstance(node, yaml.MappingNode):
        return "mapping"
    if isinstance(node, yaml.SequenceNode):
        return "list"
    return f"value {node.value!r}"
