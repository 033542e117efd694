"""``evosub study``: the train-on-one / test-on-all matrix and the combined runs, in rounds."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from evosub.commands.prepare import prepare_experiment
from evosub.commands.study import advance, run_study
from evosub.run.folder import RunFolder
from evosub.spec.study import load_study, study_runs

EXPERIMENTS = Path(__file__).resolve().parents[2] / "experiments"
STUDY = """\
name: tiny
experiment: {experiment}
worlds: [coverage_a, coverage_d]
labels: [a, d]
combined: [mean, worst]
rounds: {rounds}
test_engines: [kinematic]
sets: ["evolution.population=4", "evolution.generations=2", "episode.steps=25"]
held_out: {held_out}
"""


def _study(tmp_path: Path, rounds: int, name: str = "study.yaml", held_out: int = 0) -> Path:
    path = tmp_path / name
    path.write_text(STUDY.format(experiment=EXPERIMENTS / "coverage.yaml", rounds=rounds,
                                 held_out=held_out))
    return path


def _metrics(folder: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "seconds"}
            for r in RunFolder(folder).read_metrics()]


def test_the_study_writes_the_matrix_with_its_labels_and_resumes_in_rounds(
    tmp_path: Path,
) -> None:
    quiet = lambda _: None  # noqa: E731
    out = tmp_path / "two"
    written = run_study(load_study(_study(tmp_path, 2, held_out=3)), out, prepare_experiment,
                        say=quiet)
    names = {p.name for p in written}
    assert {"table.csv", "table.md", "matrix_kinematic.png", "worlds.png", "curves.png",
            "paths_a.png", "paths_mean.png"} <= names
    with (out / "table.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["engine", "run", "generations", "a", "d", "mean", "worst"]
    assert [r["run"] for r in rows] == ["a", "d", "mean", "worst"]
    assert all(r["engine"] == "kinematic" and r["generations"] == "2" for r in rows)
    for r in rows:
        a, d = float(r["a"]), float(r["d"])
        assert float(r["mean"]) == pytest.approx((a + d) / 2, abs=1e-4)
        assert float(r["worst"]) == pytest.approx(min(a, d), abs=1e-4)
    with (out / "held_out.csv").open() as f:
        held = list(csv.DictReader(f))
    assert [r["run"] for r in held] == ["a", "d", "mean", "worst"]
    assert list(held[0])[:5] == ["run", "study_mean", "held_out_mean", "held_out_worst", "gap"]
    assert sorted(p.name for p in (out / "held_out").iterdir()) == [
        "held_out_00.yaml", "held_out_01.yaml", "held_out_02.yaml"]
    for r in held:
        scores = [float(r[f"held_out_0{k}"]) for k in range(3)]
        assert float(r["held_out_worst"]) == pytest.approx(min(scores), abs=1e-4)
        assert float(r["gap"]) == pytest.approx(
            float(r["study_mean"]) - float(r["held_out_mean"]), abs=2e-4)
    # a deterministic world: the champion scores in its own world what it scored in training
    for label, own in (("a", "a"), ("d", "d")):
        best = max(m["best"] for m in _metrics(out / "runs" / label))
        row = next(r for r in rows if r["run"] == label)
        assert float(row[own]) == pytest.approx(best, abs=1e-4)
    worst = next(r for r in rows if r["run"] == "worst")
    assert float(worst["worst"]) == pytest.approx(
        max(m["best"] for m in _metrics(out / "runs" / "worst")), abs=1e-4)
    # two rounds of one generation each are one round of two: resumes are bit-identical
    once = tmp_path / "one"
    text = _study(tmp_path, 1, "once.yaml").read_text()
    lone = tmp_path / "lone.yaml"
    lone.write_text(text.replace("combined: [mean, worst]", "single: false\ncombined: [mean]"))
    run_study(load_study(lone), once, prepare_experiment, say=quiet)
    assert sorted(p.name for p in (once / "runs").iterdir()) == ["mean"]
    assert _metrics(out / "runs" / "mean") == _metrics(once / "runs" / "mean")
    # a finished run is not evolved again
    study = load_study(_study(tmp_path, 2))
    said: list[str] = []
    for run in study_runs(study, out):
        advance(run, study, prepare_experiment, 2, 1, said.append)
    assert said == []


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "evosub.cli", *args], capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize(("line", "replacement", "key", "message"), [
    (3, "worlds: [coverage_a, nowhere]", "worlds[1]", "no stock scene 'nowhere'"),
    (3, "worlds: []", "worlds", "needs at least one world"),
    (5, "combined: [mean, median]", "combined[1]", "'median' is not allowed"),
    (4, "labels: [a]", "labels", "one label per world"),
])
def test_a_bad_study_file_is_one_line_naming_its_line(
    line: int, replacement: str, key: str, message: str, tmp_path: Path
) -> None:
    lines = _study(tmp_path, 1).read_text().splitlines()
    lines[line - 1] = replacement
    bad = tmp_path / "bad.yaml"
    bad.write_text("\n".join(lines) + "\n")
    # `evosub study` reads the file as `validate` does; it is run for the first case only
    commands = [["validate", str(bad)]]
    if key == "worlds[1]":
        commands.append(["study", str(bad), "--out", str(tmp_path / "o")])
    for command in commands:
        result = _cli(*command)
        assert result.returncode == 2, result.stderr
        assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
        assert result.stderr.startswith(f"{bad}:{line}: {key}: "), result.stderr
        assert message in result.stderr
    assert not (tmp_path / "o").exists()


def test_an_unknown_backend_is_one_line_before_any_run(tmp_path: Path) -> None:
    result = _cli("study", str(EXPERIMENTS / "coverage_study.yaml"), "--out",
                  str(tmp_path / "o"), "--backend", "rya")
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith("--backend: unknown backend 'rya'"), result.stderr
    assert "did you mean 'ray'" in result.stderr
    assert not (tmp_path / "o").exists()


def test_the_shipped_study_validates() -> None:
    result = _cli("validate", str(EXPERIMENTS / "coverage_study.yaml"))
    assert result.returncode == 0 and result.stdout.strip() == "ok (study)"


def test_a_study_counting_the_sensed_cells_scores_its_champions_as_training_did(
    tmp_path: Path,
) -> None:
    # coverage.reach > 0 needs the walls, which evolution's evaluator and the study's test
    # both hand the task: a deterministic champion scores the same in both
    text = _study(tmp_path, 1).read_text().replace(
        'sets: ["', 'sets: ["task.params.reach=0.265", "')
    path = tmp_path / "sensed.yaml"
    path.write_text(text.replace("combined: [mean, worst]", "combined: [worst]"))
    out = tmp_path / "sensed"
    run_study(load_study(path), out, prepare_experiment, say=lambda _: None)
    with (out / "table.csv").open() as f:
        rows = {r["run"]: r for r in csv.DictReader(f)}
    assert "reach: 0.265" in (out / "runs" / "a" / "spec.yaml").read_text()
    for label in ("a", "d"):
        best = max(m["best"] for m in _metrics(out / "runs" / label))
        assert float(rows[label][label]) == pytest.approx(best, abs=1e-4)
    worst = max(m["best"] for m in _metrics(out / "runs" / "worst"))
    assert float(rows["worst"]["worst"]) == pytest.approx(worst, abs=1e-4)
