"""CLI commands of the world layer: ``oceanchat scenarios``, ``oceanchat scenario show ID`` and (from
:mod:`oceanchat.viz.commands`) ``oceanchat scenario snapshot ID``."""

from __future__ import annotations

import json
from typing import Annotated

import typer

from oceanchat.world.scenario import get_scenario, list_scenarios


def register(app: typer.Typer) -> None:
    """Attach ``scenarios`` and ``scenario show`` to the ``oceanchat`` app."""

    @app.command("scenarios")
    def scenarios_cmd(
        as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
    ) -> None:
        """List the registered scenarios (id, world kind, description)."""
        specs = list_scenarios()
        if as_json:
            rows = [{"id": s.id, "kind": s.world.kind, "description": s.description} for s in specs]
            typer.echo(json.dumps(rows, indent=2))
            return
        from rich.console import Console
        from rich.table import Table

        table = Table(title="OceanChat scenarios")
        table.add_column("id", style="bold")
        table.add_column("kind")
        table.add_column("description")
        for s in specs:
            table.add_row(s.id, s.world.kind, s.description)
        Console(width=140).print(table)

    scenario_app = typer.Typer(help="Inspect one scenario.", no_args_is_help=True)

    @scenario_app.command("show")
    def show_cmd(
        scenario_id: Annotated[str, typer.Argument(metavar="ID", help="Scenario id, e.g. canyon-v0.")],
        as_json: Annotated[bool, typer.Option("--json", help="Print the full spec as JSON.")] = False,
    ) -> None:
        """Show a scenario's specification (world, landmarks, currents, water, vehicle, rates, mission)."""
        spec = get_scenario(scenario_id)
        data = spec.model_dump(mode="json")
        if as_json:
            typer.echo(json.dumps(data, indent=2))
            return
        typer.echo(f"{spec.id}: {spec.description}")
        typer.echo(f"  mission:  {spec.mission or '-'}")
        world = {k: v for k, v in data["world"].items() if v is not None}
        typer.echo(f"  world:    {', '.join(f'{k}={v}' for k, v in world.items())}")
        typer.echo(f"  water:    Jerlov {spec.water.jerlov_type}")
        typer.echo(
            f"  vehicle:  {spec.vehicle.preset}, start {spec.vehicle.start}, heading {spec.vehicle.heading}"
        )
        typer.echo(f"  sim:      physics {spec.sim.physics_hz} Hz, control {spec.sim.control_hz} Hz")
        for lm in spec.landmarks:
            typer.echo(f"  landmark: {lm.id} ({lm.kind})")
        for c in spec.current:
            params = {k: v for k, v in c.model_dump(mode="json").items() if k != "kind" and v is not None}
            typer.echo(f"  current:  {c.kind} {params}")

    from oceanchat.viz.commands import snapshot_cmd

    scenario_app.command("snapshot")(snapshot_cmd)
    app.add_typer(scenario_app, name="scenario")
