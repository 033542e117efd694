"""Progress lines: what a terminal, a pipe and the run's log each get, and the evaluator's
count of episodes done inside a generation."""

from __future__ import annotations

import io
import logging

import pytest

from evosub.commands.progress import (
    PLAIN_EVERY,
    RECENT,
    ProgressDisplay,
    duration,
    generation_line,
    stage_eta,
)
from evosub.run.evolve import evolve
from evosub.spec.experiment import load_experiment


class Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def row(generation: int, of: int = 4, seconds: float = 10.0) -> dict:
    return {"stage": "recharge", "generation": generation, "of": of, "best": 0.5, "mean": 0.25,
            "best_ever": 0.5, "evaluations": 240, "seconds": seconds}


def test_durations_read_as_a_person_writes_them():
    assert [duration(s) for s in (4.4, 59.6, 65, 3725, float("nan"))] == [
        "4 s", "1 min 00 s", "1 min 05 s", "1 h 02 min", "?"]


def test_a_generation_line_counts_from_one_and_says_what_is_left():
    line = generation_line(row(0), eta=30.0)
    assert line.startswith("[recharge] generation 1/4  best 0.5000  mean 0.2500")
    assert "24.0 evals/s  10 s  stage ETA 30 s" in line
    assert generation_line(row(3), eta=0.0).endswith("stage done")


def test_the_stage_eta_is_the_recent_generations_mean_times_what_is_left():
    out = io.StringIO()
    show = ProgressDisplay(stream=out)
    show.evolution(row(0, of=20, seconds=10.0))
    show.evolution(row(1, of=20, seconds=30.0))
    lines = out.getvalue().splitlines()
    # the first generation alone is all there is; then it is left out (compile, warm-up)
    assert lines[0].endswith("stage ETA 3 min 10 s") and lines[1].endswith("stage ETA 9 min 00 s")
    for g in range(2, 14):  # 14 generations: the last RECENT count, and only they
        show.evolution(row(g, of=20, seconds=2.0 if g < 4 else 1.0))
    assert out.getvalue().splitlines()[-1].endswith(f"stage ETA {duration(6 * 1.0)}")
    assert stage_eta([60.0, 1.0, 2.0], left=4) == 6.0
    assert stage_eta([60.0, *[1.0] * RECENT, 9.0], left=1) == (RECENT - 1 + 9.0) / RECENT


def test_a_lockstep_set_s_eta_leaves_out_its_slow_first_generation():
    out = io.StringIO()
    show = ProgressDisplay(stream=out)
    for g, seconds in enumerate((61.0, 1.0, 1.0)):  # the set's first: compile, warm-up
        show.evolution({"event": "lockstep", "stage": "avoid", "generation": g, "of": 40,
                        "seeds": [0, 1], "best": [0.5, 0.4], "mean": [0.2, 0.1],
                        "best_ever": 0.5, "reached": [], "evaluations": 100,
                        "seconds": seconds, "runs": []})
    assert out.getvalue().splitlines()[-1].endswith("stage ETA 37 s")  # not 37 × 21 s


def test_a_pipe_gets_plain_lines_only_every_so_often():
    out, clock = io.StringIO(), Clock()
    show = ProgressDisplay(stream=out, clock=clock)
    event = {"event": "evaluations", "stage": "collect", "generation": 2, "of": 10,
             "total": 240}
    for t, done in ((0, 0), (1, 10), (PLAIN_EVERY + 1, 120), (PLAIN_EVERY + 2, 130)):
        clock.now = t
        show.evolution({**event, "done": done})
    assert out.getvalue().splitlines() == [
        f"[collect] generation 3/10: 120/240 episodes, about {duration(PLAIN_EVERY + 1)} left"]
    assert "\r" not in out.getvalue()


def test_a_terminal_gets_a_bar_and_lines_above_it():
    out = Terminal()
    show = ProgressDisplay(stream=out)
    show.evolution({"event": "evaluations", "stage": "recharge", "generation": 0, "of": 4,
                    "done": 60, "total": 240})
    show.evolution(row(0))
    text = out.getvalue()
    assert "[recharge] generation 1/4" in text and "60/240" in text and "\r" in text
    assert "[recharge] generation 1/4  best 0.5000" in text


def test_quiet_silences_the_stream_but_not_the_log(caplog):
    out = Terminal()
    show = ProgressDisplay(quiet=True, stream=out)
    with caplog.at_level(logging.INFO, logger="evosub.progress"):
        show.evolution({"event": "evaluations", "stage": "recharge", "generation": 0, "of": 4,
                        "done": 60, "total": 240})
        show.evolution(row(0))
    assert out.getvalue() == ""
    assert [r.getMessage() for r in caplog.records] == [generation_line(row(0), 30.0)]


def test_the_evaluator_counts_episodes_up_to_the_generation_s_total(tmp_path):
    events: list[dict] = []
    experiment = load_experiment("esp_double_pole")
    evolve(experiment, tmp_path / "run", progress=events.append)
    ticks = [e for e in events if e.get("event") == "evaluations"]
    rows = [e for e in events if "event" not in e]
    assert rows and ticks
    first = [e for e in ticks if e["generation"] == 0]
    done = [e["done"] for e in first]
    assert done == sorted(done) and done[-1] == first[-1]["total"] == rows[0]["evaluations"]
    assert len(done) > 2  # counted while the generation runs, not only at its end


@pytest.fixture(autouse=True)
def _smoke(monkeypatch):
    monkeypatch.setenv("EVOSUB_SMOKE", "1")
