"""A command whose standard output nobody reads any more (``evosub … | head -1``) ends quietly,
as a Unix tool does: status 141, nothing on stderr — no traceback, no second error from the
interpreter's flush at exit. The real CLI in a process of its own, its stdout a pipe whose
read end is already closed, so that every write to it fails."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest

from evosub import cli
from evosub.pipes import EXIT_CLOSED_PIPE, stdout_closed

EVOSUB = [sys.executable, "-m", "evosub.cli"]
TINY = ["--generations", "2", "--population", "4", "--set", "episode.steps=20",
        "--set", "evolution.trials=1", "--set", "evolution.validation=null", "-q"]


def unread(*args: str) -> subprocess.CompletedProcess:
    read, write = os.pipe()
    os.close(read)  # `head` has had its line and gone
    try:
        return subprocess.run([*EVOSUB, *args], stdout=write, stderr=subprocess.PIPE,
                              text=True, timeout=600)
    finally:
        os.close(write)


def test_validate_into_a_closed_pipe_ends_quietly():
    done = unread("validate", "experiments/recharge.yaml")
    assert (done.returncode, done.stderr) == (EXIT_CLOSED_PIPE, "")
    assert EXIT_CLOSED_PIPE == 141


def test_evolve_into_a_closed_pipe_ends_quietly_with_its_run_whole(tmp_path):
    out = tmp_path / "run"
    done = unread("evolve", "recharge", "--out", str(out), *TINY)
    assert (done.returncode, done.stderr) == (EXIT_CLOSED_PIPE, "")
    assert (out / "finished.json").exists()  # the summary is written after the run's end


def test_the_help_into_a_closed_pipe_ends_quietly():
    done = unread("--help")
    assert done.stderr == "" and done.returncode in (0, EXIT_CLOSED_PIPE)


def test_stdout_closed_tells_a_closed_pipe_from_an_open_one(monkeypatch):
    read, write = os.pipe()
    with os.fdopen(write, "w") as out:
        monkeypatch.setattr(sys, "stdout", out)
        assert not stdout_closed()
        os.close(read)
        assert stdout_closed()
        monkeypatch.undo()
    monkeypatch.setattr(sys, "stdout", io.StringIO())  # no file descriptor at all
    assert not stdout_closed()


def test_a_broken_pipe_that_is_not_stdout_still_raises(monkeypatch):
    """A worker's pipe breaking is a fault the run must report, not a reader gone."""
    def broken(args):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(cli, "_validate", broken)
    read, write = os.pipe()
    try:
        with os.fdopen(write, "w") as out:
            monkeypatch.setattr(sys, "stdout", out)
            with pytest.raises(BrokenPipeError):
                cli.main(["validate", "experiments/recharge.yaml"])
    finally:
        os.close(read)
