"""What the fuzz sweep's evolve pass found (``fuzz_sweep.py --may-accept --evolve``): variants
``validate`` accepted and ``evosub evolve`` then failed on. Each is now refused by the one
validation pass before any work — one line ``FILE:LINE: …``, exit 2, no run folder — and is
tested here as a user meets it: the real CLI in a subprocess, on the very variant the sweep made.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from fuzz_inputs import ROOT, all_variants, place

from evosub.errors import MAX_GENES

EVOSUB = [sys.executable, "-m", "evosub.cli"]
HERE = Path(__file__).resolve().parent
EXPERIMENTS = ROOT / "experiments"

NEGATIVE_COUNTS = {  # variant id: what the one line must say
    # shard 9/40: every evaluation failed, "operands could not be broadcast (80,0,7) (80,1,8)"
    "plastic_corridor:-1 at architecture.modules.0.config.generator.config.n_hidden":
        "generator plastic: n_hidden is -1 (expected an integer from 0 to",
    # shard 10/40: every evaluation failed, "command 'wheels' has shape (300, 0)"
    "ctrnn_line:-1 at architecture.modules.0.config.generator.config.n_hidden":
        "generator ctrnn: n_hidden is -1 (expected an integer from 0 to",
}


def _refused(path, out, command: str) -> str:
    env = {**os.environ, "EVOSUB_SMOKE": "1"}  # should the check go, the run stays short
    argv = [*EVOSUB, command, str(path)] + (["--out", str(out)] if command == "evolve" else [])
    done = subprocess.run(argv, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 2, (done.returncode, done.stderr[-2000:])
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    assert done.stderr.startswith(f"{path}:"), done.stderr
    return done.stderr


@pytest.mark.parametrize("variant_id", sorted(NEGATIVE_COUNTS))
def test_a_negative_count_in_a_generator_config_is_refused_before_any_run(variant_id, tmp_path):
    """A generator built with ``n_hidden: -1`` raised nothing; every evaluation then failed on
    an array of width -1 + 2. An ``int`` keyword of a config is a count, 0 or more."""
    variant = next(v for v in all_variants() if v.id == variant_id)
    path = place(variant, tmp_path / "variant")
    out = tmp_path / "run"
    for command in ("validate", "evolve"):
        assert NEGATIVE_COUNTS[variant_id] in _refused(path, out, command)
    assert not out.exists()


def _resized(tmp_path, stock: str, old: str, new: str):
    """A copy of stock experiment ``stock`` with ``old`` (once in it) written as ``new``."""
    text = (EXPERIMENTS / f"{stock}.yaml").read_text()
    assert text.count(old) == 1, (stock, old)
    path = tmp_path / f"{stock}-{new.split(':')[-1].strip()}.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_a_generator_too_large_is_refused_before_it_allocates(tmp_path):
    """``n_hidden: 10000`` passed validate and ``evolve`` then ran out of memory (a CTRNN of
    10^8 weights per batch entry); 10^7 was caught only as numpy's MemoryError. The generator
    now counts its parameters before allocating, against MAX_GENES, at the module's config."""
    path = _resized(tmp_path, "ctrnn_line", "n_hidden: 4", "n_hidden: 10000")
    line = _refused(path, tmp_path / "run", "evolve")
    assert ": architecture.modules[0].config: bad value: CTRNNGenerator would have " in line
    assert f"parameters (expected at most {MAX_GENES:,} genes in a genome" in line
    assert not (tmp_path / "run").exists()


# file, the text changed in it, the key the one line must name, what it must say
TOO_BIG = [
    # a plastic network counted its synapses by allocating their (post, pre) matrix first
    ("plastic_corridor", "n_hidden: 1", "n_hidden: 10000000",
     "architecture.modules[0].config", "PlasticGenerator would have"),
    # each generator in range, the genome and its population not: the larger side's key
    ("ctrnn_line", "n_hidden: 4", "n_hidden: 300", "evolution.batch", "100 genomes of 465,045"),
    ("recharge", "population: 80", "population: 300000", "evolution.population",
     "300,000 genomes of 340 genes"),
    ("esp_avoid", "population: 51 ", "population: 500000 ", "evolution.esp.population",
     "genomes of 136 genes"),
    ("esp_fleet_avoid", "population: 51 ", "population: 2000000 ", "esp.population",
     "for each of 8 robots"),
]


def test_a_run_whose_gene_arrays_exceed_the_limit_is_refused_before_any_run(tmp_path):
    """Population × episodes × genome, and a batch's decoded genes, against MEMORY_LIMIT —
    ``validate`` and ``evolve`` alike, at the key of the larger side, no run folder. One
    process answers them all, each ``evosub`` command in a fork with its real fd 2."""
    paths = [_resized(tmp_path, stock, old, new) for stock, old, new, _, _ in TOO_BIG]
    argvs = [["validate", str(p)] for p in paths]
    # evolve makes the same check (check_runnable): the first file and the fleet, whose evolve
    # takes a path of its own, show it does, at less than the cost of all five
    evolved = [0, len(paths) - 1]
    argvs += [["evolve", str(paths[i]), "--out", str(tmp_path / f"run{i}"), "-q"]
              for i in evolved]
    script = ("import json, sys; sys.path.insert(0, sys.argv[1]); from fuzz_sweep import answer; "
              "import evosub.commands.runs; "  # what evolve loads, once, before the forks
              "got = [answer(a) for a in json.loads(sys.argv[2])]; "
              "print(json.dumps([(x.code, x.stderr) for x in got]))")
    env = {**os.environ, "EVOSUB_SMOKE": "1"}
    done = subprocess.run([sys.executable, "-c", script, str(HERE), json.dumps(argvs)],
                          capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    answers = json.loads(done.stdout)
    for k, (code, stderr) in enumerate(answers):
        i = k if k < len(paths) else evolved[k - len(paths)]
        path, (_, _, _, key, says) = paths[i], TOO_BIG[i]
        assert code == 2 and stderr.count("\n") == 1, (argvs[k], code, stderr)
        assert stderr.startswith(f"{path}:") and f": {key}: bad value: " in stderr, stderr
        assert says in stderr and "(expected at most" in stderr, stderr
    assert not any((tmp_path / f"run{i}").exists() for i in range(len(paths)))


def test_a_stage_whose_task_needs_a_gripper_its_world_lacks_is_refused_before_any_run(tmp_path):
    """Shard 29/40: ``collect`` without stage 1's ``task`` ran the file's collect task in the
    recharge world (no gripper), and every evaluation failed on ``KeyError: 'holding'``."""
    variant = next(v for v in all_variants() if v.id == "collect:drop stages.0.task")
    path = place(variant, tmp_path / "variant")
    out = tmp_path / "run"
    for command in ("validate", "evolve"):
        line = _refused(path, out, command)
        assert ": stages[0].world: task 'collect' scores objects grasped and released" in line
        assert "world 'recharge' has no robot with a gripper" in line
    assert not out.exists()
