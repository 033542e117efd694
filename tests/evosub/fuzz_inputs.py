"""Malformed variants of every shipped scene, experiment and robot model, derived automatically.

Each :class:`Variant` is one change to one file — a key dropped, an unknown key added, a value
of the wrong type, NaN / infinity / a huge or negative number, a YAML tag, bytes that are not
UTF-8, the file cut short — and says whether the CLI *must* refuse it (``must_refuse``) or may
accept it (dropping an optional key, a negative position, a file cut at a line end can still be
a valid file). Either way the CLI must answer ``ok`` or one line ``FILE:LINE: …``, exit 2.

The variants are a pure function of the shipped files, so a sample of them is deterministic.
"""

from __future__ import annotations

import copy
import functools
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted([*ROOT.glob("experiments/*.yaml"), *ROOT.glob("worlds/scenes/*.yaml"),
                  *ROOT.glob("robots/models/*.yaml")])

# value (as YAML text), must it be refused wherever a number stands
NUMBERS = [(".nan", True), (".inf", True), ("-.inf", True), ("1.0e308", True),
           ("99999999999999999999999", True), ("-1", False), ("0", False)]
TAGS = ["!!python/name:os.system", "!custom 1", "!!float big", "!!python/object/apply:os.getcwd []"]


@dataclass(frozen=True)
class Variant:
    """One malformed file: its bytes, what was changed, and whether it must be refused."""

    source: Path
    change: str
    make: Callable[[], bytes]  # rendered only when a test uses the variant: listing is cheap
    must_refuse: bool

    @property
    def data(self) -> bytes:
        return self.make()

    @property
    def id(self) -> str:
        return f"{self.source.stem}:{self.change}"


def _paths(tree: Any, prefix: tuple = ()) -> Iterator[tuple[tuple, Any]]:
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield (*prefix, key), value
            yield from _paths(value, (*prefix, key))
    elif isinstance(tree, list):
        for i, value in enumerate(tree[:3]):  # a few items of a long list say enough
            yield (*prefix, i), value
            yield from _paths(value, (*prefix, i))


def _set(tree: Any, path: tuple, value: Any) -> Any:
    out = copy.deepcopy(tree)
    node = out
    for part in path[:-1]:
        node = node[part]
    if value is _DROP:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return out


_DROP = object()


class _Raw(str):
    """A scalar written into the YAML text as it is (``.nan``, a tag, ``1.0e308``)."""


def _dump(tree: Any) -> bytes:
    marker = "RAW\u2063"
    raws: list[str] = []

    def swap(node: Any) -> Any:
        if isinstance(node, _Raw):
            raws.append(str(node))
            return f"{marker}{len(raws) - 1}"
        if isinstance(node, dict):
            return {k: swap(v) for k, v in node.items()}
        if isinstance(node, list):
            return [swap(v) for v in node]
        return node

    text = yaml.safe_dump(swap(tree), sort_keys=False, allow_unicode=True)
    for i, raw in enumerate(raws):
        text = text.replace(f"'{marker}{i}'", raw).replace(f"{marker}{i}", raw)
    return text.encode()


def variants(path: Path) -> list[Variant]:
    """Every malformed variant of one shipped file."""
    raw = path.read_bytes()
    tree = yaml.safe_load(raw)
    out: list[Variant] = []

    def add(change: str, data: Callable[[], bytes] | bytes, must_refuse: bool) -> None:
        make = data if callable(data) else (lambda: data)
        out.append(Variant(path, change, make, must_refuse))

    def edited(key_path: tuple, value: Any) -> Callable[[], bytes]:
        return lambda: _dump(_set(tree, key_path, value))

    for key_path, value in _paths(tree):
        where = ".".join(map(str, key_path))
        if key_path[-1] == "description":
            continue
        if isinstance(key_path[-1], str):
            add(f"drop {where}", edited(key_path, _DROP), False)
        if isinstance(value, dict):
            # a mapping of channel names to widths may declare one nobody reads
            add(f"unknown key in {where}", edited(key_path, {**value, "zq_unknown": 1}),
                key_path[-1] != "channel_widths")
            add(f"list for mapping {where}", edited(key_path, [1, 2]), True)
        elif isinstance(value, list):
            add(f"mapping for list {where}", edited(key_path, {"a": 1}), False)
            add(f"text for list {where}", edited(key_path, "zq text"), False)
        elif isinstance(value, bool):
            add(f"number for bool {where}", edited(key_path, 7), True)
        elif isinstance(value, int | float):
            for text, refuse in NUMBERS:
                add(f"{text} at {where}", edited(key_path, _Raw(text)), refuse)
            add(f"text for number {where}", edited(key_path, "lots"), True)
            add(f"mapping for number {where}", edited(key_path, {"a": 1}), True)
            add(f"tag at {where}", edited(key_path, _Raw(TAGS[len(out) % 4])), True)
        elif isinstance(value, str):
            add(f"mapping for text {where}", edited(key_path, {"a": 1}), False)
            add(f"tag at {where}", edited(key_path, _Raw(TAGS[len(out) % 4])), True)
    add("unknown top-level key", raw + b"\nzq_unknown: 1\n", True)
    for tag in TAGS:
        add(f"top-level {tag}", raw + f"\nzq_tagged: {tag}\n".encode(), True)
    add("latin-1 byte", raw.replace(b"name:", b"name\xe9:", 1), True)
    add("byte 0xff", raw[: len(raw) // 2] + b"\xff" + raw[len(raw) // 2:], True)
    add("utf-16", raw.decode().encode("utf-16"), True)
    add("empty", b"", True)
    add("a list at the top", b"- 1\n- 2\n", True)
    for fraction in (0.13, 0.37, 0.61, 0.89):
        add(f"cut at {fraction}", raw[: int(len(raw) * fraction)], False)
    add("deep nesting", b"name: " + b"[" * 5000 + b"]" * 5000 + b"\n", True)
    return out


def place(variant: Variant, folder: Path) -> Path:
    """Write ``variant`` into the new folder ``folder``, beside links to its source's sibling
    YAML files, and return its path: a relative reference (a study's ``experiment:
    coverage.yaml``) finds the shipped file, as it does from the shipped folder — never another
    variant written before it."""
    folder.mkdir(parents=True)
    for sibling in variant.source.parent.iterdir():
        if sibling.suffix in (".yaml", ".yml") and sibling != variant.source:
            (folder / sibling.name).symlink_to(sibling)
    path = folder / variant.source.name
    path.write_bytes(variant.data)
    return path


@functools.cache
def all_variants() -> tuple[Variant, ...]:
    return tuple(v for path in SHIPPED for v in variants(path))
