"""Every command's arguments, and the argparse types that refuse bad flags before any work.

This module imports nothing but the standard library: the CLI builds its whole parser from it
on every start, so ``evosub validate`` and ``evosub --help`` never load the evolution
machinery, matplotlib or pybullet (each command's handler in :mod:`evosub.cli` imports its own
module when it runs). A flag argparse refuses is one ``usage`` line and a message naming what
was expected, exit status 2.
"""

from __future__ import annotations

import argparse
import math
import typing
from collections.abc import Callable, Mapping
from typing import Any

REPLAY_ENGINE = "pybullet"
"""Replays run on the physics reference (and its renderer) unless told otherwise: what a
champion evolved on the kinematic engine does in pybullet is the question a replay answers."""

ASSESS_EPISODES = 20
FIRST_SEED = 1000
"""Episode seeds from here on: evolution's episodes are ``SeedSequence([run seed, generation,
individual, trial])``, validation's fresh spawns; a plain integer seed is never one of them."""

MAX_SEED = 2**63 - 1
"""numpy's seeds are non-negative; beyond 63 bits a seed is a typo, not a choice."""
MAX_COUNT = 10**9
"""Generations, steps, episodes, robots: a count above a billion would never finish here."""

Handler = Callable[[argparse.Namespace], int]


class Parser(argparse.ArgumentParser):
    """argparse, but a bad flag is one line (``evosub evolve: --workers: expected …``), exit 2.

    argparse's own report is the usage block and then the message; the promise for every bad
    input is a single line, and ``--help`` still shows the usage.
    """

    def error(self, message: str) -> typing.NoReturn:
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _integer(text: str, low: int, high: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected an integer from {low} to {high}, got {text!r}") from None
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"expected an integer from {low} to {high}, got {value}")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1 (and at most :data:`MAX_COUNT`): a count of something."""
    return _integer(text, 1, MAX_COUNT)


def epoch_index(text: str) -> int:
    """An epoch index, 0 or more."""
    return _integer(text, 0, MAX_COUNT)


def seed(text: str) -> int:
    """A seed: an integer from 0 to :data:`MAX_SEED` (numpy refuses negative seeds)."""
    return _integer(text, 0, MAX_SEED)


def positive_float(text: str) -> float:
    """A finite number > 0 (seconds, thresholds of time)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}") from None
    if not (math.isfinite(value) and 0 < value <= 1e9):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text}")
    return value


def finite_float(text: str) -> float:
    """A finite number (a reference line on a plot)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text}")
    return value


def add_commands(sub: Any, handlers: Mapping[str, Handler]) -> None:
    """Register every command on the CLI's subparsers; ``handlers[name]`` runs command name."""
    p = sub.add_parser("evolve", help="evolve an experiment's architecture, stage by stage")
    p.add_argument("file", help="an experiment YAML file (or a stock experiment name)")
    p.add_argument("--out", default=None, help="run folder (default runs/<experiment name>)")
    p.add_argument("--seed", type=seed, default=None, help="run seed (evolution.seed)")
    p.add_argument("--seeds", default=None, metavar="LIST",
                   help="a sweep: one run per seed (e.g. 0-9 or 0,3,7) in OUT/seed-S, and a "
                        "summary; re-running it skips finished seeds")
    p.add_argument("--lockstep", action="store_true",
                   help="with --seeds: evolve the seeds together, every generation's genomes "
                        "of all of them evaluated as one batch (the same run folders; much "
                        "faster on the kinematic engine)")
    p.add_argument("--generations", type=positive_int, default=None,
                   help="generations of every stage")
    p.add_argument("--population", type=positive_int, default=None, help="population size")
    _backend_options(p)
    p.add_argument("--stage", default=None, help="stop after this stage")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE",
                   help="change one setting, e.g. evolution.trials=2 (repeatable)")
    p.add_argument("--force", action="store_true", help="replace a run already in --out")
    _allow_module(p)
    p.set_defaults(func=handlers["evolve"])

    p = sub.add_parser("resume", help="continue a run from its last good checkpoint")
    p.add_argument("dir", help="run folder")
    p.add_argument("--generations", type=positive_int, default=None,
                   help="new budget of the stage in progress (and later stages)")
    _backend_options(p)
    _allow_module(p)
    p.set_defaults(func=handlers["resume"])

    p = sub.add_parser("plot", help="fitness curves of one or more run folders")
    p.add_argument("dirs", nargs="+",
                   help="run folders (several: median and IQR), or one sweep folder")
    p.add_argument("-o", "--output", default=None,
                   help="PNG (default DIR/fitness.png, or fitness.png for several runs)")
    p.add_argument("--threshold", type=finite_float, action="append",
                   help="reference line (repeatable)")
    p.add_argument("--title", default=None, help="figure title")
    p.set_defaults(func=handlers["plot"])

    p = sub.add_parser("assess", help="a run's champion on fresh episodes: fitness and "
                       "behaviour (coverage, charger, laps, objects) per episode")
    p.add_argument("dir", help="run folder")
    p.add_argument("--episodes", type=positive_int, default=ASSESS_EPISODES,
                   help=f"fresh episodes, played in one batch (default {ASSESS_EPISODES})")
    p.add_argument("--engine", default=REPLAY_ENGINE,
                   help=f"engine to play on (default {REPLAY_ENGINE}, the physics reference)")
    p.add_argument("--first-seed", type=seed, default=FIRST_SEED,
                   help=f"seed of episode 0; episode i has seed S+i (default {FIRST_SEED})")
    _allow_module(p)
    p.set_defaults(func=handlers["assess"])

    p = sub.add_parser("ciao", help="a co-evolution run's master tournament (every "
                       "generation's champion against every other-role champion) and its "
                       "relative-performance index")
    p.add_argument("dir", help="run folder of a roles experiment")
    p.add_argument("--trials", type=positive_int, default=1,
                   help="tournaments per pair of champions (default 1)")
    p.add_argument("--every", type=positive_int, default=1,
                   help="every n-th generation's champion of each role (default 1: all)")
    p.add_argument("--engine", default=None, help="engine to play on (default: the run's)")
    p.add_argument("-o", "--output", default=None, help="PNG (default DIR/ciao.png; the CSV "
                   "beside it)")
    _allow_module(p)
    p.set_defaults(func=handlers["ciao"])

    p = sub.add_parser("study", help="train in each world and in all of them; test everywhere")
    p.add_argument("file", help="a study file (experiments/coverage_study.yaml)")
    p.add_argument("--out", help="the study's folder (default runs/<study name>)")
    _backend_options(p)
    p.add_argument("--report", action="store_true",
                   help="only test the champions so far and write the table and figures")
    _allow_module(p)
    p.set_defaults(func=handlers["study"])

    p = sub.add_parser("validate", help="check an experiment, scene or robot model file")
    p.add_argument("file", help="a YAML file, or a stock experiment, scene or robot name")
    _allow_module(p)
    p.set_defaults(func=handlers["validate"])

    p = sub.add_parser("replay", help="run an architecture (or a run's champion) and record it")
    p.add_argument("file", help="an experiment YAML file, a stock experiment name, or a run folder")
    p.add_argument("--out", default=None, help="output folder (default DIR/replay for a run)")
    p.add_argument("--seed", type=seed, default=None, help="episode seed (default: the file's)")
    p.add_argument("--steps", type=positive_int, default=None,
                   help="one trial of this many control steps (default: the file's episode)")
    p.add_argument("--epoch", type=epoch_index, default=0,
                   help="which epoch of the episode to play (its reward side; default 0)")
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    p.add_argument("--engine", default=None,
                   help="engine to replay on (default pybullet, the physics reference; "
                        "a fleet run: its episode.engine)")
    p.add_argument(
        "--trace",
        action="store_true",
        help="also record the generators' internal state: trace.csv, trace_<module>.png",
    )
    _allow_module(p)
    p.set_defaults(func=handlers["replay"])

    p = sub.add_parser("graph", help="draw an architecture's (or a run's champion's) graph")
    p.add_argument("file", help="an experiment YAML file, a stock experiment name, or a run folder")
    p.add_argument("-o", "--output", default=None,
                   help="PNG to write (default graph.png, or DIR/graph.png for a run)")
    _allow_module(p)
    p.set_defaults(func=handlers["graph"])

    p = sub.add_parser("pretrain", help="train an architecture's adaptive modules alone")
    p.add_argument("file", help="an experiment YAML file (or a stock experiment name)")
    p.add_argument("--out", default="runs/pretrain", help="folder for <module>.json")
    p.add_argument("--steps", type=positive_int, default=None,
                   help="one trial of this many control steps (default: the file's episode)")
    p.add_argument("--epoch", type=epoch_index, default=0,
                   help="which epoch of the episode to play (its reward side; default 0)")
    p.add_argument("--batch", type=positive_int, default=8,
                   help="robots trained side by side (default 8)")
    p.add_argument("--seed", type=seed, default=None, help="seed (default: the file's)")
    p.add_argument("--module", action="append", help="only this module (repeatable)")
    _allow_module(p)
    p.set_defaults(func=handlers["pretrain"])

    p = sub.add_parser("export", help="write an architecture (or a run's champion) as JSON "
                                      "for embedding")
    p.add_argument("file", help="an experiment YAML file, a stock experiment name, or a run "
                                "folder")
    p.add_argument("-o", "--output", default="controller.json", help="JSON file to write")
    _allow_module(p)
    p.set_defaults(func=handlers["export"])

    p = sub.add_parser("demo", help="drive a scripted Braitenberg robot and record it")
    p.add_argument("--out", default="runs/demo", help="output folder (default: runs/demo)")
    p.add_argument("--scene", default="recharge", help="stock scene name or YAML path")
    p.add_argument("--seconds", type=positive_float, default=60.0,
                   help="simulated seconds (default 60)")
    p.add_argument("--seed", type=seed, default=0, help="episode seed (default 0)")
    p.add_argument("--no-gif", action="store_true", help="skip the GIF")
    p.set_defaults(func=handlers["demo"])

    p = sub.add_parser("ros2", help="run an evolved controller as a ROS 2 node (evosub[ros2])",
                       description="Subscribe to <prefix>/<channel> (std_msgs/Float64MultiArray),"
                       " step the controller, publish cmd_vel (geometry_msgs/Twist) and "
                       "<prefix>/wheels; parameters and topics: docs/adapters.md.")
    p.add_argument("controller", help="a run folder, its champion.json, or a controller.json")
    p.add_argument("ros_args", nargs=argparse.REMAINDER,
                   help="--ros-args -p mode:=lockstep -p control_dt:=0.5 -r cmd_vel:=... ")
    p.set_defaults(func=handlers["ros2"])


def _backend_options(p: argparse.ArgumentParser) -> None:
    """``--workers``, ``--backend``, ``--address``: where the evaluations run (never what they
    give: every backend and worker count scores the same)."""
    p.add_argument("--workers", type=positive_int, default=1,
                   help="worker processes, or Ray actors with --backend ray (default 1)")
    p.add_argument("--backend", default="process",
                   help="process (default: in process, or a pool for --workers > 1) or ray")
    p.add_argument("--address", default=None,
                   help="with --backend ray: the cluster to join (auto, or ray://HOST:10001; "
                   "default: a local Ray started for the run)")


def _allow_module(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--allow-module", action="append", default=[], metavar="PACKAGE",
        help="let files name user classes ('package.module:Class') from this package "
             "(repeatable; also EVOSUB_ALLOW_MODULES, comma-separated)")
