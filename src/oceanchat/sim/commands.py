"""`oceanchat simulate` and `oceanchat plot`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer


def register(app: typer.Typer) -> None:
    app.command("simulate")(simulate)
    app.command("plot")(plot)


def simulate(
    scenario: Annotated[
        str,
        typer.Argument(
            help="Scenario id, e.g. canyon-v0 (see `oceanchat scenarios`), or a scenario TOML file."
        ),
    ] = "canyon-v0",
    seed: Annotated[int, typer.Option(help="Seed for the world, sensor noise and currents.")] = 0,
    max_time: Annotated[float, typer.Option("--max-time", help="Simulated-time limit in seconds.")] = 3600.0,
    speed: Annotated[
        float | None, typer.Option(help="Speed setpoint in m/s (default: the vehicle's cruise).")
    ] = None,
    out: Annotated[Path, typer.Option(help="Folder under which the run folder is created.")] = Path("runs"),
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON only.")] = False,
) -> None:
    """Fly the scenario's ground-truth route with the autopilots: a demonstration of the simulator.

    Writes a run folder (trajectory.jsonl and events.jsonl as it goes, summary.json and map.png at the
    end). This reads ground truth on purpose; the planning pipelines never do.
    """
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from oceanchat.sim.demo import fly_route
    from oceanchat.sim.recording import new_run_dir
    from oceanchat.sim.simulator import Simulator
    from oceanchat.viz.maps import save_world_plot

    console = Console(stderr=True)
    sim = Simulator(scenario, seed=seed, max_time_s=max_time)
    run_dir = new_run_dir(out, f"simulate-{sim.spec.id}-s{seed}")
    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed:.0f}/{task.total:.0f} m"),
        TimeElapsedColumn(),
        console=console,
        disable=as_json,
        transient=True,
    ) as bar:
        task = bar.add_task(f"{sim.spec.id} seed {seed}", total=1.0)

        def progress(done_m: float, total_m: float) -> None:
            bar.update(task, completed=done_m, total=total_m)

        res = fly_route(sim, speed_m_s=speed, max_time_s=max_time, run_dir=run_dir, progress=progress)
    save_world_plot(
        sim.world, run_dir / "map.png", trajectories=[("flown", res.trajectory_ned_m)], show_route=True
    )
    summary = res.summary() | {"run_dir": str(run_dir)}
    if as_json:
        typer.echo(json.dumps(summary))
        return
    colour = "green" if res.success else "red"
    console.print(
        f"[{colour}]{res.outcome}[/] after {res.sim_time_s:.0f} s simulated "
        f"({summary['real_time_factor']}x real time), {res.path_length_m:.0f} m flown, "
        f"{res.collisions} collisions, minimum clearance {res.min_clearance_m:.1f} m"
    )
    console.print(f"run folder: {run_dir}")


def plot(
    scenario: Annotated[str, typer.Argument(help="Scenario id or scenario TOML file.")] = "canyon-v0",
    seed: Annotated[int, typer.Option(help="World seed.")] = 0,
    out: Annotated[Path, typer.Option(help="PNG file to write.")] = Path("scenario.png"),
    route: Annotated[bool, typer.Option(help="Draw the ground-truth canyon axis.")] = True,
) -> None:
    """Draw a scenario from above (bathymetry, walls at the operating depth, landmarks, entry/exit)."""
    from oceanchat.viz.maps import save_world_plot
    from oceanchat.world import build_world, resolve_scenario

    world = build_world(resolve_scenario(scenario), seed)
    path = save_world_plot(world, out, show_route=route)
    typer.echo(str(path))
