"""`oceanchat pilot`: run one mission in closed loop and write its run folder."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

EXIT_NEEDS_OPERATOR = 3  # a clarification or refusal from the language layer


def register(app: typer.Typer) -> None:
    app.command("pilot")(pilot)


def pilot(
    command: Annotated[str, typer.Argument(help="What to do, in plain language.")] = "navigate through the canyon",
    scenario: Annotated[str, typer.Option(help="Scenario id (see `oceanchat scenarios`).")] = "canyon-v0",
    seed: Annotated[int, typer.Option(help="Seed for the world, sensor noise and currents.")] = 0,
    pipeline: Annotated[str, typer.Option(help="ltm (ours), lm (LLM-motion) or llm (LLM planning).")] = "ltm",
    backend: Annotated[str, typer.Option(help="Language backend: offline or openai.")] = "offline",
    out: Annotated[Path, typer.Option(help="Folder under which the run folder is created.")] = Path("runs"),
    max_time: Annotated[float, typer.Option("--max-time", help="Simulated-time limit in seconds.")] = 3600.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary JSON only.")] = False,
    no_animation: Annotated[bool, typer.Option("--no-animation", help="Skip the GIF.")] = False,
) -> None:
    """Pilot the vehicle: command -> goal -> task plan -> motion plans -> autopilots, with replanning.

    Writes a run folder with events.jsonl (as it goes), trajectory.jsonl, summary.json, map.png (the
    belief map with planned and flown paths) and animation.gif. Exit code 3 when the language layer
    asks a question or refuses.
    """
    from rich.console import Console
    from rich.live import Live
    from rich.table import Table

    from oceanchat.harness.mission import MissionConfig, run_mission
    from oceanchat.sim.recording import new_run_dir, write_json

    console = Console(stderr=True)
    run_dir = new_run_dir(out, f"pilot-{scenario}-s{seed}-{pipeline}")
    cfg = MissionConfig(scenario=scenario, seed=seed, pipeline=pipeline, backend=backend, command=command,
                        max_time_s=max_time, run_dir=run_dir, record_frames=not no_animation)
    state: dict[str, Any] = {"time_s": 0.0, "distance_to_go_m": float("nan"), "task": "interpreting", "replans": 0}

    def table() -> Table:
        t = Table(title=f"{pipeline} on {scenario} (seed {seed})", show_header=False, expand=False)
        t.add_row("mission time", f"{state['time_s']:.0f} s")
        t.add_row("distance to go", f"{state['distance_to_go_m']:.0f} m")
        t.add_row("current task", str(state["task"]))
        t.add_row("replans", str(state["replans"]))
        return t

    if as_json:
        res = run_mission(cfg)
    else:
        with Live(table(), console=console, refresh_per_second=2, transient=True) as live:

            def progress(p: dict[str, Any]) -> None:
                state.update(p)
                live.update(table())

            res = run_mission(cfg, progress=progress)
    s = res.summary
    if res.grid is not None:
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
        console.print(f"run folder: {run_dir}")
    if s.get("goal_kind") in ("clarification", "refusal"):
        if not as_json:
            console.print(f"[yellow]the language layer needs the operator:[/] {s['reason']}")
        raise typer.Exit(EXIT_NEEDS_OPERATOR)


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
    )
    if res.frames and sim is not None:
        write_animation(res.frames, run_dir / "animation.gif", raycaster=sim.world.raycaster,
                        water_type=sim.world.water_type)
        if not quiet:
            console.print(f"animation: {len(res.frames)} frames")
