"""The ``evosub`` command line.

Every command that reads a user's file turns a bad one into a single line —
``FILE:LINE: key.path: what is wrong (expected …)`` — on stderr and exit
status 2, never a traceback.

Each command's handler imports what it needs when it runs (the only imports inside functions
in the package): ``evosub --help`` or ``evosub validate`` must not pay for loading pybullet and
matplotlib, and a command that never touches the simulator must not print pybullet's banner.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Callable

import numpy as np

from evosub import __version__
from evosub.errors import SpecError

EXIT_BAD_INPUT = 2


def _validate(args: argparse.Namespace) -> int:
    from evosub.commands.validate import validate_file

    kind = validate_file(args.file)
    print(f"ok ({kind})")
    return 0


def _demo(args: argparse.Namespace) -> int:
    from evosub.commands.demo import run_demo

    result = run_demo(
        args.out, scene=args.scene, seconds=args.seconds, seed=args.seed, gif=not args.no_gif
    )
    print(
        f"drove {result.steps} steps ({result.distance:.2f} m, {result.collisions} steps "
        f"touching a wall) in the {args.scene} arena"
    )
    for f in result.files:
        print(f"  wrote {f}")
    return 0


def _ros2(args: argparse.Namespace) -> int:
    from evosub.adapters.controllers import load_controller
    from evosub.adapters.ros2 import run_node

    load_controller(args.controller)  # a bad path is one line before ROS starts
    return run_node(args.controller, args.ros_args)


def _epoch_index(text: str) -> int:
    """``--epoch``: an epoch index, 0 or more (argparse reports anything else, exit 2)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {value}")
    return value


def _replay(args: argparse.Namespace) -> int:
    from evosub.commands.replay import replay
    from evosub.commands.runs import is_run_folder, run_replay
    from evosub.spec.experiment import load_experiment

    if is_run_folder(args.file):
        return run_replay(args)
    if args.out is None:
        print("evosub replay: --out is required for an experiment file", file=sys.stderr)
        return EXIT_BAD_INPUT
    experiment = load_experiment(args.file)
    result = replay(experiment, args.out, seed=args.seed, steps=args.steps, gif=args.gif,
                    trace=args.trace, epoch=args.epoch, engine=args.engine)
    for line in result.lines(experiment.spec.name):
        print(line)
    for f in result.files:
        print(f"  wrote {f}")
    return 0


def _graph(args: argparse.Namespace) -> int:
    from evosub.commands.runs import is_run_folder, run_graph
    from evosub.plots.graph import graph_png
    from evosub.spec.experiment import load_experiment

    if is_run_folder(args.file):
        return run_graph(args)
    experiment = load_experiment(args.file)
    controller = experiment.make_controller()
    present, evolvable = experiment.spec.architecture.link_states()
    drives = [m.drives for m in controller.modules]
    path = graph_png(
        args.output or "graph.png",
        controller.names,
        drives,
        present,
        evolvable,
        title=f"{experiment.spec.name}: inhibition graph",
    )
    print(f"wrote {path}")
    return 0


def _pretrain(args: argparse.Namespace) -> int:
    from evosub.commands.pretrain import pretrain
    from evosub.spec.experiment import load_experiment

    experiment = load_experiment(args.file)
    try:
        results = pretrain(
            experiment,
            args.out,
            steps=args.steps,
            batch=args.batch,
            seed=args.seed,
            modules=args.module,
        )
    except ValueError as exc:
        print(f"{args.file}: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for r in results:
        curve = " ".join(f"{v:+.2f}" for v in r.curve)
        accuracy = (
            ""
            if r.accuracy is None
            else f"; consolidated classifier: balanced accuracy {r.accuracy:.2f} on held-out probes"
        )
        print(f"{r.module}: performance {r.performance:+.2f}{accuracy}")
        print(f"  indicator every 100 steps: {curve}")
        print(f"  wrote {r.path}; in YAML, under the module:")
        for key, value in r.state.items():
            flat = np.round(np.asarray(value, dtype=float), 4).tolist()
            print(f"    pretrained: {{{key}: {flat}}}")
    return 0


def _export(args: argparse.Namespace) -> int:
    from evosub.commands.export import export_experiment
    from evosub.spec.experiment import load_experiment

    path = export_experiment(load_experiment(args.file), args.output)
    print(f"wrote {path} (load it with evosub.arbitration.Controller.from_dict)")
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="evosub",
        description="Evolved subsumption-style behaviour architectures for mobile robots.",
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"evosub {__version__}")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="warnings and errors only (no progress lines)")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="also log what evosub does (resumes, targets, workers)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from evosub.commands.runs import add_commands

    add_commands(sub)  # evolve, resume, plot
    from evosub.commands.assess import add_command as add_assess

    add_assess(sub)

    p = sub.add_parser("validate", help="check an experiment, scene or robot model file")
    p.add_argument("file", help="a YAML file, or a stock experiment, scene or robot name")
    p.set_defaults(func=_validate)

    p = sub.add_parser("replay", help="run an architecture (or a run's champion) and record it")
    p.add_argument("file", help="an experiment YAML file, a stock experiment name, or a run folder")
    p.add_argument("--out", default=None, help="output folder (default DIR/replay for a run)")
    p.add_argument("--seed", type=int, default=None, help="episode seed (default: the file's)")
    p.add_argument("--steps", type=int, default=None,
                   help="one trial of this many control steps (default: the file's episode)")
    p.add_argument("--epoch", type=_epoch_index, default=0,
                   help="which epoch of the episode to play (its reward side; default 0)")
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    p.add_argument("--engine", default=None,
                   help="engine to replay on (default pybullet, the physics reference)")
    p.add_argument(
        "--trace",
        action="store_true",
        help="also record the generators' internal state: trace.csv, trace_<module>.png",
    )
    p.set_defaults(func=_replay)

    p = sub.add_parser("graph", help="draw an architecture's (or a run's champion's) graph")
    p.add_argument("file", help="an experiment YAML file, a stock experiment name, or a run folder")
    p.add_argument(
        "-o",
        "--output",
        default=None,
        help="PNG to write (default graph.png, or DIR/graph.png for a run)",
    )
    p.set_defaults(func=_graph)

    p = sub.add_parser("pretrain", help="train an architecture's adaptive modules alone")
    p.add_argument("file", help="an experiment YAML file (or a stock experiment name)")
    p.add_argument("--out", default="runs/pretrain", help="folder for <module>.json")
    p.add_argument("--steps", type=int, default=None,
                   help="one trial of this many control steps (default: the file's episode)")
    p.add_argument("--epoch", type=_epoch_index, default=0,
                   help="which epoch of the episode to play (its reward side; default 0)")
    p.add_argument("--batch", type=int, default=8, help="robots trained side by side (default 8)")
    p.add_argument("--seed", type=int, default=None, help="seed (default: the file's)")
    p.add_argument("--module", action="append", help="only this module (repeatable)")
    p.set_defaults(func=_pretrain)

    p = sub.add_parser("export", help="write an architecture as JSON for embedding")
    p.add_argument("file", help="an experiment YAML file (or a stock experiment name)")
    p.add_argument("-o", "--output", default="controller.json", help="JSON file to write")
    p.set_defaults(func=_export)

    p = sub.add_parser("demo", help="drive a scripted Braitenberg robot and record it")
    p.add_argument("--out", default="runs/default", help="output folder (default: runs/default)")
    p.add_argument("--scene", default="recharge", help="stock scene name or YAML path")
    p.add_argument("--seconds", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--seed", type=int, default=0, help="episode seed (default 0)")
    p.add_argument("--no-gif", action="store_true", help="skip the GIF")
    p.set_defaults(func=_demo)

    p = sub.add_parser("ros2", help="run an evolved controller as a ROS 2 node (evosub[ros2])",
                       description="Subscribe to <prefix>/<channel> (std_msgs/Float64MultiArray),"
                       " step the controller, publish cmd_vel (geometry_msgs/Twist) and "
                       "<prefix>/wheels; parameters and topics: docs/adapters.md.")
    p.add_argument("controller", help="a run folder, its champion.json, or a controller.json")
    p.add_argument("ros_args", nargs=argparse.REMAINDER,
                   help="--ros-args -p mode:=lockstep -p control_dt:=0.5 -r cmd_vel:=... ")
    p.set_defaults(func=_ros2)
    for command in sub.choices.values():  # "--generation 2" must not pass for --generations
        command.allow_abbrev = False
        # -q / -v work after the command too; SUPPRESS keeps the global value when absent
        command.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                             help="warnings and errors only (no progress lines)")
        command.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                             help="also log what evosub does")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``evosub`` console script."""
    args = _parser().parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    _log_to_stderr(logging.INFO if args.verbose else logging.WARNING)
    try:
        return func(args)
    except SpecError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


class _StderrHandler(logging.Handler):
    """Writes to whatever ``sys.stderr`` is when a record arrives (tests swap it)."""

    def emit(self, record: logging.LogRecord) -> None:
        try:
            print(self.format(record), file=sys.stderr)
        except Exception:  # noqa: BLE001 - logging must never raise
            self.handleError(record)


def _log_to_stderr(level: int) -> None:
    """evosub's log records from ``level`` up (warnings: failed evaluations, damaged
    checkpoints; with ``-v`` also what it does) on stderr, one handler only."""
    log = logging.getLogger("evosub")
    handler = next((h for h in log.handlers if isinstance(h, _StderrHandler)), None)
    if handler is None:
        handler = _StderrHandler(level)
        handler.setFormatter(logging.Formatter("%(levelname)s: %(message)s"))
        log.addHandler(handler)
    handler.setLevel(level)
    if level < logging.WARNING and (log.level == logging.NOTSET or log.level > level):
        log.setLevel(level)


if __name__ == "__main__":
    raise SystemExit(main())
