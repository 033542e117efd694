"""The task/evolution/stages sections: defaults, line-numbered errors, --set overrides."""

from __future__ import annotations

import textwrap

import pytest

from evosub.commands.runs import prepare_experiment
from evosub.spec.experiment import ExperimentSpec, load_experiment
from evosub.spec.overrides import OverrideError, load_with_overrides
from evosub.spec.reader import SpecError, dump, loads

BASE = """\
name: tiny
world: recharge
architecture:
  modules:
    - type: wander
    - type: avoid
"""


def _write(tmp_path, extra: str):
    path = tmp_path / "exp.yaml"
    path.write_text(BASE + textwrap.dedent(extra))
    return path


def test_defaults_resolve_to_one_stage_of_every_module(tmp_path):
    spec = load_experiment(_write(tmp_path, "")).spec
    (stage,) = spec.stages
    assert (stage.name, stage.modules, stage.world, stage.generations) == (
        "tiny", ("wander", "avoid"), "recharge", 20)
    assert stage.task.name == "phi" and spec.evolution.population == 80
    assert spec.evolution.mutations == ({"kind": "bit_flip", "rate": 0.01},)
    # the resolved spec round-trips through YAML unchanged (it is what resume reads)
    again, _ = loads(ExperimentSpec, dump(spec), "spec.yaml")
    assert again == spec


@pytest.mark.parametrize(
    ("extra", "line", "message"),
    [
        ("stages:\n  - {name: a, modules: [wander, nope]}\n", 8, "stages[0].modules[1]: unknown "
         "module 'nope' (expected one of: wander, avoid)"),
        ("stages:\n  - {name: a, modules: [wander, avoi]}\n", 8, "stages[0].modules[1]: unknown "
         "module 'avoi' (did you mean 'avoid'? expected one of: wander, avoid)"),
        ("evolution:\n  aggregate: worse\n", 8, "evolution.aggregate: 'worse' is not allowed "
         "(did you mean 'worst'? expected one of 'mean', 'worst', 'sum')"),
        ("stages:\n  - {name: a, modules: [wander]}\n", 7, "no stage adds module(s) avoid"),
        ("stages:\n  - {name: a, modules: [wander]}\n  - {name: b, modules: [avoid, wander]}\n",
         9, "stages[1].modules[1]: module 'wander' is already added by stage 'a'"),
        ("task: {name: collect, params: {grasp: 1}}\n", 7,
         "task.params: task 'collect' has no parameter(s) grasp"),
        ("evolution:\n  selection: lottery\n", 8, "evolution.selection: unknown selection"),
        ("evolution:\n  mutations: [{kind: bit_flip, rate: 0.1, sigma: 2}]\n", 8,
         "evolution.mutations: mutation #0 (bit_flip): unknown parameter(s) ['sigma']"),
        ("evolution:\n  genome: {encoding: gray, bits: 40}\n", 8,
         "evolution.genome.bits: got 40 (expected an integer from 1 to 32)"),
        ("stages:\n  - {name: a, modules: [wander, avoid], world: nowhere}\n", 8,
         "stages[0].world: no stock scene"),
    ],
)
def test_bad_sections_are_reported_at_their_line(tmp_path, extra, line, message):
    path = _write(tmp_path, extra)
    with pytest.raises(SpecError) as info:
        load_experiment(path)
    assert str(info.value).startswith(f"{path}:{line}:")
    assert message in str(info.value)


def test_overrides_pick_list_items_by_index_or_name_and_reach_free_form_mappings(tmp_path):
    path = _write(tmp_path, "stages:\n  - {name: a, modules: [wander]}\n"
                            "  - {name: b, modules: [avoid]}\n")
    spec, _ = load_with_overrides(ExperimentSpec, path, [
        "stages.b.generations=3", "stages[0].start=population",
        "evolution.selection=tournament", "evolution.selection_params.size=3",
        "architecture.modules.wander.config={speed: 0.5}",
    ])
    assert spec.stages[1].generations == 3 and spec.stages[0].start == "population"
    assert spec.evolution.selection_params == {"size": 3}
    assert spec.architecture.modules[0].config == {"speed": 0.5}
    with pytest.raises(OverrideError, match="has no item 'c'"):
        load_with_overrides(ExperimentSpec, path, ["stages.c.generations=3"])
    with pytest.raises(OverrideError, match=r"evolution.generations: expected an integer"):
        load_with_overrides(ExperimentSpec, path, ["evolution.generations=many"])

    # a key the user did not override keeps its own line when it is the one that is wrong
    bad = _write(tmp_path, "evolution: {population: 0}\n")
    with pytest.raises(SpecError) as info:
        load_with_overrides(ExperimentSpec, bad, ["evolution.generations=3"])
    assert str(info.value).startswith(f"{bad}:") and "population" in str(info.value)
    assert not isinstance(info.value, OverrideError)


def test_command_line_budget_applies_to_every_stage_and_stage_cuts_the_list():
    experiment = prepare_experiment("collect", generations=3, population=6, seed=9)
    spec = experiment.spec
    assert [s.generations for s in spec.stages] == [3, 3]
    assert (spec.evolution.population, spec.evolution.seed) == (6, 9)
    first = prepare_experiment("collect", stage="recharge")
    assert [s.name for s in first.spec.stages] == ["recharge"]
    assert len(first.stage_worlds) == 1 and first.stage_worlds[0].name == "recharge"
