"""The README runs top to bottom: every command in its ``sh`` blocks, in order, from a fresh
folder holding only what a clone has (``experiments/``, ``examples/``, the ``Makefile``).

Fast (in ``make test``): every command is one the tools accept as written — ``evosub`` lines
parse with the real argument parser, ``make`` names a Makefile target, ``python`` runs a file
of the repository — and every run folder a command reads was written by a command above it.
Slow (``-m slow``): all of them run, in a subprocess, on a smoke-test budget
(``EVOSUB_SMOKE=1``, :mod:`evosub.spec.smoke`: one generation per stage, 20-step trials), with
the few budgets written on the command line itself cut too (``--generations`` → 3,
``--episodes`` → 2); ``make run`` runs the Makefile's recipe, ``make test`` and the other
targets that only run this suite or benchmarks are left out. The README's ``python`` blocks run
too.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from evosub.cli import _parser

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MAKE_SKIPPED = {"test", "bench", "reference", "lint", "clean", "install"}
# The folder each command reads, by position: what must exist before it runs.
READS = {"replay": 1, "resume": 1, "assess": 1, "graph": 1, "export": 1, "plot": 1}
CUTS = [(re.compile(r"--generations \d+"), "--generations 3"),
        (re.compile(r"--episodes \d+"), "--episodes 2")]


def blocks(language: str) -> list[str]:
    """The README's fenced blocks of ``language``, in order."""
    return re.findall(rf"^```{language}\n(.*?)^```", README.read_text(), re.M | re.S)


def commands() -> list[str]:
    """Every command line of the ``sh`` blocks (comments and continuation comments dropped)."""
    out = []
    for block in blocks("sh"):
        for line in block.splitlines():
            line = line.split(" #")[0].strip()
            if line and not line.startswith("#"):
                out.append(line)
    return out


def make_recipe(target: str) -> list[str]:
    """The shell lines of a Makefile target, ``$(BIN)/`` dropped (the PATH has the venv)."""
    text = (ROOT / "Makefile").read_text().replace("\\\n", " ")
    match = re.search(rf"^{target}:.*\n((?:\t.*\n)+)", text, re.M)
    assert match, f"no target {target!r} in the Makefile"
    lines = [ln.strip().lstrip("@") for ln in match.group(1).splitlines()]
    return [re.sub(r"\s+", " ", ln.replace("$(BIN)/", "")) for ln in lines]


def written_folders(argv: list[str]) -> list[str]:
    """The run folders a command writes: ``--out`` of evolve/demo, ``runs/default`` of make
    run, a sweep's seed folders."""
    if argv[:2] == ["make", "run"]:
        return [f for line in make_recipe("run") for f in written_folders(shlex.split(line))]
    if argv[0] != "evosub" or "--out" not in argv:
        return []
    out = argv[argv.index("--out") + 1]
    return [out]


def test_every_readme_command_is_accepted_as_written_and_reads_only_what_is_made_above():
    lines = commands()
    assert len(lines) > 15 and any(line.startswith("make run") for line in lines)
    made: set[str] = set()
    targets = re.findall(r"^([a-z]+):", (ROOT / "Makefile").read_text(), re.M)
    for line in lines:
        argv = shlex.split(line)
        if argv[0] == "make":
            assert argv[1] in targets, line
        elif argv[0] == "python":
            assert (ROOT / argv[1]).is_file(), line
            made_needed = [a for a in argv[2:] if a.startswith("runs/")]
            assert set(made_needed) <= made, f"{line}: nothing above writes {made_needed}"
        else:
            assert argv[0] == "evosub", line
            try:
                args = _parser().parse_args(argv[1:])
            except SystemExit:
                pytest.fail(f"the README's {line!r} does not parse")
            if argv[1] in READS:
                target = argv[1 + READS[argv[1]]]
                if target.startswith("runs/"):
                    assert target in made, f"{line}: nothing above writes {target}"
            for path in (a for a in argv[2:] if a.endswith((".yaml", ".py"))):
                assert (ROOT / path).is_file(), f"{line}: no file {path}"
            del args
        made.update(written_folders(argv))


@pytest.mark.slow
def test_the_readme_runs_top_to_bottom(tmp_path):
    for folder in ("experiments", "examples"):
        shutil.copytree(ROOT / folder, tmp_path / folder)
    env = {**os.environ, "EVOSUB_SMOKE": "1",
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    script = []
    for line in commands():
        argv = shlex.split(line)
        if argv[0] == "make":
            if argv[1] in MAKE_SKIPPED:
                continue
            script += make_recipe(argv[1])
            continue
        for pattern, cut in CUTS:
            line = pattern.sub(cut, line)
        script.append(line)
    for k, code in enumerate(blocks("python")):
        (tmp_path / f"readme_{k}.py").write_text(code)
        script.append(f"python readme_{k}.py")
    for line in script:
        done = subprocess.run(line, shell=True, cwd=tmp_path, env=env, capture_output=True,
                              text=True, timeout=1200, executable="/bin/bash")
        assert done.returncode == 0, f"{line!r} failed ({done.returncode}):\n{done.stderr[-3000:]}"
        assert "Traceback" not in done.stderr, f"{line!r}:\n{done.stderr[-3000:]}"
    for expected in ("runs/default/champion.json", "runs/default/replay/episode.gif",
                     "runs/default/graph.png", "runs/collect/replay/trajectory.png",
                     "runs/r1/sweep.md", "runs/r1/seed-2/champion.json", "runs/r1/fitness.png",
                     "runs/pretrain/avoid.json", "controller.json", "collect.json",
                     "runs/tmaze/h2_sweep.png"):
        assert (tmp_path / expected).is_file(), expected
