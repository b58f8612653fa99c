"""The ``oceanchat`` command line.

Each layer contributes its commands from its own ``commands.py``; this module assembles them, holds
``pilot``, and turns every mistake in input into a one-line message with exit code 2: an
:class:`~oceanchat.core.errors.OceanChatError`, a usage error (an unknown option or command, a value of
the wrong type, a missing option), a file that is not UTF-8.

Exit codes: 0 done; 1 a command's own failure (``tasks plan`` finding no plan; ``pilot``: the mission
was flown but did not succeed - a task failed or was not verified, a collision, an abort, the time
limit); 2 bad input; 3 the language layer needs the operator (``pilot``: a clarification or a
refusal); 130 interrupted.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from oceanchat.core.errors import ConfigError, OceanChatError

EXIT_MISSION_FAILED = 1  # pilot: flown, but not a success (the summary says why)
EXIT_BAD_INPUT = 2
EXIT_NEEDS_OPERATOR = 3  # a clarification or refusal from the language layer
EXIT_INTERRUPTED = 130  # Ctrl-C
STOPPED_BY_OPERATOR = "stopped by the operator"
PILOT_BACKENDS = ("offline", "openai")  # `replay` needs a recorded file, which pilot does not take

def _root() -> None:
    """(A callback keeps `oceanchat` a group of commands even when only one is registered: typer runs a
    lone command as the app itself, which would read `oceanchat pilot ...` as pilot's argument.)"""


app = typer.Typer(
    name="oceanchat",
    help="Pilot an autonomous underwater vehicle in natural language, in a simulated ocean.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    callback=_root,
)


COMMAND_MODULES = (
    "oceanchat.world.commands",
    "oceanchat.vehicle.commands",
    "oceanchat.sim.commands",
    "oceanchat.tasks.commands",
    "oceanchat.language.commands",
    "oceanchat.bench.commands",
    "oceanchat.web.commands",
)
# which module holds a top-level command, so that `oceanchat pilot ...` does not import every layer
# (a second or two); a name missing here, or a stale entry, falls back to registering them all
_COMMAND_HOME = {
    "scenarios": "oceanchat.world.commands", "scenario": "oceanchat.world.commands",
    "vehicle": "oceanchat.vehicle.commands", "simulate": "oceanchat.sim.commands",
    "plot": "oceanchat.sim.commands", "tasks": "oceanchat.tasks.commands",
    "interpret": "oceanchat.language.commands", "eval": "oceanchat.language.commands",
    "bench": "oceanchat.bench.commands", "serve": "oceanchat.web.commands",
}


def _register(argv: list[str] | None = None) -> None:
    """Attach the commands: ``pilot`` (here) and each layer's, imported lazily so that `--help` and a
    single command stay fast (only the layer of the command named in ``argv`` is imported)."""
    app.command("pilot")(pilot)
    args = sys.argv[1:] if argv is None else argv
    name = args[0] if args and not args[0].startswith("-") else None
    if name == "pilot":
        return
    home = _COMMAND_HOME.get(name or "")
    if home is not None:
        _register_module(home)
        if name in _registered_names():
            return
    for module_name in COMMAND_MODULES:
        _register_module(module_name)


def _register_module(module_name: str) -> None:
    import importlib

    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name == module_name:
            return  # that layer has no commands yet
        raise
    module.register(app)


def _registered_names() -> set[str]:
    names = {c.name for c in app.registered_commands} | {g.name for g in app.registered_groups}
    return {n for n in names if n}


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `oceanchat` script: the command's exit code (see the module docstring). A
    Ctrl-C anywhere in it, even while an error is being reported, is exit code 130, never a traceback."""
    try:
        return _main(argv)
    except KeyboardInterrupt:
        typer.secho("interrupted", err=True)
        return EXIT_INTERRUPTED


def _main(argv: list[str] | None) -> int:
    try:
        _register(argv)
        rv = app(args=argv, standalone_mode=False)  # returns the exit code of typer.Exit / Ctrl-C
    except OceanChatError as exc:
        return _error(str(exc))
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        typer.secho("aborted", err=True)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:
        typer.secho("interrupted", err=True)
        return EXIT_INTERRUPTED
    except UnicodeDecodeError as exc:  # a reader that does not say which file: still one line
        return _error(f"an input file is not UTF-8 text ({exc.reason} at byte {exc.start}): save it as UTF-8")
    except Exception as exc:
        if isinstance(exc, _click_exceptions()):
            return _usage_error(exc)
        raise
    return rv if isinstance(rv, int) and not isinstance(rv, bool) else 0


def _error(message: str) -> int:
    typer.secho(f"error: {' '.join(message.split())}", err=True, fg=typer.colors.RED)
    return EXIT_BAD_INPUT


def _click_exceptions() -> tuple[type[Exception], ...]:
    """The ClickException classes typer may raise: those of the click it uses (typer 0.2x vendors its
    own copy, ``typer._click``) and of the separate ``click`` package, when installed."""
    import typer as typer_mod

    found: list[type[Exception]] = [c for c in typer_mod.BadParameter.__mro__ if c.__name__ == "ClickException"]
    try:
        import click

        found.append(click.ClickException)
    except ImportError:  # pragma: no cover - typer without click
        pass
    return tuple(found)


def _usage_error(exc: Exception) -> int:
    """A usage error as one line, with where to read the usage ('no arguments' shows the help)."""
    ctx = getattr(exc, "ctx", None)
    if type(exc).__name__ == "NoArgsIsHelpError":
        text = str(exc).strip()  # the help (empty when rich has printed it already)
        if text:
            typer.echo(text, err=True)
        return EXIT_BAD_INPUT
    fmt = getattr(exc, "format_message", None)
    message = str(fmt() if callable(fmt) else exc).replace("Value error, ", "")
    where = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
    return _error(f"{message}{where}")


# ------------------------------------------------------------------------------------------ pilot
def pilot(
    command: Annotated[str, typer.Argument(help="What to do, in plain language.")] = "navigate through the canyon",
    scenario: Annotated[str, typer.Option(help="Scenario id (see `oceanchat scenarios`) or a scenario TOML file.")] = "canyon-v0",
    seed: Annotated[int, typer.Option(help="Seed for the world, sensor noise and currents.")] = 0,
    pipeline: Annotated[str, typer.Option(help="ltm (ours), lm (LLM-motion) or llm (LLM planning).")] = "ltm",
    backend: Annotated[str, typer.Option(help="Language backend: offline or openai.")] = "offline",
    out: Annotated[Path, typer.Option(help="Folder under which the run folder is created.")] = Path("runs"),
    max_time: Annotated[float | None, typer.Option(
        "--max-time", help="Simulated-time limit in seconds; default: twice the plan's estimate from the scene, "
                           "at least an hour.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary JSON only.")] = False,
    no_animation: Annotated[bool, typer.Option("--no-animation", help="Skip the GIF.")] = False,
    navigation: Annotated[str, typer.Option(
        help="auto (aided when the scenario's sensors have real errors), dead-reckoning, or aided "
             "(surface for GPS fixes when the estimate's error bound grows, and calibrate from them).")] = "auto",
) -> None:
    """Pilot the vehicle: command -> goal -> task plan -> motion plans -> autopilots, with replanning.

    Writes a run folder with events.jsonl (as it goes), trajectory.jsonl, summary.json, map.png (the
    belief map with planned and flown paths) and animation.gif. Exit code 0 when every task was done
    and verified, 1 when the mission was flown but did not succeed, 3 when the language layer asks a
    question or refuses. Ctrl-C stops the mission: summary.json says outcome "aborted", reason
    "stopped by the operator"; exit code 130.
    """
    import json

    from rich.console import Console
    from rich.live import Live
    from rich.table import Table

    from oceanchat.sim.recording import write_json

    # everything is checked before anything slow runs or any folder is made
    cfg = _pilot_config(command, scenario, seed, pipeline, backend, max_time, no_animation, navigation)
    check_scenario(scenario)
    out = ensure_folder(out, "--out")
    run_name = f"pilot-{scenario_slug(scenario)}-s{seed}-{pipeline}"

    console = Console(stderr=True)
    state: dict[str, Any] = {"time_s": 0.0, "distance_to_go_m": float("nan"), "task": "interpreting", "replans": 0}

    def table() -> Table:
        t = Table(title=f"{pipeline} on {scenario} (seed {seed})", show_header=False, expand=False)
        t.add_row("mission time", f"{state['time_s']:.0f} s")
        t.add_row("distance to go", f"{state['distance_to_go_m']:.0f} m")
        t.add_row("current task", str(state["task"]))
        t.add_row("replans", str(state["replans"]))
        return t

    if as_json:
        res, run_dir, interrupted = _fly(cfg, out, run_name)
    else:
        with Live(table(), console=console, refresh_per_second=2, transient=True) as live:

            def progress(p: dict[str, Any]) -> None:
                state.update(p)
                live.update(table())

            res, run_dir, interrupted = _fly(cfg, out, run_name, progress)
    if res is None or run_dir is None:  # Ctrl-C before the mission started: nothing was written
        console.print("interrupted before the mission started; no run folder was written")
        raise typer.Exit(EXIT_INTERRUPTED)
    s = res.summary
    if res.grid is not None and not interrupted:
        _pictures(res, run_dir, cfg, console, as_json)
    s = s | {"run_dir": str(run_dir)}
    write_json(run_dir / "summary.json", s)
    if as_json:
        typer.echo(json.dumps(s))
    else:
        colour = "green" if s["success"] else "red"
        console.print(
            f"[{colour}]{s['outcome']}[/] ({pipeline}) after {s['sim_time_s']:.0f} s of mission time, "
            f"{s['path_length_m']:.0f} m flown, {s['replans']} replans, {s['collisions']} collisions, "
            f"planning {s['planning_time_s']:.2f} s, wall {s['wall_time_s']:.1f} s"
        )
        if s.get("reason"):
            console.print(f"reason: {s['reason']}")
        if s.get("tasks"):
            console.print(_task_table(s["tasks"], Table))
        if s.get("constraints"):
            console.print(_limits_table(s["constraints"], Table))
        console.print(f"run folder: {run_dir}")
    if interrupted:
        raise typer.Exit(EXIT_INTERRUPTED)
    if s.get("goal_kind") in ("clarification", "refusal"):
        if not as_json:
            console.print(f"[yellow]the language layer needs the operator:[/] {s['reason']}")
        raise typer.Exit(EXIT_NEEDS_OPERATOR)
    if not s.get("success"):
        raise typer.Exit(EXIT_MISSION_FAILED)


def _task_table(tasks: list[dict[str, Any]], table_cls: Any) -> Any:
    """The goal's tasks as the vehicle judged them and as the evaluator verified them."""
    t = table_cls(title="tasks", show_lines=False)
    for col in ("#", "task", "vehicle says", "verified", "evidence"):
        t.add_column(col)
    for k, task in enumerate(tasks, 1):
        status = task.get("status", "?")
        ok = bool(task.get("verified"))
        why = task.get("verification") if status == "done" else task.get("reason")
        label = task.get("action", "?") + (f" {task['target']}" if task.get("target") else "")
        t.add_row(str(k), label, status, "[green]yes[/]" if ok else "[red]no[/]", str(why or ""))
    return t


def _limits_table(limits: list[dict[str, Any]], table_cls: Any) -> Any:
    """The operator's limits (``summary["constraints"]``) as the evaluator verified them on the true track."""
    t = table_cls(title="operator's limits", show_lines=False)
    for col in ("limit", "verified", "evidence"):
        t.add_column(col)
    for c in limits:
        t.add_row(f"{c.get('constraint', '?')} {c.get('limit', '')}", "[green]yes[/]" if c.get("verified") else "[red]no[/]",
                  str(c.get("verification") or ""))
    return t


def _pilot_config(command: str, scenario: str, seed: int, pipeline: str, backend: str, max_time: float | None,
                  no_animation: bool, navigation: str = "auto") -> Any:
    """The mission's configuration, checked; errors name the command-line option."""
    from oceanchat.harness import MissionConfig

    if backend == "replay":
        raise ConfigError("--backend", f"got {backend!r}; pilot takes {' or '.join(PILOT_BACKENDS)} "
                                       "(a recorded answer file is for `oceanchat interpret --backend replay`)")
    if not command.strip():
        raise ConfigError("command", "is empty: say what the vehicle should do, e.g. \"navigate through the canyon\"")
    options = {"seed": "--seed", "pipeline": "--pipeline", "backend": "--backend", "max_time_s": "--max-time",
               "navigation": "--navigation"}
    try:
        return MissionConfig(scenario=scenario, seed=seed, pipeline=pipeline, backend=backend, command=command,
                             max_time_s=max_time, run_dir=None, record_frames=not no_animation,
                             navigation=navigation)
    except ConfigError as exc:
        if exc.field in options:  # the same check, named as the user typed it
            raise ConfigError(options[exc.field], str(exc).removeprefix(f"{exc.field}: ")) from None
        raise


def check_scenario(ref: str) -> Any:
    """Resolve a scenario id or TOML path and check what can be checked cheaply (the schema; a DEM
    world's entry, exit and start against the grid) before a mission compiles planners and builds the
    world. Returns the :class:`~oceanchat.world.ScenarioSpec`."""
    from oceanchat.world.dem import check_points_in_dem
    from oceanchat.world.scenario import DemFileWorld, resolve_scenario

    spec = resolve_scenario(ref)
    w = spec.world
    if isinstance(w, DemFileWorld):
        start = spec.vehicle.start
        check_points_in_dem(w.path, {"world.entry_ne_m": w.entry_ne_m, "world.exit_ne_m": w.exit_ne_m,
                                     "vehicle.start": None if isinstance(start, str) else start},
                            w.resolution_m, spacing_m=w.spacing_m, variable=w.variable)
    return spec


def scenario_slug(ref: str) -> str:
    """A run folder's name for a scenario: the id, or the file stem for a path (``sites/dem.toml`` ->
    ``dem``), with anything but letters, digits, ``.``, ``_`` and ``-`` replaced: never a path."""
    text = str(ref)
    if text.endswith(".toml") or "/" in text or "\\" in text:
        text = re.split(r"[/\\]", text)[-1].removesuffix(".toml")
    slug = re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip(".-")[:64]
    return slug or "scenario"


def ensure_folder(path: Path, option: str) -> Path:
    """Create ``path`` (and parents) if needed and check that files can be written in it."""
    import os

    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(option, f"cannot create the folder {str(path)!r} ({exc.strerror or exc}): "
                                  "give a folder you can write to") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ConfigError(option, f"cannot write in {str(path)!r}: give a folder you can write to")
    return path


def _new_run_dir(out: Path, name: str) -> Path:
    from oceanchat.sim.recording import new_run_dir

    run_dir = new_run_dir(out, name)
    if run_dir.resolve().parent != out.resolve():  # the name is a slug: this cannot happen
        raise ConfigError("--out", f"the run folder {run_dir} is not directly inside {out}")
    return run_dir


class _OperatorStop:
    """While a mission flies, Ctrl-C asks it to stop between two control steps instead of raising
    KeyboardInterrupt wherever the interpreter happens to be: inside a compiled (numba) kernel that
    turned it into a SystemError traceback, and in other native code it could escape the handlers.
    A second Ctrl-C raises at once (for a step that hangs)."""

    def __init__(self) -> None:
        self.requested = False
        self._previous: Any = None

    def __enter__(self) -> _OperatorStop:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._on_sigint)
        return self

    def _on_sigint(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __exit__(self, *exc: object) -> None:
        import signal

        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def _fly(cfg: Any, out: Path, name: str,
         progress: Any = None) -> tuple[Any, Path | None, bool]:
    """Fly the mission as :func:`oceanchat.harness.run_mission` does, but make the run folder only once
    the world is built and the command interpreted, and turn Ctrl-C into an operator stop: the mission
    is evaluated and summary.json written (outcome ``aborted``, "stopped by the operator").
    Returns (result, run folder, interrupted); (None, None, True) for a Ctrl-C before the run folder."""
    from oceanchat.harness import Mission

    mission: Any = None
    run_dir: Path | None = None
    try:
        with _OperatorStop() as stop:
            mission = Mission(cfg)
            if not stop.requested:
                mission.interpret()
            if stop.requested:
                return None, None, True
            run_dir = _new_run_dir(out, name)
            early = mission.begin(run_dir=run_dir)
            if early is not None:
                return early, run_dir, stop.requested
            ctx = mission.ctx
            last_progress = time.perf_counter()
            while not stop.requested and mission.step():
                if progress is not None and time.perf_counter() - last_progress >= 1.0:
                    last_progress = time.perf_counter()
                    progress({"time_s": ctx.time_s, "distance_to_go_m": ctx.distance_to_go_m(), "task": ctx.task,
                              "replans": ctx.replans, "pipeline": cfg.pipeline})
            if stop.requested:
                return _stopped(mission, run_dir), run_dir, True
            return mission.finish(), run_dir, False
    except KeyboardInterrupt:  # a second Ctrl-C, or one outside the flight
        if mission is None or run_dir is None:
            return None, None, True
        return _stopped(mission, run_dir), run_dir, True
    finally:
        if mission is not None and mission.running:  # another exception on its way out
            mission.stop("interrupted")


def _stopped(mission: Any, run_dir: Path) -> Any:
    """The result of a mission the operator stopped (Ctrl-C), its summary.json written."""
    from types import SimpleNamespace

    from oceanchat.sim.recording import write_json

    try:
        if mission.ctx is not None:
            if mission.running:
                mission.stop(STOPPED_BY_OPERATOR)
            return mission.finish()
    except Exception:  # interrupted mid-step: fall back to the bare summary below
        pass
    summary = mission.base_summary | {
        "outcome": "aborted", "success": False, "reason": STOPPED_BY_OPERATOR, "sim_time_s": 0.0,
        "mission_time_s": 0.0, "wall_time_s": time.perf_counter() - mission.wall0, "path_length_m": 0.0,
        "planning_time_s": float(mission.planning_s), "replans": 0, "collisions": 0, "goal_kind": "goal",
    }
    write_json(run_dir / "summary.json", summary)
    return SimpleNamespace(summary=summary, grid=None)


def _pictures(res: Any, run_dir: Path, cfg: Any, console: Any, quiet: bool) -> None:
    from oceanchat.sim.simulator import Simulator
    from oceanchat.viz.animation import plot_belief_map, write_animation

    region = None
    if res.goal is not None:
        from oceanchat.language import scene_from_world

        sim = Simulator(cfg.scenario, cfg.seed)
        scene = scene_from_world(sim.world, sim.params)
        region = scene.canyons()[0] if scene.canyons() else None
    else:
        sim = None
    plot_belief_map(
        res.grid, run_dir / "map.png", flown_ned_m=res.trajectory_ned_m, nav_ned_m=res.nav_trajectory_ned_m,
        planned_paths=res.planned_paths,
        entry_ne_m=region.entry_ned_m if region is not None else None,
        exit_ne_m=region.exit_ned_m if region is not None else None,
        title=f"{res.summary['scenario']} seed {res.summary['seed']} {res.summary['pipeline']}: "
        f"{res.summary['outcome']} (belief map at the end)",
        landmarks=sim.world.landmarks if sim is not None else (), tasks=res.summary.get("tasks") or (),
        start_ne_m=sim.world.start_position_ned_m if sim is not None else None,
    )
    if res.frames and sim is not None:
        write_animation(res.frames, run_dir / "animation.gif", raycaster=sim.world.raycaster,
                        water_type=sim.world.water_type)
        if not quiet:
            console.print(f"animation: {len(res.frames)} frames")


if __name__ == "__main__":
    sys.exit(main())
