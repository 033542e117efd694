"""Issue 16's red-team inputs, one by one: values the fuzz variants (fuzz_inputs: NaN, infinity,
huge, -1, 0 at every number) do not make — a probability of 2.0, a tournament larger than the
population, a light outside the arena, two robots on one spot, a malformed ``--set``, bytes
that are not UTF-8 in a run folder's files — each
refused by the one validation pass before any work: one stderr line ``FILE:LINE: key: …
(expected …)``, exit 2, no run folder. One process answers them all, each command in a fork of
it with its real fd 2 (fuzz_sweep.answer), so the whole table costs one interpreter start."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from fuzz_inputs import ROOT

HERE = Path(__file__).resolve().parent
E, S = "experiments", "worlds/scenes"

# file, text in it, what replaces it, the key (and words) the one line must name
FILES = [
    (E, "recharge", "rate: 0.01", "rate: 2.0", "evolution.mutations: "),
    (E, "recharge", "rate: 0.01", "rate: -0.5", "evolution.mutations: "),
    (E, "recharge", "rate: 0.01", "rate: lots", "evolution.mutations: "),
    (E, "recharge", "selection: roulette",
     "selection: tournament\n  selection_params: {size: 81}", "evolution.selection_params: "),
    (E, "recharge", "selection: roulette",
     "selection: truncation\n  selection_params: {k: 100, copies: 1}",
     "evolution.selection_params: "),
    (E, "coverage", "mutations: [{kind: uniform_replacement, rate: 0.1, per: individual}]",
     "mutations: [{kind: gaussian, rate: 0.1, sigma: -1}]", "evolution.mutations: "),
    (E, "recharge", "population: 80", "population: 1e15", "evolution.population: "),
    (E, "readapt_identify", "weights: [-0.7102", "weights: [.nan",
     "architecture.modules[2].pretrained.weights[0]: "),
    (E, "recharge", "config: {speed: 0.8}", "config: {speed: .nan}",
     "architecture.modules[0].config.speed: "),
    (E, "recharge", "- type: wander", "- type: ':Wander'", "architecture.modules[0].type: "),
    (E, "ctrnn_line", "class: ctrnn", "class: nosuch", "architecture.modules[0].config: "),
    (E, "ctrnn_line", "          class: ctrnn\n", "", "architecture.modules[0].config: "),
    # evolve exited 0 with an all-NaN champion: a 6-input network on 3 pole readings
    (E, "esp_double_pole", "velocities: true", "velocities: false",
     "architecture.modules[0]: module 'brain' assumes channel 'pole' has width 6"),
    (S, "recharge", "size: [0.60, 0.45]", "size: [1e308, 0.45]", "arena.size[0]: "),
    (S, "recharge", "position: [0.22, 0.145, 0.04]", "position: [5.0, 0.145, 0.04]",
     "lights[0].position: "),
    (S, "recharge", "pose: [-0.15, -0.05, 0]", "pose: [3.0, -0.05, 0]", "robots[0].pose: "),
    (S, "recharge", "position: [0.22, 0.145]\n", "position: [4.0, 0.145]\n",
     "zones[0].position: "),
    (S, "collect", "{position: [0.0, 0.10]", "{position: [-0.15, 0.12]",
     "objects[1].position: overlaps objects[0]"),
    (S, "predator_prey", "pose: [-0.1175, 0.0, 0]", "pose: [0.1175, 0.0, 0]",
     "robots[1].pose: overlaps robots[0]"),
    (S, "recharge", "control_dt: 0.1", "control_dt: 0.07", "physics_dt: "),
]

# command-line values: argv after `evosub`, what the one line must start with
FLAGS = [
    (["evolve", "recharge", "--set", "episode.seed=-5"], "--set episode.seed=-5: episode.seed: "),
    (["evolve", "recharge", "--set", "episode.steps=1e20"], "--set episode.steps=1e20: "),
    (["evolve", "recharge", "--set", "evolution=5"], "--set evolution=5: evolution: "),
    (["evolve", "recharge", "--set", "evolution.population=[1,"],
     "--set evolution.population=[1,: "),
    (["evolve", "recharge", "--workers", "-1"], "evosub evolve: argument --workers: "),
    (["replay", "recharge", "--seed", "-1"], "evosub replay: argument --seed: "),
]


def test_red_team_inputs_are_refused_in_one_line_before_any_work(tmp_path):
    paths = []
    for folder, stock, old, new, _ in FILES:
        text = (ROOT / folder / f"{stock}.yaml").read_text()
        assert text.count(old) == 1, (stock, old)
        path = tmp_path / f"v{len(paths)}" / f"{stock}.yaml"
        path.parent.mkdir()
        path.write_text(text.replace(old, new))
        paths.append(path)
    out = tmp_path / "run"
    argvs = [["validate", str(p)] for p in paths]
    argvs += [[*argv, "--out", str(out)] if argv[0] != "validate" else argv for argv, _ in FLAGS]
    bad = tmp_path / "bytes"  # not UTF-8: a run folder's spec.yaml, a metrics.csv
    bad.mkdir()
    (bad / "spec.yaml").write_bytes(b"name: r\xe9\n")
    (tmp_path / "metrics").mkdir()
    (tmp_path / "metrics" / "metrics.csv").write_bytes(b"generation,best\n0,\xff\n")
    argvs += [["resume", str(bad)], ["plot", str(tmp_path / "metrics")]]
    script = ("import json, sys; sys.path.insert(0, sys.argv[1]); from fuzz_sweep import answer; "
              "import evosub.commands.runs; "  # what evolve loads, once, before the forks
              "got = [answer(a) for a in json.loads(sys.argv[2])]; "
              "print(json.dumps([(x.code, x.stderr) for x in got]))")
    env = {**os.environ, "EVOSUB_SMOKE": "1"}  # should a check go, a run stays short
    done = subprocess.run([sys.executable, "-c", script, str(HERE), json.dumps(argvs)],
                          capture_output=True, text=True, timeout=900, env=env)
    assert done.returncode == 0, done.stderr[-2000:]
    wants = [f"{p}:" for p in paths]
    wants += [start for _, start in FLAGS]
    wants += [f"{bad / 'spec.yaml'}:1: not UTF-8", f"{tmp_path / 'metrics' / 'metrics.csv'}: "]
    keys = [key for *_, key in FILES] + [""] * (len(FLAGS) + 2)
    for argv, (code, stderr), want, key in zip(argvs, json.loads(done.stdout), wants, keys,
                                                 strict=True):
        assert code == 2 and stderr.count("\n") == 1, (argv, code, stderr)
        assert "Traceback" not in stderr and "expected" in stderr, (argv, stderr)
        assert stderr.startswith(want) and f": {key}" in stderr, (argv, want, key, stderr)
    assert not out.exists()
