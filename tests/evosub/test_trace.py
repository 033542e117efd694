"""`evosub replay --trace`: generators' internal state recorded, recomputed and drawn.

The CTRNN is evolved for one tiny generation (an experiment file cannot hand-set generator
genes, and all-zero genes give a network that never moves); its trace is checked against the
CTRNN equations applied to the recorded sensors. The plastic network runs from a file: with
all-zero genes every synapse follows the plain Hebb rule, so its strengths are recomputed from
the recorded activities and can only grow.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from evosub.arbitration import Controller
from evosub.behaviours import Generator, PerceptronGenerator
from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.behaviours.gen_esp import ESPGenerator
from evosub.behaviours.gen_plastic import PlasticGenerator, hebb_delta
from evosub.cli import main
from evosub.plots.trace import trace_png

ALWAYS_ACTIVE = "activation: {inputs: [battery], recurrent: false, params: [0, 5]}"

CTRNN_YAML = f"""\
name: ctrnn_trace
world: recharge
episode: {{steps: 20, control_dt: 0.5, seed: 2}}
architecture:
  modules:
    - type: module
      name: net
      config:
        generator: {{class: ctrnn, config: {{inputs: [ir, floor], n_hidden: 4}}}}
      {ALWAYS_ACTIVE}
task: {{name: phi}}
evolution:
  population: 4
  generations: 1
  trials: 1
  seed: 0
  genome: {{encoding: binary, bits: 5}}
stages:
  - {{name: s, modules: [net]}}
"""

PLASTIC_YAML = f"""\
name: plastic_trace
world: recharge
episode: {{steps: 60, control_dt: 0.5, seed: 3}}
architecture:
  modules:
    - type: module
      name: hebb
      config:
        generator: {{class: plastic, config: {{rates: [0.5, 0.5, 0.5, 0.5]}}}}
      {ALWAYS_ACTIVE}
"""


def table(path: Path, prefix: str) -> np.ndarray:
    """The columns of ``path`` starting with ``prefix``, in order, as ``(rows, n)``."""
    rows = list(csv.DictReader(path.open()))
    keys = [k for k in rows[0] if k.startswith(prefix)]
    return np.array([[float(r[k]) for k in keys] for r in rows])


def assert_png(path: Path) -> None:
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = mpimg.imread(path)
    assert image.ndim == 3 and min(image.shape[:2]) > 100 and image.std() > 0.01


def sigmoid(x: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-x))


@pytest.fixture(scope="module")
def ctrnn_run(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("ctrnn")
    (folder / "ctrnn.yaml").write_text(CTRNN_YAML)
    run = folder / "run"
    assert main(["evolve", str(folder / "ctrnn.yaml"), "--out", str(run)]) == 0
    return run


def test_ctrnn_trace_is_the_networks_state_step_by_step(ctrnn_run, tmp_path, capsys):
    out = tmp_path / "replay"
    assert main(["replay", str(ctrnn_run), "--steps", "30", "--trace", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for name in ("trace.csv", "trace_net.png"):
        assert f"wrote {out / name}" in printed
    header = next(csv.reader((out / "trace.csv").open()))
    assert header == ["step", "time", *[f"net.{q}.{i}" for q in ("state", "activation")
                                        for i in range(6)]]  # 4 hidden + 2 motors
    state, act = table(out / "trace.csv", "net.state."), table(out / "trace.csv", "net.activation.")
    assert state.shape == act.shape == (30, 6)
    assert np.all((act >= 0) & (act <= 1)) and act.std(axis=0).max() > 0.01  # it moves
    # Recompute each row from the previous one with the champion's genes and the sensors the
    # network read (the observation recorded one step earlier in episode.csv).
    champion = json.loads((ctrnn_run / "champion.json").read_text())
    gen = Controller.from_dict(champion["controller"]).modules[0].generator
    assert isinstance(gen, CTRNNGenerator)
    x = np.concatenate([table(out / "episode.csv", "ir."), table(out / "episode.csv", "floor")],
                       axis=1)
    tau, theta, w, w_in = gen.tau[0], gen.theta[0], gen.w[0], gen.w_in[0]
    a_prev = sigmoid(state[:-1] - theta)
    expected = state[:-1] + (gen.dt / tau) * (a_prev @ w.T + x[:-1] @ w_in.T - state[:-1])
    assert np.allclose(state[1:], expected, atol=1e-12)
    assert np.allclose(act, sigmoid(state - theta), atol=1e-12)
    assert_png(out / "trace_net.png")


def test_plastic_strengths_follow_the_hebb_rule_and_change(tmp_path, capsys):
    (tmp_path / "plastic.yaml").write_text(PLASTIC_YAML)
    out = tmp_path / "replay"
    assert main(["replay", str(tmp_path / "plastic.yaml"), "--trace", "--out", str(out)]) == 0
    assert f"wrote {out / 'trace_hebb.png'}" in capsys.readouterr().out
    gen = PlasticGenerator(rates=[0.5] * 4)  # the file's generator; zero genes: plain, rate 0.5
    w = table(out / "trace.csv", "hebb.weights.")
    y = table(out / "trace.csv", "hebb.outputs.")
    assert w.shape == (60, gen.n_syn) and y.shape == (60, gen.n_post)
    assert np.all((w >= 0) & (w <= 1)) and np.all((y >= 0) & (y <= 1))
    assert np.abs(w[-1] - w[0]).max() > 0.3  # learning during life, not a fixed network
    assert np.all(np.diff(w, axis=0) >= 0)  # the plain rule (1 − w)·x·y never weakens
    # Row t holds the strengths used in step t: row t−1's after one Hebbian update with the
    # activities of step t−1 (inputs seen then = the observation recorded at t−2).
    ir = table(out / "episode.csv", "ir.")
    h = gen.n_hidden
    pre_hidden = np.concatenate([ir[:-2], y[:-2, :h]], axis=1)  # inputs, previous hidden
    pre_motor = np.concatenate([ir[:-2], y[1:-1, :h]], axis=1)  # inputs, this step's hidden
    pre = np.concatenate(
        [np.repeat(pre_hidden[:, None], h, 1), np.repeat(pre_motor[:, None], 2, 1)], axis=1
    )[:, gen.present]
    post = np.repeat(y[1:-1, :, None], gen.n_pre, axis=2)[:, gen.present]
    rule = np.broadcast_to(gen.rule[0], pre.shape)
    expected = np.clip(w[1:-1] + gen.rate[0] * hebb_delta(rule, w[1:-1], pre, post), 0, 1)
    assert np.allclose(w[2:], expected, atol=1e-12)
    assert_png(out / "trace_hebb.png")


def test_tracing_does_not_change_the_episode(tmp_path):
    (tmp_path / "plastic.yaml").write_text(PLASTIC_YAML)  # stochastic: random initial strengths
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["replay", str(tmp_path / "plastic.yaml"), "--steps", "25", "--out", str(a)]) == 0
    assert main(["replay", str(tmp_path / "plastic.yaml"), "--steps", "25", "--out", str(b),
                 "--trace"]) == 0
    assert (a / "episode.csv").read_text() == (b / "episode.csv").read_text()
    assert not list(a.glob("trace*")) and (b / "trace.csv").exists()


def test_nothing_to_trace_says_so_and_writes_no_trace_files(tmp_path, capsys):
    out = tmp_path / "replay"
    assert main(["replay", "recharge", "--steps", "5", "--trace", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "--trace: no module has a generator with internal state" in captured.err
    assert "wander (StraightGenerator)" in captured.err and "Traceback" not in captured.err
    wrote = [line for line in captured.out.splitlines() if "wrote" in line]
    assert len(wrote) == 3 and not any(Path(line.split()[-1]).name.startswith("trace")
                                       for line in wrote)
    assert (out / "episode.csv").exists() and not list(out.glob("trace*"))


@pytest.mark.parametrize("make", [
    lambda: CTRNNGenerator(inputs=["ir"], n_hidden=2),
    lambda: PlasticGenerator(),
    lambda: ESPGenerator(inputs=["ir"], n_hidden=2),
    lambda: PerceptronGenerator(recurrent=True),
], ids=["ctrnn", "plastic", "esp", "perceptron"])
def test_flat_generators_trace_batch_first_copies(make):
    gen = make()
    rng = np.random.default_rng(0)
    gen.set_params(rng.uniform(-1, 1, (3, gen.n_params)))
    gen.reset(3, [np.random.default_rng(i) for i in range(3)])
    out = gen({"ir": rng.uniform(0, 1, (3, 8))}, np.ones(3, dtype=bool))
    traced = gen.trace()
    assert traced and all(v.ndim == 2 and v.shape[0] == 3 for v in traced.values())
    before = {k: v.copy() for k, v in traced.items()}
    for v in traced.values():
        v += 100.0  # the recorder keeps these rows: the generator must not share them
    assert all(np.array_equal(gen.trace()[k], before[k]) for k in before)
    if isinstance(gen, PerceptronGenerator):  # its outputs are the commands it just gave
        assert np.array_equal(before["outputs"], out.commands["wheels"])


def test_base_generator_has_nothing_to_trace():
    assert Generator().trace() == {}


def test_trace_png_refuses_an_empty_figure_and_adds_the_floor_panel(tmp_path):
    gen = CTRNNGenerator(inputs=["ir"], n_hidden=2)
    with pytest.raises(ValueError, match="nothing to plot"):
        trace_png(tmp_path / "empty.png", gen, {}, 0.5)
    assert not (tmp_path / "empty.png").exists()
    act = np.random.default_rng(1).uniform(0, 1, (40, 4))
    plain = trace_png(tmp_path / "plain.png", gen, {"activation": act}, 0.5)
    floored = trace_png(tmp_path / "floor.png", gen, {"activation": act}, 0.5,
                        floor=(np.arange(40) > 20).astype(float))
    assert mpimg.imread(floored).shape[0] > mpimg.imread(plain).shape[0]


def test_synapses_are_grouped_by_the_neuron_they_feed():
    from evosub.plots.trace import synapse_groups, synapse_labels
    from evosub.spec.experiment import load_experiment

    generator = load_experiment("plastic_corridor").make_controller().modules[0].generator
    labels = synapse_labels(generator, generator.n_syn)
    groups = synapse_groups(labels)
    assert list(groups) == ["H0", "M0", "M1"] and [len(g) for g in groups.values()] == [9, 9, 9]
    assert all(labels[k].endswith(f"→{post}") for post, rows in groups.items() for k in rows)
    assert synapse_groups(["s00", "s01"]) == {"all": [0, 1]}
