"""``evosub study``: the train-on-one / test-on-all matrix and the combined runs, in rounds."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from evosub.commands.prepare import prepare_experiment
from evosub.commands.study import run_study
from evosub.run.folder import RunFolder
from evosub.spec.study import load_study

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
"""


def _study(tmp_path: Path, rounds: int, name: str = "study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(STUDY.format(experiment=EXPERIMENTS / "coverage.yaml", rounds=rounds))
    return path


def _metrics(folder: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "seconds"}
            for r in RunFolder(folder).read_metrics()]


def test_the_study_writes_the_matrix_with_its_labels_and_resumes_in_rounds(
    tmp_path: Path,
) -> None:
    quiet = lambda _: None  # noqa: E731
    out = tmp_path / "two"
    written = run_study(load_study(_study(tmp_path, 2)), out, prepare_experiment, say=quiet)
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
    run_study(load_study(_study(tmp_path, 1, "once.yaml")), once, prepare_experiment, say=quiet)
    for label in ("a", "d", "mean", "worst"):
        assert _metrics(out / "runs" / label) == _metrics(once / "runs" / label)
    # a finished study run again evolves nothing
    before = {label: _metrics(out / "runs" / label) for label in ("a", "mean")}
    said: list[str] = []
    run_study(load_study(_study(tmp_path, 2)), out, prepare_experiment, say=said.append)
    assert not any(" -> " in s for s in said)  # "a: generations 1 -> 2" when it evolves
    assert before == {label: _metrics(out / "runs" / label) for label in ("a", "mean")}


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


def test_the_shipped_study_validates() -> None:
    result = _cli("validate", str(EXPERIMENTS / "coverage_study.yaml"))
    assert result.returncode == 0 and result.stdout.strip() == "ok (study)"
