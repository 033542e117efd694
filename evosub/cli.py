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
from evosub.commands.arguments import Parser, add_commands
from evosub.errors import EvaluationsFailedError, SpecError
from evosub.pipes import quiet_exit, stdout_closed
from evosub.registry import allow_packages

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


def _replay(args: argparse.Namespace) -> int:
    from evosub.commands.progress import ProgressDisplay
    from evosub.commands.replay import replay
    from evosub.commands.runs import run_replay
    from evosub.spec.experiment import load_experiment
    from evosub.spec.stock import run_folder_or_experiment

    if run_folder_or_experiment(args.file) == "run":
        return run_replay(args)
    if args.out is None:
        print("evosub replay: --out is required for an experiment file", file=sys.stderr)
        return EXIT_BAD_INPUT
    experiment = load_experiment(args.file)
    result = replay(experiment, args.out, seed=args.seed, steps=args.steps, gif=args.gif,
                    trace=args.trace, epoch=args.epoch, engine=args.engine,
                    display=ProgressDisplay(quiet=args.quiet, verbose=args.verbose))
    for line in result.lines(experiment.spec.name):
        print(line)
    for f in result.files:
        print(f"  wrote {f}")
    return 0


def _graph(args: argparse.Namespace) -> int:
    from evosub.commands.runs import run_graph
    from evosub.plots.graph import graph_png
    from evosub.spec.experiment import load_experiment
    from evosub.spec.stock import run_folder_or_experiment

    if run_folder_or_experiment(args.file) == "run":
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
    from evosub.commands.progress import ProgressDisplay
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
            display=ProgressDisplay(quiet=args.quiet, verbose=args.verbose),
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
    from evosub.commands.export import export_experiment, export_run
    from evosub.spec.experiment import load_experiment
    from evosub.spec.stock import run_folder_or_experiment

    if run_folder_or_experiment(args.file) == "run":
        path = export_run(args.file, args.output)
        what = "the run's champion"
    else:
        path = export_experiment(load_experiment(args.file), args.output)
        what = "the architecture as written"
    print(f"wrote {path}: {what} (load it with evosub.arbitration.Controller.from_dict)")
    return 0


def _evolve(args: argparse.Namespace) -> int:
    from evosub.commands.runs import cmd_evolve

    return cmd_evolve(args)


def _resume(args: argparse.Namespace) -> int:
    from evosub.commands.runs import cmd_resume

    return cmd_resume(args)


def _plot(args: argparse.Namespace) -> int:
    from evosub.commands.runs import cmd_plot

    return cmd_plot(args)


def _ciao(args: argparse.Namespace) -> int:
    from evosub.commands.coevo import cmd_ciao

    return cmd_ciao(args)


def _assess(args: argparse.Namespace) -> int:
    from evosub.commands.assess import cmd_assess

    return cmd_assess(args)


def _study(args: argparse.Namespace) -> int:
    from evosub.commands.prepare import prepare_experiment
    from evosub.commands.study import run_study
    from evosub.spec.study import load_study

    study = load_study(args.file)
    out = args.out or f"runs/{study.spec.name}"
    say = (lambda _: None) if args.quiet else (lambda m: print(m, file=sys.stderr, flush=True))
    written = run_study(study, out, prepare_experiment, workers=args.workers,
                        report_only=args.report, say=say, backend=args.backend,
                        address=args.address)
    for f in written:
        print(f"  wrote {f}")
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = Parser(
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
    add_commands(sub, {
        "evolve": _evolve, "resume": _resume, "plot": _plot, "assess": _assess,
        "study": _study, "validate": _validate, "replay": _replay, "graph": _graph,
        "pretrain": _pretrain, "export": _export, "demo": _demo, "ros2": _ros2,
        "ciao": _ciao,
    })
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
    try:
        return _main(argv)
    except BrokenPipeError:  # the help, a command's output, or the final flush
        if not stdout_closed():
            raise  # another pipe (a worker's), not the reader of our output gone
        return quiet_exit()


def _main(argv: list[str] | None) -> int:
    args = _parser().parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    _log_to_stderr(logging.INFO if args.verbose else logging.WARNING)
    if getattr(args, "allow_module", None):
        allow_packages(args.allow_module)
    try:
        code = func(args)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's exit
        return code
    except SpecError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except EvaluationsFailedError as exc:  # the tracebacks are logged already
        print(f"evosub: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


class _StderrHandler(logging.Handler):
    """Writes to whatever ``sys.stderr`` is when a record arrives (tests swap it)."""

    def emit(self, record: logging.LogRecord) -> None:
        if record.name.startswith("evosub.progress"):
            return  # the progress display has shown it already; the run's log keeps it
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
