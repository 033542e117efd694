"""The CLI as a user runs it: a real process, its real stderr (pybullet prints from C, which
in-process tests cannot see), its exit status, and Ctrl-C."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

EVOSUB = [sys.executable, "-m", "evosub.cli"]


def run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([*EVOSUB, *args], capture_output=True, text=True, timeout=timeout)


def test_a_bad_file_is_one_stderr_line_and_exit_two_even_after_pybullet_loaded(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nworld: recharge\narchitecture: {modules: [{type: wandr}]}\n")
    done = run("replay", str(bad), "--out", str(tmp_path / "out"))
    lines = done.stderr.splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert lines[0].startswith(f"{bad}:3:") and "wandr" in lines[0]
    ok = run("validate", "recharge")
    assert (ok.returncode, ok.stdout, ok.stderr) == (0, "ok (experiment)\n", "")


def test_version_abbreviations_and_worker_counts():
    assert run("--version").stdout.strip().startswith("evosub ")
    short = run("evolve", "recharge", "--generation", "2")
    assert short.returncode == 2 and "unrecognized arguments: --generation" in short.stderr
    zero = run("evolve", "recharge", "--workers", "0")
    assert zero.returncode == 2 and zero.stderr.count("\n") == 1, zero.stderr
    assert "--workers: expected an integer from 1 to 1000000000, got 0" in zero.stderr


def test_validate_loads_neither_the_simulator_nor_the_plotting_library():
    """``evosub validate`` starts in well under a second and a half: it must not pay for
    pybullet, numba or matplotlib (seconds of import), which only running commands need.
    (imageio, about 16 ms to import here, is what reading a scene's ``map:`` image needs, so a
    scene brings it.)"""
    code = ("import sys; from evosub.cli import main; assert main(['validate', 'recharge']) == 0; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'pybullet', 'numba', 'matplotlib'}))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["ok (experiment)", "[]"]


def test_bad_flags_are_one_line_naming_what_was_expected():
    for args, expected in [
        (("evolve", "recharge", "--seed", "-1"), "--seed: expected an integer from 0 to"),
        (("replay", "recharge", "--steps", "0"), "--steps: expected an integer from 1 to"),
        (("demo", "--seconds", "-1"), "--seconds: expected a finite number > 0, got -1"),
        (("resume", "x", "--generations", "-3"), "--generations: expected an integer from 1"),
        (("plot", "x", "--threshold", "nan"), "--threshold: expected a finite number, got nan"),
    ]:
        done = run(*args)
        assert done.returncode == 2 and done.stderr.count("\n") == 1, (args, done.stderr)
        assert expected in done.stderr and "Traceback" not in done.stderr, done.stderr


def terminal_sigint() -> None:
    """In the child, before exec: SIGINT as a terminal leaves it — handled, not blocked.

    A child inherits its parent's ignored signals and signal mask; the test runner's worker
    process is not a shell, and twice in full runs the evolve process never saw the signal.
    """
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_stops_the_run_with_one_line_and_a_resume_hint(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [*EVOSUB, "evolve", "esp_double_pole", "--out", str(out), "--workers", "2",
         "--generations", "60", "-q"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=terminal_sigint,
    )
    deadline = time.monotonic() + 90
    while not (out / "metrics.csv").exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    started = (out / "metrics.csv").exists()
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the parent and its workers
    sent = time.monotonic()
    try:
        _, err = proc.communicate(timeout=60)
        # promptly, even with a worker deep in a long chunk: the parent stops it, not waits
        # for it (a parent blocked in a pipe read once took minutes: the signal had gone to
        # another of its threads)
        assert time.monotonic() - sent < 20
    except subprocess.TimeoutExpired:  # say what was left running, then clean up
        alive = subprocess.run(["ps", "-o", "pid,stat,etime,args", "-g", str(proc.pid)],
                               capture_output=True, text=True).stdout
        os.killpg(proc.pid, signal.SIGKILL)
        _, err = proc.communicate()
        pytest.fail(f"still running 60 s after Ctrl-C (a generation had finished before it: "
                    f"{started}); processes of the group:\n{alive}\nstderr:\n{err}")
    assert proc.returncode == 130
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert err.startswith("interrupted after generation ")
    assert err.rstrip().endswith(f"continue with: evosub resume {out}")
    assert run("resume", str(out), "--generations", "1", "-q").returncode == 0

