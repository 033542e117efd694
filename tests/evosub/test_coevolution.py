"""Co-evolution (issue 12): meetings of two roles in one world, the hall of fame, resume, the
relative-performance index, and bad ``roles:`` / ``coevolution:`` input from the real CLI.

The world is the two-Khepera ``pair`` scene; the task is this folder's ``coevo_task:ChaseTask``
(robot 0 scores by closeness, robot 1 by distance, from the same episode).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from evosub.evolution.coevolution import HallOfFame, opponents, relative_performance
from evosub.run.backends import make_backend
from evosub.run.ciao import CIAO_TAG, master_tournament, read_champions, run_index
from evosub.run.coevolve import coevolve, play_chunks, resume_coevolution, schedule
from evosub.run.folder import RunFolder
from evosub.run.meetings import MeetingChunk, MeetingEvaluator, meeting_setup
from evosub.run.setup import install
from evosub.spec.roles import load_roles_experiment
from evosub.worlds.engines import make_world
from evosub.worlds.meeting import MeetingScore, play_meeting
from evosub.worlds.tasks import arena_bounds

ROOT = Path(__file__).resolve().parents[2]
PAIR = ROOT / "evosub" / "adapters" / "scenes" / "pair.yaml"
HERE = Path(__file__).resolve().parent
EVOSUB = [sys.executable, "-m", "evosub.cli"]

BRAIN = """
      modules:
        - name: brain
          type: module
          activation: {inputs: [], recurrent: false, params: [10.0], evolve: false}
          config:
            generator:
              class: perceptron
              config: {inputs: [ir], drives: [wheels], weight_range: [-1, 1]}
"""


def chase(steps: int = 12, generations: int = 3, coevolution: str = "{opponents: "
          "hall_of_fame, n: 2}", roles: str | None = None, top: str = "") -> str:
    """A roles experiment of two perceptrons in the pair scene (text of the file)."""
    roles = roles if roles is not None else f"""
  chaser:
    robot: 0
    architecture:{BRAIN}
  runner:
    robot: 1
    architecture:{BRAIN}
    evolution: {{population: 3}}
"""
    return f"""name: chase
world: {PAIR}
episode: {{steps: {steps}, engine: kinematic}}
task: {{name: "coevo_task:ChaseTask"}}
roles:{roles}coevolution: {coevolution}
evolution:
  population: 4
  generations: {generations}
  trials: 1
  seed: 7
  batch: 64
  genome: {{encoding: real, generator_range: [-1, 1]}}
{top}"""


@pytest.fixture(autouse=True)
def allow_test_task(monkeypatch):
    monkeypatch.setenv("EVOSUB_ALLOW_MODULES", "coevo_task")
    monkeypatch.syspath_prepend(str(HERE))


@pytest.fixture
def experiment(tmp_path):
    path = tmp_path / "chase.yaml"
    path.write_text(chase())
    return load_roles_experiment(path)


def _chunk(setup, n: int, seed: int = 0) -> MeetingChunk:
    rng = np.random.default_rng(seed)
    genes = tuple(rng.uniform(-1, 1, (n, r.gmap.layout.size)) for r in setup.roles)
    seeds = tuple(np.random.SeedSequence([11, k]) for k in range(n))
    return MeetingChunk(genes, seeds)


def test_a_meeting_is_the_same_in_any_batch_and_on_any_number_of_workers(experiment):
    setup = meeting_setup(experiment, batch=64)
    chunk = _chunk(setup, 5)
    whole = MeetingEvaluator(setup).evaluate(chunk)
    assert not whole.errors and whole.fitness.shape == (5, 2)
    # zero-sum by construction of the task: both roles scored from the same episode
    assert np.allclose(whole.fitness.sum(axis=1), 1.0)
    small = MeetingEvaluator(meeting_setup(experiment, batch=2)).evaluate(chunk)  # 2+2+1 padded
    assert np.array_equal(small.fitness, whole.fitness)
    order = [3, 0, 4, 1, 2]
    shuffled = MeetingChunk(tuple(g[order] for g in chunk.genes),
                            tuple(chunk.seeds[k] for k in order))
    again = MeetingEvaluator(setup).evaluate(shuffled)
    assert np.array_equal(again.fitness, whole.fitness[order])
    alone = MeetingEvaluator(meeting_setup(experiment, batch=1)).play(
        [g[2:3] for g in chunk.genes], chunk.seeds[2:3])
    assert np.array_equal(alone[0], whole.fitness[2])
    pool = make_backend(2)
    try:
        pool.configure(setup)  # type: ignore[arg-type]
        pooled = play_chunks(pool, chunk)
    finally:
        pool.close()
    assert np.array_equal(pooled, whole.fitness)
    # the other role's controller matters: a different runner changes the chaser's score
    other = MeetingChunk((chunk.genes[0], chunk.genes[1][::-1].copy()), chunk.seeds)
    assert not np.array_equal(MeetingEvaluator(setup).evaluate(other).fitness[:, 0],
                              whole.fitness[:, 0])


def test_the_hall_of_fame_holds_the_last_n_champions_and_fills_the_first_generations():
    hall = HallOfFame(3, 2)
    rng = np.random.default_rng(0)
    population = np.arange(5.0).repeat(2).reshape(5, 2)
    first = opponents("hall_of_fame", 3, hall, population, rng)  # generation 0: no champion yet
    assert first.shape == (3, 2) and len({tuple(r) for r in first}) == 3
    assert all(tuple(r) in {tuple(p) for p in population} for r in first)
    hall.add(np.array([1.0, 1.0]), 0.5, 0)
    hall.add(np.array([2.0, 2.0]), 0.6, 1)
    assert np.array_equal(opponents("hall_of_fame", 3, hall, population, rng)[:, 0], [1, 2, 1])
    for g in range(2, 6):
        hall.add(np.full(2, g + 1.0), 0.1 * g, g)
    assert np.array_equal(hall.members()[:, 0], [4, 5, 6])  # generations 3, 4, 5
    assert len(hall) == 6  # the whole history stays, for the master tournament
    values, arrays = hall.state()
    back = HallOfFame.from_state(values, arrays)
    assert np.array_equal(back.members(), hall.members()) and back.n == 3
    assert np.array_equal(back.generations, np.arange(6))
    with pytest.raises(ValueError):
        hall.add(np.zeros(2), 0.0, 5)  # generations come in order


def test_every_individual_meets_its_opponents_once_per_trial(experiment):
    pops = [np.zeros((4, 3)), np.ones((3, 5))]
    halls = [HallOfFame(2, 3), HallOfFame(2, 5)]
    halls[0].add(np.full(3, 7.0), 0.0, 0)
    plan = schedule(pops, halls, "hall_of_fame", 2, 2, run_seed=1, generation=1)
    # role 0: 4 individuals x 2 opponents x 2 trials; role 1: 3 x 2 x 2
    assert plan.tournaments == (4, 4) and len(plan.chunk.seeds) == 16 + 12
    assert np.all(plan.chunk.genes[1][plan.rows[0]] == 1.0)  # role 1's random pick, gen 0 alone
    assert np.all(plan.chunk.genes[0][plan.rows[1]] == 7.0)  # role 0's champion, cycled
    keys = [tuple(s.entropy if isinstance(s.entropy, list) else [s.entropy])
            + tuple(s.spawn_key) for s in plan.chunk.seeds]
    assert len(set(keys)) == len(keys)  # every tournament has its own seed


def test_relative_performance_against_a_hand_built_history():
    predator = np.array([0.5, 0.6, 0.4, 0.5, 0.9])
    prey = np.array([0.4, 0.6, 0.5, 0.3, 0.1])
    # wins at generations 0, 3, 4; a loss at 2; a tie at 1: (3 - 1) / 5 generations
    assert relative_performance(predator, prey) == pytest.approx(40.0)
    assert relative_performance(prey, predator) == pytest.approx(-40.0)
    hundred = np.linspace(0.1, 0.9, 100)
    assert relative_performance(hundred, hundred - 0.01) == 100.0
    assert relative_performance(hundred - 0.01, hundred) == -100.0
    mixed = np.where(np.arange(100) < 58, hundred + 0.01, hundred - 0.01)
    assert relative_performance(mixed, hundred) == 16.0  # 58 - 42: the paper's plain count
    with pytest.raises(ValueError):
        relative_performance(predator, prey[:3])


def _same_run(a: Path, b: Path, roles=("chaser", "runner")) -> None:
    for role in roles:
        assert (a / role / "metrics.csv").read_text().splitlines()[1:] != []
        left = [line.rsplit(",", 1)[0] for line in (a / role / "metrics.csv").read_text()
                .splitlines()]  # all but the wall-clock seconds
        right = [line.rsplit(",", 1)[0] for line in (b / role / "metrics.csv").read_text()
                 .splitlines()]
        assert left == right
        with np.load(a / role / "champions.npz") as x, np.load(b / role / "champions.npz") as y:
            for key in ("genes", "fitness", "generations"):
                assert np.array_equal(x[key], y[key])


def test_the_hall_of_fame_survives_resume_bit_identically(tmp_path, experiment):
    straight = coevolve(experiment, tmp_path / "straight")
    assert [r["generation"] for r in straight.metrics["runner"]] == [0, 1, 2]
    short = load_roles_experiment(_write(tmp_path / "short.yaml", chase(generations=2)))
    coevolve(short, tmp_path / "resumed")
    halfway = RunFolder(tmp_path / "resumed").load_checkpoint()
    assert halfway.meta["generation"] == 2
    assert halfway.arrays["chaser.hall.genes"].shape[0] == 2  # generations 0 and 1
    resume_coevolution(tmp_path / "resumed", generations=3)
    _same_run(tmp_path / "straight", tmp_path / "resumed")
    done = RunFolder(tmp_path / "resumed").load_checkpoint()
    first = RunFolder(tmp_path / "straight").load_checkpoint()
    for key in ("chaser.hall.genes", "runner.hall.genes", "chaser.optimiser.population"):
        assert np.array_equal(done.arrays[key], first.arrays[key])
    hall = done.arrays["runner.hall.generations"]
    assert list(hall) == [0, 1, 2]
    # the master tournament's cell (i, j) is champion i against champion j, on its own seed
    tournament = master_tournament(tmp_path / "straight")
    assert tournament.first.shape == (3, 3) and tournament.names == ("chaser", "runner")
    a, b = (read_champions(tmp_path / "straight", r) for r in ("chaser", "runner"))
    direct = MeetingEvaluator(meeting_setup(experiment)).play(
        [a.genes[2:3], b.genes[1:2]], [np.random.SeedSequence([7, CIAO_TAG, 2, 1, 0])])
    assert direct[0, 0] == tournament.first[2, 1] and direct[0, 1] == tournament.second[2, 1]
    means = [[r["mean"] for r in straight.metrics[role]] for role in ("chaser", "runner")]
    assert run_index(tmp_path / "straight") == relative_performance(*map(np.array, means))


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _cli_line(path: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(HERE), "EVOSUB_ALLOW_MODULES": "coevo_task"}
    done = subprocess.run([*EVOSUB, "validate", str(path)], capture_output=True, text=True,
                          timeout=300, env=env)
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1 and "Traceback" not in done.stderr, (
        done.returncode, done.stderr)
    return lines[0]


ONE_ROLE = f"""
  chaser:
    robot: 0
    architecture:{BRAIN}"""


@pytest.mark.parametrize(("text", "where", "says"), [
    (chase().replace("robot: 1", "robot: 2"), "roles.runner.robot:",
     "got 2 (expected a robot of scene"),
    (chase().replace("robot: 1", "robot: 0"), "roles.runner.robot:",
     "robot 0 is already role 'chaser'"),
    (chase().replace("{population: 3}", "{population: 3, seed: 4}"),
     "roles.runner.evolution.seed:", "is the run's, shared by every role"),
    (chase(roles=ONE_ROLE + "\n"), "roles:", "expected at least two populations"),
    (chase(coevolution="{opponents: hall_of_fam}"), "coevolution.opponents:",
     "did you mean 'hall_of_fame'"),
    (chase(coevolution="{opponents: sample, n: 4}"), "coevolution.n:",
     "expected at most role 'runner''s population, 3"),
    (chase().replace("{population: 3}", "{population: 3, elitism: 5}"),
     "roles.runner.evolution.elitism:", "expected in [0, population]"),
    (chase().replace("robot: 1\n    architecture:\n      modules:",
                     "robot: 1\n    architecture:\n      modulez:"),
     "roles.runner.architecture.modulez:", "unknown key"),
    (chase().replace("inputs: [ir], drives", "inputs: [lidar], drives", 1),
     "roles.chaser.architecture.modules[0]", "lidar"),
], ids=["robot-range", "robot-twice", "run-key-in-role", "one-role", "opponents-typo",
        "sample-too-large", "role-evolution-value", "unknown-key", "missing-channel"])
def test_bad_roles_input_is_one_line_from_the_cli(tmp_path, text, where, says):
    path = _write(tmp_path / "bad.yaml", text)
    line = _cli_line(path)
    assert line.startswith(f"{path}:") and line.split(":")[1].isdigit(), line
    assert where in line and says in line, line


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(HERE), "EVOSUB_ALLOW_MODULES": "coevo_task"}
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=600,
                          env=env, cwd=cwd)


def test_a_roles_experiment_evolves_resumes_and_plays_its_master_tournament_from_the_cli(
        tmp_path):
    path = _write(tmp_path / "chase.yaml", chase(steps=8))
    done = _cli("evolve", str(path), "--out", "run", "--generations", "2", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    for role in ("chaser", "runner"):  # one progress line per role and generation
        assert f"[{role}] generation 2/2" in done.stderr
        assert (tmp_path / "run" / role / "champion.json").is_file()
    assert "chaser: 2 generation(s)" in done.stdout
    done = _cli("resume", "run", "--generations", "3", cwd=tmp_path)
    assert done.returncode == 0 and "[runner] generation 3/3" in done.stderr, done.stderr
    done = _cli("ciao", "run", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "relative performance index (chaser vs runner" in done.stdout
    rows = (tmp_path / "run" / "ciao.csv").read_text().splitlines()
    assert rows[0] == "chaser_generation,runner_generation,chaser_fitness,runner_fitness"
    cells = [tuple(map(float, r.split(","))) for r in rows[1:]]
    assert sorted((int(a), int(b)) for a, b, _, _ in cells) == [
        (i, j) for i in range(3) for j in range(3)]
    assert all(abs(f + g - 1.0) < 1e-12 for _, _, f, g in cells)  # one episode, both scores
    assert (tmp_path / "run" / "ciao.png").stat().st_size > 0
    line = _cli("evolve", str(path), "--out", "other", "--stage", "x", cwd=tmp_path)
    assert line.returncode == 2 and line.stderr.startswith("--stage: chase.yaml co-evolves")
    assert not (tmp_path / "other").exists()


def test_a_task_that_is_not_per_robot_is_scored_once_per_role_from_its_robot_s_view(tmp_path):
    """``phi`` scores one robot: each role gets its own instance, fed its robot's view. With
    the runner standing still (zero weights, linear outputs), the chaser scores what it scores
    with no runner policy at all (an undriven robot stands still), and the runner scores 0."""
    linear = BRAIN.replace("weight_range: [-1, 1]", "weight_range: [-1, 1], transfer: linear")
    roles = f"""
  chaser:
    robot: 0
    architecture:{linear}
  runner:
    robot: 1
    architecture:{linear}
"""
    text = chase(steps=15, roles=roles).replace('"coevo_task:ChaseTask"', "phi")
    experiment = load_roles_experiment(_write(tmp_path / "phi.yaml", text))
    setup = meeting_setup(experiment)
    rng = np.random.default_rng(5)
    genes = rng.uniform(-1, 1, (3, setup.roles[0].gmap.layout.size))
    still = np.zeros((3, setup.roles[1].gmap.layout.size))
    seeds = [np.random.SeedSequence([3, k]) for k in range(3)]
    met = MeetingEvaluator(setup).play([genes, still], seeds)
    assert np.all(met[:, 0] > 0) and np.all(met[:, 1] == 0.0)
    world = make_world(setup.world, 3, setup.engine)
    controller = setup.roles[0].controller()
    install(controller, setup.roles[0].gmap, genes)
    task = setup.roles[0].task
    score = MeetingScore(lambda: task.build(life=15), [0], 3,
                         arena_bounds(setup.world.arena.segments()))
    play_meeting(world, [(0, controller)], seeds, setup.plan, score)
    world.close()
    assert np.array_equal(score.fitness()[:, 0], met[:, 0])


def test_settled_meetings_are_held_without_changing_a_number(monkeypatch):
    """R4's meetings end at contact; the kinematic world then leaves them unstepped
    (``KinematicWorld.hold``), and every role's fitness is what it was without that. The
    evaluator also takes one batch size after another (it once kept the controllers of the
    first size and refused the second)."""
    from evosub.worlds.kinematic import KinematicWorld

    experiment = load_roles_experiment(ROOT / "experiments" / "predator_prey_genetic.yaml")
    setup = meeting_setup(experiment)
    chunk = _chunk(setup, 24, seed=3)
    genes = [(g > 0).astype(float) for g in chunk.genes]  # bits
    evaluator = MeetingEvaluator(setup)
    first = evaluator.play([g[:5] for g in genes], chunk.seeds[:5])
    held = evaluator.play(genes, chunk.seeds)
    np.testing.assert_array_equal(held[:5], first)
    caught = held[:, 0] > 0.0  # the predator scores 1 - TtC/500: above 0 only after contact
    assert caught.any() and not caught.all()
    monkeypatch.setattr(KinematicWorld, "hold", None)
    stepped = MeetingEvaluator(setup).play(genes, chunk.seeds)
    np.testing.assert_array_equal(held, stepped)
