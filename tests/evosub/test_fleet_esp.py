"""Fleet experiments (R8): eight ESP robots, each a role with its own ESP, in one fleet world —
batch invariance, bit-identical resume, outsiders from a teammate's population, trained robots
continuing in a new scenario, and bad files refused in one line by the real CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from evosub.commands.validate import validate_file
from evosub.evolution import ESPGroup
from evosub.run.fleet_esp import FleetRun, evolve_fleet, network, play, resume_fleet, trial_seeds
from evosub.run.folder import RunFolder
from evosub.spec.fleet_experiment import load_fleet_experiment
from evosub.worlds.kinematic.fleet_world import FleetWorld

ROOT = Path(__file__).resolve().parents[2]
EVOSUB = [sys.executable, "-m", "evosub.cli"]
TEAMS = ("teams:\n  red:\n    robots: [[2, 2, 0], [2, 8, 0]]\n"
         "  green:\n    robots: [[18, 2, 180], [18, 8, 180]]\n"
         "waypoints:\n  - {team: green, position: [10, 5], radius: 1.0}\n")


def world_files(folder: Path) -> Path:
    """A 20 x 10 m walled room (0.25 m cells) with two robots a team."""
    solid = np.zeros((40, 80), dtype=bool)
    solid[[0, -1], :] = True
    solid[:, [0, -1]] = True
    img = np.where(solid, 0, 254).astype(np.uint8)
    (folder / "room.pgm").write_bytes(b"P5\n80 40\n255\n" + img.tobytes())
    (folder / "room.yaml").write_text("image: room.pgm\nresolution: 0.25\norigin: [0, 0, 0]\n"
                                      "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    (folder / "fleet.yaml").write_text("name: room\nmap: room.yaml\n"
                                       "randomise: {position: 0.5, heading: 30}\n" + TEAMS)
    return folder / "fleet.yaml"


def experiment_file(folder: Path, outsiders: str = "own", extra: str = "",
                    name: str = "tiny") -> Path:
    world_files(folder)
    roles = "".join(f"  r{i}: {{robot: {i}, outsiders: {outsiders}}}\n" for i in range(4))
    path = folder / f"{name}.yaml"
    path.write_text(f"name: {name}\nfleet: fleet.yaml\ntask: {{name: fleet_waypoints}}\n"
                    f"episode: {{steps: 30, seed: 3}}\nroles:\n{roles}"
                    "esp: {population: 6, trials: 2}\n"
                    f"evolution: {{generations: 2, seed: 1, batch: 12}}\n{extra}")
    return path


def test_a_trial_is_the_same_whatever_the_batch(tmp_path):
    ex = load_fleet_experiment(experiment_file(tmp_path))
    net = network(ex)
    rng = np.random.default_rng(0)
    params = rng.uniform(-1, 1, (4, 4, net.n_params))
    seeds = trial_seeds(3, 0, range(4))
    spec = ex.spec
    whole = play(ex.scene, spec.task.name, spec.task.params, 40, params, seeds, net)
    parts = [play(ex.scene, spec.task.name, spec.task.params, 40, params[i:i + 1],
                  seeds[i:i + 1], net) for i in range(4)]
    np.testing.assert_array_equal(whole.fitness, np.concatenate([p.fitness for p in parts]))
    np.testing.assert_array_equal(whole.alive, np.concatenate([p.alive for p in parts]))
    assert np.ptp(whole.fitness) > 0  # the networks differ, and so do their scores


def test_a_resumed_run_continues_bit_identically(tmp_path):
    ex = load_fleet_experiment(experiment_file(tmp_path))
    evolve_fleet(ex, tmp_path / "whole")
    one = load_fleet_experiment(experiment_file(tmp_path), ["evolution.generations=1"])
    evolve_fleet(one, tmp_path / "half")
    resume_fleet(tmp_path / "half", generations=2)
    for name in ("metrics.csv", "champions.json"):
        a = (tmp_path / "whole" / name).read_text()
        b = (tmp_path / "half" / name).read_text()
        if name == "metrics.csv":  # the seconds column differs
            a, b = ([line.rsplit(",", 1)[0] for line in t.splitlines()] for t in (a, b))
        assert a == b
    state = [RunFolder(tmp_path / d).load_checkpoint() for d in ("whole", "half")]
    for key in state[0].arrays:
        np.testing.assert_array_equal(state[0].arrays[key], state[1].arrays[key])


def test_team_outsiders_are_a_teammates_best_members(tmp_path):
    ex = load_fleet_experiment(experiment_file(tmp_path, outsiders="team"))
    assert ex.partners == ((1,), (0,), (3,), (2,))  # robots 0, 1 red; 2, 3 green
    run = FleetRun(ex, RunFolder(tmp_path / "run"))
    given = {}
    for r, member in enumerate(run.group.members):
        def record(k, r=r, best=member.best_members):
            given[r] = best(k)
            return given[r]
        member.best_members = record  # type: ignore[method-assign]
    with FleetWorld(ex.scene, 12) as world:
        run._generation(world, None)
    assert run.group.partners == [1, 0, 3, 2]
    for r, partner in enumerate((1, 0, 3, 2)):
        for k, sub in enumerate(run.group.members[r].subpops):
            np.testing.assert_array_equal(sub[-2:], given[partner][k])
    own = load_fleet_experiment(experiment_file(tmp_path, outsiders="own"))
    assert FleetRun(own, RunFolder(tmp_path / "own"))._partners(0) == [None] * 4


def test_trained_robots_start_where_their_run_left_them(tmp_path):
    ex = load_fleet_experiment(experiment_file(tmp_path))
    evolve_fleet(ex, tmp_path / "trained")
    old = RunFolder(tmp_path / "trained").load_checkpoint()
    path = experiment_file(tmp_path, "team", f"continue_from: {tmp_path / 'trained'}\n", "more")
    more = load_fleet_experiment(path, ["evolution.generations=1"])
    run = FleetRun(more, RunFolder(tmp_path / "more"))
    run.start_from(tmp_path / "trained")
    group = ESPGroup.from_state_dict({**old.meta["group"], "arrays": old.arrays})
    for mine, theirs in zip(run.group.members, group.members):
        for a, b in zip(mine.subpops, theirs.subpops):
            np.testing.assert_array_equal(a, b)
    evolve_fleet(more, tmp_path / "more")  # and it runs from there
    assert json.loads((tmp_path / "more" / "champions.json").read_text())["generation"] == 0


def test_the_stock_fleet_experiments_validate():
    files = sorted((ROOT / "experiments").glob("esp_fleet_*.yaml"))
    assert len(files) == 8
    assert {validate_file(f) for f in files} == {"fleet experiment"}


@pytest.mark.parametrize("change, key, words", [
    ("  r3: {robot: 3, outsiders: own}\n", "roles", "robots [3] have no role"),
    ("  r3: {robot: 9, outsiders: own}\n", "roles.r3.robot", "expected a robot of fleet"),
    ("  r3: {robot: 2, outsiders: own}\n", "roles.r3.robot", "already role 'r2'"),
    ("  r3: {robot: 3, outsiders: some}\n", "roles.r3.outsiders", "own"),
])
def test_bad_roles_are_one_line_with_their_line(tmp_path, change, key, words):
    path = experiment_file(tmp_path)
    lines = path.read_text().splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if line.startswith("  r3:"))
    if "have no role" in words:
        del lines[at]
    else:
        lines[at] = change
    path.write_text("".join(lines))
    done = subprocess.run([*EVOSUB, "validate", str(path)], capture_output=True, text=True,
                          timeout=120)
    out = done.stderr.splitlines()
    assert done.returncode == 2 and len(out) == 1, done.stderr
    assert out[0].startswith(f"{path}:") and f" {key}: " in out[0] and words in out[0], out[0]


def test_a_team_without_teammates_and_a_missing_world_are_refused(tmp_path):
    path = experiment_file(tmp_path, outsiders="team")
    (tmp_path / "fleet.yaml").write_text("name: room\nmap: room.yaml\nteams:\n  red:\n"
                                         "    robots: [[2, 2, 0]]\n  green:\n"
                                         "    robots: [[18, 2, 180], [18, 8, 180], [9, 8, 0]]\n")
    done = subprocess.run([*EVOSUB, "validate", str(path)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert ":6: roles.r0.outsiders: robot 0 has no teammate" in done.stderr
    path.write_text(path.read_text().replace("fleet: fleet.yaml", "fleet: office_nowhere"))
    done = subprocess.run([*EVOSUB, "validate", str(path)], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert ":2: fleet: no fleet world 'office_nowhere'" in done.stderr


@pytest.mark.parametrize("section", ["episode", "evolution"])
def test_a_negative_seed_is_refused_before_any_run(tmp_path, section):
    """Found by the fuzz sweep's evolve pass: ``evolution.seed: -1`` was accepted, and the
    run then ended in numpy's traceback when it seeded its first trial."""
    text = (ROOT / "experiments" / "esp_fleet_mutualism.yaml").read_text()
    line = next(x for x in text.splitlines() if x.startswith(f"{section}:"))
    assert "seed: 0" in line
    path = tmp_path / "esp_fleet_mutualism.yaml"
    path.write_text(text.replace(line, line.replace("seed: 0", "seed: -1")))
    out = tmp_path / "run"
    done = subprocess.run([*EVOSUB, "evolve", str(path), "--out", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert f"{section}.seed: got -1 (expected an integer >= 0" in done.stderr
    assert "Traceback" not in done.stderr and not out.exists()


def test_a_run_folder_spec_names_a_stock_fleet_world_and_pins_a_file_to_its_path(tmp_path):
    from evosub.run.fleet_esp import portable

    own = load_fleet_experiment(experiment_file(tmp_path))
    assert portable(own).fleet == str((tmp_path / "fleet.yaml").resolve())
    stock = tmp_path / "stock.yaml"
    roles = "".join(f"  r{i}: {{robot: {i}}}\n" for i in range(8))
    stock.write_text("name: stock\nfleet: office_avoid\ntask: {name: fleet_waypoints}\n"
                     f"episode: {{steps: 30, seed: 3}}\nroles:\n{roles}"
                     "esp: {population: 6, trials: 2}\nevolution: {generations: 2, seed: 1}\n")
    assert portable(load_fleet_experiment(stock)).fleet == "office_avoid"
