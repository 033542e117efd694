"""Errors about user input, and where in a file they point — stdlib only.

This is a leaf: every folder (robots, worlds, behaviours …) may import it without
loading the YAML reader, so a robot model or a scene can reject a bad value with the
field's name and let the reader (``evosub.spec``) turn that into ``FILE:LINE: key: …``.
"""

from __future__ import annotations

import inspect
import numbers
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

KeyPath = tuple[str | int, ...]


def format_key(path: KeyPath) -> str:
    """``("robots", 0, "pose")`` → ``robots[0].pose``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


class SpecError(Exception):
    """A bad input file: printed as ``FILE:LINE: key.path: message``.

    ``line`` 0 means the problem is not at a line of the file (a name given on the command
    line, a folder): it prints as ``FILE: message``.
    """

    def __init__(self, file: str, line: int, key: KeyPath | str, message: str) -> None:
        self.file = file
        self.line = line
        self.key = key if isinstance(key, str) else format_key(key)
        self.message = message
        super().__init__(str(self))

    def __str__(self) -> str:
        key = f" {self.key}:" if self.key else ""
        where = f"{self.file}:{self.line}:" if self.line > 0 else f"{self.file}:"
        return f"{where}{key} {self.message}"


class EvaluationsFailedError(RuntimeError):
    """Every evaluation of a generation raised (:mod:`evosub.run.failures`): a bug or an input
    the checks missed, printed by the CLI as one line with exit status 1."""


class SpecValueError(ValueError):
    """Raised by a spec dataclass's ``__post_init__`` to reject one field's value."""

    def __init__(self, field_name: str, message: str) -> None:
        self.field_name = field_name
        super().__init__(message)


@dataclass(frozen=True)
class Source:
    """Where a parsed spec came from: the file and the line of every key path."""

    file: str
    lines: Mapping[KeyPath, int] = field(default_factory=dict)

    def line(self, path: KeyPath) -> int:
        """The line of ``path``, or of its nearest ancestor the file spelled out."""
        for end in range(len(path), -1, -1):
            if path[:end] in self.lines:
                return self.lines[path[:end]]
        return 1

    def error(self, path: KeyPath, message: str) -> SpecError:
        """A :class:`SpecError` pointing at ``path`` in this file."""
        return SpecError(self.file, self.line(path), path, message)


MAX_COUNT = 10**7
"""The most of anything a spec counts (steps, generations, individuals, trials): beyond it a run
would not finish on any machine, so a bigger count is a typo."""


MAX_GENES = 10**6
"""The most genes a genome may have — raw genes, so each bit of a binary-coded parameter counts
one — and so the most parameters one behaviour generator may have. The stock experiments'
genomes have at most 650. A counted size is allowed up to :data:`MAX_COUNT`, and a network's
parameters grow with its square (``n_hidden: 10000`` gives a CTRNN 10^8), so this is what keeps
a size typed wrong from allocating gigabytes: a generator checks it before its constructor
allocates anything that scales with it (:class:`~evosub.behaviours.generators.Generator`), and a
run checks the whole genome and its memory before any population exists
(:mod:`evosub.run.footprint`). Fixed, not read from the machine: ``validate`` says the same of
a file everywhere (docs/evolution.md, "How big a run may be")."""


def check_gene_count(n_params: int, owner: str) -> None:
    """Raise ``ValueError`` unless ``owner`` (a generator) has at most :data:`MAX_GENES`
    parameters; called with the count computed from the config, before allocating by it."""
    if not 0 <= n_params <= MAX_GENES:
        raise ValueError(f"{owner} would have {n_params:,} parameters (expected at most "
                         f"{MAX_GENES:,} genes in a genome: a smaller network, such as fewer "
                         "n_hidden or narrower inputs)")


def check_counts(obj: object, names: tuple[str, ...], low: int = 1) -> None:
    """Each named field (``None`` allowed) is an integer from ``low`` to :data:`MAX_COUNT`."""
    for name in names:
        value = getattr(obj, name)
        if value is not None and not low <= value <= MAX_COUNT:
            raise bad_value(name, value, f"an integer from {low} to {MAX_COUNT}")


_ANNOTATED = {"bool": "true or false", "int": "an integer", "float": "a number"}


def check_keyword_types(func: Callable[..., Any], params: Mapping[str, Any], what: str) -> None:
    """Keywords annotated ``bool``, ``int`` or ``float`` (``| None`` allowed) hold one: a config
    handed to a constructor (``shared_motor: 7``, ``rate: lots``) is refused naming what belongs,
    not taken as truthy or failing later as ``could not convert string to float``.

    An ``int`` keyword is a count — hidden neurons, steps, a window, bits, a tournament's size —
    so it is also one from 0 to :data:`MAX_COUNT`: a constructor given ``n_hidden: -1`` builds
    without complaint, and the run then fails on every evaluation with a shape error. (A class
    whose integer may be negative annotates it otherwise and checks it itself.)

    Raises:
        TypeError: ``WHAT: NAME is VALUE (expected …)``, a value of the wrong type.
        ValueError: the same, an ``int`` below 0 or above :data:`MAX_COUNT`.
    """
    signature = inspect.signature(func).parameters
    for name, value in params.items():
        if name not in signature:
            continue
        hint = signature[name].annotation  # a string under `from __future__ import annotations`
        annotation = (hint.__name__ if isinstance(hint, type) else str(hint)).replace(" ", "")
        optional = annotation.endswith("|None")
        kind = annotation.removesuffix("|None")
        if kind not in _ANNOTATED or (optional and value is None):
            continue
        flag = isinstance(value, bool) or type(value).__name__ in ("bool", "bool_")  # numpy
        if kind == "bool":
            ok = flag
        elif kind == "int":
            ok = isinstance(value, numbers.Integral) and not flag
        else:
            ok = isinstance(value, numbers.Real) and not flag
        if not ok:
            raise TypeError(f"{what}: {name} is {value!r} (expected {_ANNOTATED[kind]})")
        if kind == "int" and not 0 <= value <= MAX_COUNT:
            raise ValueError(f"{what}: {name} is {value!r} (expected an integer from 0 to "
                             f"{MAX_COUNT})")


def bad_value(field_name: str, value: object, expected: str) -> SpecValueError:
    """The usual value error: ``got -1 (expected >= 1)`` — what was there and what belongs."""
    return SpecValueError(field_name, f"got {value} (expected {expected})")


def check_seed(spec: Any) -> None:
    """``spec.seed`` must be a non-negative integer: numpy's ``SeedSequence`` refuses others,
    and only when the first episode is seeded — after a run folder is made."""
    if spec.seed < 0:
        raise bad_value("seed", spec.seed, "an integer >= 0: numpy seeds are non-negative")
