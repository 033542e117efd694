"""What the fuzz sweep's evolve pass found (``fuzz_sweep.py --may-accept --evolve``): variants
``validate`` accepted and ``evosub evolve`` then failed on. Each is now refused by the one
validation pass before any work — one line ``FILE:LINE: …``, exit 2, no run folder — and is
tested here as a user meets it: the real CLI in a subprocess, on the very variant the sweep made.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from fuzz_inputs import all_variants, place

EVOSUB = [sys.executable, "-m", "evosub.cli"]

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


def test_a_network_too_large_for_memory_is_one_line_not_a_traceback(tmp_path):
    """``n_hidden: 10000000`` is a count in range, and the CTRNN's constructor then asked numpy
    for 728 TiB: validate ended in ``_ArrayMemoryError``'s traceback (found by the fuzz helper,
    by hand)."""
    variant = next(v for v in all_variants()
                   if v.id == "ctrnn_line:-1 at architecture.modules.0.config.generator.config"
                             ".n_hidden")
    path = place(variant, tmp_path / "variant")
    text = path.read_text()
    path.write_text(text.replace("n_hidden: -1", "n_hidden: 10000000"))
    assert "n_hidden: 10000000" in path.read_text()
    assert "do not fit in memory: Unable to allocate" in _refused(path, tmp_path / "run",
                                                                  "validate")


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
