"""Architecture files: every mistake is one FILE:LINE line and exit status 2."""

from __future__ import annotations

import pytest

from evosub.cli import main
from evosub.spec.experiment import stock_experiments

GOOD = """
name: tiny
world: recharge
episode: {steps: 20, control_dt: 0.3}
architecture:
  modules:
    - type: wander
    - type: avoid
    - type: recharge
  links:
    - {from: avoid, to: wander}
    - {from: recharge, to: avoid}
"""

CASES = {
    "unknown module": (
        GOOD.replace("type: wander", "type: wanderer"),
        6,
        "architecture.modules[0].type",
        "unknown module 'wanderer'",
    ),
    "missing channel": (
        GOOD.replace(
            "    - type: avoid\n", "    - type: avoid\n      activation: {inputs: [barrier]}\n"
        ),
        7,
        "architecture.modules[1]",
        "reads channel 'barrier'",
    ),
    "unknown link end": (
        GOOD.replace("{from: avoid, to: wander}", "{from: avoid, to: wonder}"),
        10,
        "architecture.links[0].to",
        "unknown module 'wonder'",
    ),
    "self link": (
        GOOD.replace("{from: avoid, to: wander}", "{from: avoid, to: avoid}"),
        10,
        "architecture.links[0].to",
        "cannot inhibit itself",
    ),
    "wrong gene count": (
        GOOD.replace(
            "    - type: wander\n", "    - type: wander\n      activation: {params: [1, 2]}\n"
        ),
        7,
        "architecture.modules[0].activation.params",
        "got 2 values (expected 10",
    ),
    "bad config": (
        GOOD.replace("    - type: wander\n", "    - type: wander\n      config: {sped: 0.3}\n"),
        7,
        "architecture.modules[0].config",
        "bad module config",
    ),
    "unknown world": (
        GOOD.replace("world: recharge", "world: recharg"),
        2,
        "world",
        "no stock scene",
    ),
    "unknown key": (
        GOOD.replace("name: tiny", "name: tiny\nauthor: me"),
        2,
        "author",
        "unknown key",
    ),
    "user class missing": (
        GOOD.replace("type: wander", "type: 'nowhere.mod:Thing'"),
        6,
        "architecture.modules[0].type",
        "nowhere",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_architecture_error_is_one_line_with_its_line_number(case, scene_file, capsys):
    text, line, key, words = CASES[case]
    path = scene_file(text, "arch.yaml")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"{path}:{line}: {key}: "), err[0]
    assert words in err[0]


def test_a_good_architecture_validates(scene_file, capsys):
    assert main(["validate", str(scene_file(GOOD, "arch.yaml"))]) == 0
    assert capsys.readouterr().out.strip() == "ok (experiment)"


@pytest.mark.parametrize("name", stock_experiments())
def test_shipped_experiments_validate(name, capsys):
    from evosub.spec.experiment import experiment_path

    assert main(["validate", str(experiment_path(name))]) == 0
