"""Malformed files through the real CLI: one line ``FILE:LINE: …``, exit 2, no traceback.

Every shipped scene, experiment and robot model is turned into malformed variants
(:mod:`fuzz_inputs`: keys dropped or added, types changed, NaN / infinity / huge / negative
numbers, YAML tags, bad encodings, truncation). Each variant is written to a file and given to
``evosub validate`` in a process of its own, as a user runs it; the answer must be ``ok`` (a
change that leaves a valid file) or a single stderr line pointing into the file, exit status 2,
within a time bound — and a variant that must be refused (NaN, a tag, an unknown key …) must be.

``make test`` runs a deterministic sample spread over every file and every kind of change; the
whole sweep (thousands of variants, :mod:`fuzz_sweep`) is ``-m slow``. A second check gives a
sample to ``evosub evolve`` and asserts that a refused file leaves no run folder behind.
"""

from __future__ import annotations

import json
import random
import re
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest
from fuzz_inputs import SHIPPED, Variant, all_variants, place
from fuzz_sweep import sweep

EVOSUB = [sys.executable, "-m", "evosub.cli"]
TIMEOUT = 60.0  # seconds per variant: validate takes ~1 s idle; a hang or a run is a failure
SAMPLE = 48  # variants in make test: ~2 per shipped file, every kind of change


def _kind(v: Variant) -> str:
    return re.sub(r" (at|in|for) .*", "", v.change.split(" at ")[0]).split(" ")[0]


def sample(variants: list[Variant], n: int) -> list[Variant]:
    """``n`` variants spread evenly over the files and the kinds of change, deterministic:
    each pick is from the (file, kind) group whose file and kind have been picked least."""
    rng = random.Random(16)
    groups: dict[tuple[str, str], list[Variant]] = defaultdict(list)
    for v in variants:
        groups[(v.source.name, _kind(v))].append(v)
    order = sorted(groups)
    rng.shuffle(order)
    rank = {k: i for i, k in enumerate(order)}
    files: dict[str, int] = defaultdict(int)
    kinds: dict[str, int] = defaultdict(int)
    out: list[Variant] = []
    while len(out) < n and order:
        key = min(order, key=lambda k: (files[k[0]] + kinds[k[1]], rank[k]))
        order.remove(key)
        files[key[0]] += 1
        kinds[key[1]] += 1
        out.append(rng.choice(groups[key]))
    return out


def check(variant: Variant, tmp: Path, command: tuple[str, ...] = ("validate",)) -> str:
    """Run the CLI on one variant; return ``"ok"`` or ``"refused"``, or fail saying why."""
    path = place(variant, tmp / "variant")
    done = subprocess.run([*EVOSUB, *command, str(path)], capture_output=True, timeout=TIMEOUT)
    err = done.stderr.decode("utf-8", "replace")
    where = f"{variant.id}: exit {done.returncode}, stderr {err!r}"
    assert "Traceback" not in err, where
    if done.returncode == 0:
        assert not variant.must_refuse, f"accepted, but must be refused: {where}"
        return "ok"
    lines = err.splitlines()
    assert done.returncode == 2 and len(lines) == 1, where
    assert re.match(re.escape(str(path)) + r"(:\d+)?: \S", lines[0]), where
    assert "expected" in lines[0], f"says nothing of what was expected: {where}"
    return "refused"


def test_the_variants_cover_every_shipped_file_and_kind_of_change():
    variants = all_variants()
    assert {v.source for v in variants} == set(SHIPPED) and len(SHIPPED) >= 20
    chosen = sample(variants, SAMPLE)
    assert len({v.source for v in chosen}) >= 20
    assert {_kind(v) for v in chosen} >= {"drop", "unknown", "tag", ".nan", ".inf", "1.0e308",
                                          "byte", "utf-16", "cut"}


@pytest.mark.parametrize("variant", sample(all_variants(), SAMPLE), ids=lambda v: v.id)
def test_a_malformed_file_is_refused_in_one_line(variant, tmp_path):
    check(variant, tmp_path)


ONCE_ACCEPTED = (  # taken as valid before: a number as a flag, keys nobody read
    "ctrnn_line:number for bool architecture.modules.0.config.generator.config.shared_motor",
    "plastic_corridor:number for bool architecture.modules.0.config.generator.config."
    "two_component",
    "esp_double_pole:unknown key in architecture.modules.0.config.generator.config.heads.0",
    "readapt_identify:unknown key in architecture.modules.2.pretrained",
)


@pytest.mark.parametrize("variant", [v for v in all_variants() if v.id in ONCE_ACCEPTED],
                         ids=lambda v: v.id)
def test_inputs_once_accepted_are_refused(variant, tmp_path):
    assert variant.must_refuse and check(variant, tmp_path) == "refused"


def test_the_once_accepted_inputs_are_still_variants():
    assert {v.id for v in all_variants()} >= set(ONCE_ACCEPTED)


@pytest.mark.parametrize("variant", [v for v in sample(all_variants(), 400)[SAMPLE::60]
                                     if v.must_refuse], ids=lambda v: v.id)
def test_a_refused_experiment_starts_no_run(variant, tmp_path):
    if "experiments" not in variant.source.parts:
        pytest.skip("only experiments are evolved")
    out = tmp_path / "run"
    path = place(variant, tmp_path / "variant")
    done = subprocess.run([*EVOSUB, "evolve", str(path), "--out", str(out)], capture_output=True,
                          timeout=TIMEOUT)
    err = done.stderr.decode("utf-8", "replace")
    assert done.returncode == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not out.exists()


@pytest.mark.slow
def test_every_variant_is_refused_in_one_line(tmp_path):
    """The whole sweep, each variant in a forked CLI process (:mod:`fuzz_sweep`: thousands of
    fresh interpreters take hours); prints how many variants were tried and how many answered
    as promised. ``fuzz_sweep.py --shard K/N`` runs a part of it from the command line."""
    log = tmp_path / "sweep.jsonl"
    counts = sweep(0, 1, log, tmp_path)
    broke = {k: n for k, n in counts.items() if k not in ("ok", "refused")}
    print(f"\n{sum(counts.values())} variants: {counts.get('refused', 0)} refused in one line, "
          f"{counts.get('ok', 0)} valid, {sum(broke.values())} broke the promise {broke}")
    failures = [line for line in log.read_text().splitlines()
                if json.loads(line)["outcome"] not in ("ok", "refused")]
    assert not failures, "\n".join(failures[:20])
