"""``evosub replay``: run an architecture in its world and write what happened.

Writes ``episode.csv`` (pose, channels, commands, ``winner.<actuator>`` and
``activation.<module>`` per step), ``trajectory.png`` coloured by the module
holding the wheels, ``activity.png`` (every module's activation and who held
the wheels) and, with ``gif``, ``episode.gif``. With ``trace``, also the inside
of every module whose generator has internal state (``Generator.trace()``):
``trace.csv`` and ``trace_<module>.png`` (:mod:`evosub.plots.trace`).
"""

from __future__ import annotations

import csv
import io
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evosub.arbitration import Controller
from evosub.commands.arguments import REPLAY_ENGINE
from evosub.commands.episode import EpisodeTrace, run_episode
from evosub.commands.progress import ProgressDisplay
from evosub.errors import SpecError
from evosub.files import write_text
from evosub.plots.trace import trace_png
from evosub.plots.trajectory import (
    activity_png,
    caption_frame,
    scene_frame,
    trajectory_png,
    trials_png,
    write_gif,
)
from evosub.spec.experiment import Experiment
from evosub.worlds.behaviour import Behaviour, BehaviourMeter
from evosub.worlds.episode import single_trial
from evosub.worlds.recorder import EpisodeRecorder
from evosub.worlds.scene import SceneSpec

logger = logging.getLogger("evosub")

class StateTrace:
    """Every traceable generator's state after each control step, for one batch entry.

    Fed from ``run_episode``'s ``on_step`` hook only, so it neither knows nor cares how the
    episode is cut into epochs and trials: rows are numbered by the calls it receives.
    A generator traces if its ``trace()`` returns anything (the base class returns ``{}``).
    """

    def __init__(self, controller: Controller, entry: int = 0, robot: int = 0) -> None:
        self.controller = controller
        self.entry = entry
        self.robot = robot
        self.series: dict[str, dict[str, list[np.ndarray]]] = {}
        self.floor: list[float] = []

    def record(self, obs: dict[str, np.ndarray]) -> None:
        """Append the state every generator reports now, and the floor sensor if any."""
        for module in self.controller.modules:
            for quantity, values in module.generator.trace().items():
                a = np.asarray(values, dtype=float)
                if a.ndim == 0 or a.shape[0] <= self.entry:
                    raise ValueError(
                        f"module {module.name!r}: trace()[{quantity!r}] has shape {a.shape}, "
                        f"not batch-first with entry {self.entry}"
                    )
                row = a.reshape(a.shape[0], -1)[self.entry].copy()
                rows = self.series.setdefault(module.name, {}).setdefault(quantity, [])
                if rows and rows[0].shape != row.shape:
                    raise ValueError(
                        f"module {module.name!r}: trace()[{quantity!r}] changed width "
                        f"from {rows[0].size} to {row.size} during the episode"
                    )
                rows.append(row)
        if "floor" in obs:
            self.floor.append(float(np.asarray(obs["floor"])[self.entry, self.robot].ravel()[0]))

    def matrices(self, module: str) -> dict[str, np.ndarray]:
        """``quantity → (steps, n)`` for one traced module."""
        return {q: np.array(rows) for q, rows in self.series[module].items()}

    def csv_text(self, dt: float) -> str:
        """``step, time`` and one ``<module>.<quantity>.<index>`` column per component."""
        blocks = [(f"{m}.{q}", np.array(rows)) for m, qs in self.series.items()
                  for q, rows in qs.items()]
        steps = len(blocks[0][1])
        if any(len(b) != steps for _, b in blocks):
            raise ValueError("traced modules recorded different numbers of steps")
        header = ["step", "time"] + [f"{n}.{i}" for n, b in blocks for i in range(b.shape[1])]
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(header)
        table = np.concatenate([b for _, b in blocks], axis=1)
        for k in range(steps):
            writer.writerow([k, round(k * dt, 6), *map(repr, table[k].tolist())])
        return out.getvalue()

    def write(self, folder: Path, dt: float, title: str) -> list[Path]:
        """``trace.csv`` and one ``trace_<module>.png`` per traced module; nothing if none."""
        if not self.series:
            untraced = ", ".join(f"{m.name} ({type(m.generator).__name__})"
                                 for m in self.controller.modules)
            logger.warning(
                "--trace: no module has a generator with internal state to trace "
                "(%s); trace.csv and trace_*.png not written", untraced,
            )
            return []
        files = [write_text(folder / "trace.csv", self.csv_text(dt))]
        by_name = {m.name: m for m in self.controller.modules}
        floor = np.array(self.floor) if self.floor else None
        for name in self.series:
            files.append(trace_png(
                folder / f"trace_{name}.png", by_name[name].generator, self.matrices(name), dt,
                floor=floor, title=f"{title}: {name} ({type(by_name[name].generator).__name__})",
            ))
        return files


@dataclass(frozen=True)
class ReplaySummary:
    """What ``evosub replay`` reports about its episode.

    ``charger_visits``, ``grasps`` and ``objects_outside`` are the behaviour meter's
    (:mod:`evosub.worlds.behaviour`), copied out for callers that read them by name;
    ``objects_outside`` counts grasped objects released outside the arena, as the collect
    task's bonus does.
    """

    files: list[Path]
    steps: int
    seconds: float
    collisions: int
    battery_min: float
    battery_empty_steps: int
    charger_visits: int
    share: dict[str, float]  # fraction of steps each module held the wheels
    grasps: int = 0
    objects_outside: int = 0
    trials: tuple[dict, ...] = ()  # per trial: reward zone, steps on it, ended on it
    objects: bool = False  # the world has objects to collect
    behaviour: Behaviour | None = None  # the meter's result, one entry

    def lines(self, name: str) -> list[str]:
        """What ``evosub replay`` prints about the episode."""
        share = ", ".join(f"{k or 'nobody'} {v:.0%}" for k, v in self.share.items())
        out = [
            f"{name}: {self.steps} steps ({self.seconds:.0f} s), {self.charger_visits} charger "
            f"visit(s), battery never below {self.battery_min:.2f}, {self.battery_empty_steps} "
            f"step(s) empty, {self.collisions} step(s) touching",
            f"  wheels held by: {share}",
        ]
        if self.behaviour is not None:
            out += self.behaviour.lines(0)
        for t in self.trials:
            out.append(f"  trial {t['trial'] + 1}: reward {t['reward'] or '-'}, {t['on_reward']} "
                       f"of {t['steps']} steps on it, ended {'on' if t['ended_on'] else 'off'} it"
                       + (", killed by poison" if t["poisoned"] else ""))
        return out


def check_epoch(epoch: int, epochs: int, name: str) -> None:
    """``--epoch`` must name an epoch the experiment has: a flag that does not apply is an
    error, never silently played as something else."""
    if epoch >= epochs:
        raise SpecError("--epoch", 0, "", f"{name} has {epochs} epoch(s) per episode "
                                          f"(expected 0 to {epochs - 1}, got {epoch})")


def replay(
    experiment: Experiment,
    out: str | Path,
    seed: int | None = None,
    steps: int | None = None,
    gif: bool = False,
    controller: Controller | None = None,
    trace: bool = False,
    epoch: int = 0,
    engine: str | None = None,
    display: ProgressDisplay | None = None,
) -> ReplaySummary:
    """Run one episode of ``experiment`` (or of ``controller`` in its world) and record it.

    The episode is one epoch of the experiment's trials (epoch index ``epoch``), exactly as
    evolution played it; ``steps`` replaces that by a single trial of ``steps``. An epoch of
    several trials also gets ``trials.png`` (x over time and the path of every trial).
    With ``trace``, generators' internal states are recorded too (:class:`StateTrace`); an
    architecture without any is logged as a warning, and no trace files are written.
    ``display`` shows the episode's steps and the GIF's frames as they go.
    """
    check_epoch(epoch, experiment.plan().epochs, experiment.path.name)
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    plan = experiment.plan() if steps is None else single_trial(steps)
    steps = plan.steps
    seed = experiment.spec.episode.seed if seed is None else seed
    reward_zones = plan.reward.zones if plan.reward is not None else ()
    now = {"trial": "0", "reward": ""}
    scene = experiment.world
    if not isinstance(scene, SceneSpec):
        raise TypeError("replay records a robot in a scene; the cart-pole has none")
    with experiment.make_world(batch=1, engine=engine or REPLAY_ENGINE) as world:
        ctl = controller if controller is not None else experiment.make_controller()
        dt = scene.control_dt
        meter = BehaviourMeter(scene, 1, steps=steps)
        meter_trial, meter_step = meter.hooks(world)

        def on_trial(trial: int, side: np.ndarray) -> None:
            now["trial"] = str(trial)
            now["reward"] = reward_zones[int(side[0])] if reward_zones else ""
            meter_trial(trial, side)

        frames_every = max(1, int(round(0.3 / dt))) if gif else 0
        renderer = None
        captions: list[str] = []  # one per frame: time, battery, the module driving the wheels

        def caption() -> str:
            row = recorder.rows[-1]
            battery = f"  battery {float(row['battery']):.2f}" if "battery" in row else ""
            return (f"t {float(row['time']):.1f} s{battery}  "
                    f"wheels: {row.get('winner.wheels') or 'nobody'}")

        if not hasattr(world, "client_ids"):  # an engine without a renderer: matplotlib

            def renderer() -> np.ndarray:
                objects = world.object_positions()[0] if scene.objects else None
                return scene_frame(scene, world.poses()[0], objects, caption())

        recorder = EpisodeRecorder(world, frames_every=frames_every, renderer=renderer)
        tick = None if display is None else display.counter("replay", steps, "steps")
        activations = EpisodeTrace()
        states = StateTrace(ctl) if trace else None

        def record(t: int, obs: dict[str, np.ndarray], commands: dict[str, np.ndarray]) -> None:
            labels = {f"winner.{r}": names[0] for r, names in ctl.winner_names().items()}
            labels.update(now)
            assert ctl.info is not None
            labels.update(
                {f"activation.{n}": f"{a:.4f}" for n, a in zip(ctl.names, ctl.info.activations[0])}
            )
            recorder.record(obs, {r: c[:, None] for r, c in commands.items()}, labels)
            if renderer is None and len(recorder.frames) > len(captions):
                captions.append(caption())  # pybullet drew the frame: caption it when written
            if tick is not None:
                tick(t + 1)
            meter_step(t, obs, commands)
            if states is not None:
                states.record(obs)

        run_episode(world, ctl, [seed], plan=plan, epochs=[epoch], on_step=record,
                    trace=activations, on_trial=on_trial)
        behaviour = meter.result()
        files = [write_text(folder / "episode.csv", recorder.csv_text())]
        path = recorder.path()
        wheel_winners = recorder.labels["winner.wheels"]
        files.append(trajectory_png(
            folder / "trajectory.png", scene, path[:, :2], dt, labels=wheel_winners,
            title=f"{experiment.spec.name}: path coloured by the module driving the wheels",
            objects=world.object_positions()[0] if scene.objects else None,
            label_order=ctl.names,
        ))
        files.append(activity_png(
            folder / "activity.png", ctl.names, activations.activation_matrix(), wheel_winners, dt,
            title=f"{experiment.spec.name}: module activations, seed {seed}",
        ))
        if display is not None:
            display.finish()
        if gif:
            fps = min(20.0, 1.0 / (frames_every * dt))
            frames = recorder.frames
            if captions:
                count = None if display is None else display.counter(
                    "GIF frames", len(frames), "frames")
                frames = []
                for k, (frame, text) in enumerate(zip(recorder.frames, captions)):
                    frames.append(caption_frame(frame, text))
                    if count is not None:
                        count(k + 1)
                if display is not None:
                    display.finish()
            files.append(write_gif(folder / "episode.gif", frames, fps=fps))
        kinds = {z.name: z.kind for z in scene.zones}
        trials = _trials(recorder, plan.trials, kinds)
        if plan.trials > 1:
            files.append(trials_png(
                folder / "trials.png", scene, path[:, :2],
                [int(k) for k in recorder.labels["trial"]], recorder.labels["reward"], dt,
                title=f"{experiment.spec.name}: epoch {epoch} of {plan.trials} trials, "
                      f"seed {seed}",
            ))
        if states is not None:
            files += states.write(folder, dt, f"{experiment.spec.name}, seed {seed}")
    battery = recorder.column("battery").astype(float)
    counts = {n: wheel_winners.count(n) / len(wheel_winners) for n in (*ctl.names, "")}
    return ReplaySummary(
        files=files,
        steps=steps,
        seconds=steps * dt,
        collisions=int(recorder.column("collision").astype(int).sum()),
        battery_min=float(battery.min()),
        battery_empty_steps=int(np.sum(battery <= 0.0)),
        charger_visits=int(behaviour.charger_visits[0]),
        share={k: v for k, v in counts.items() if v > 0},
        grasps=int(behaviour.grasps[0]),
        objects_outside=int(behaviour.objects_outside[0]),
        trials=trials,
        objects=bool(scene.objects),
        behaviour=behaviour,
    )


def _trials(recorder: EpisodeRecorder, n: int, kinds: dict[str, str]) -> tuple[dict, ...]:
    """Per trial: its reward zone, steps on it, whether it ended on it, poison."""
    if n < 2 and not any(recorder.labels["reward"]):
        return ()
    trial = np.array([int(k) for k in recorder.labels["trial"]])
    reward = np.array(recorder.labels["reward"])
    zone = recorder.column("zone").astype(str)
    out = []
    for k in range(n):
        rows = np.flatnonzero(trial == k)
        if rows.size == 0:
            continue
        on = zone[rows] == reward[rows]
        poisoned = any(kinds.get(z) == "poison" for z in zone[rows])
        out.append({"trial": k, "reward": str(reward[rows[0]]), "steps": int(rows.size),
                    "on_reward": int(on.sum()), "ended_on": bool(on[-1]),
                    "poisoned": poisoned})
    return tuple(out)
