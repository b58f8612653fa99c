"""`oceanchat bench ...`."""

from __future__ import annotations

import json
from typing import Annotated

import typer


def register(app: typer.Typer) -> None:
    bench = typer.Typer(
        help="Benchmarks: simulator speed (and, later, the paper's experiment).", no_args_is_help=True
    )
    bench.command("sim")(sim)
    bench.command("htn")(htn)
    app.add_typer(bench, name="bench")


def sim(
    scenario: Annotated[
        str, typer.Option(help="Scenario for the sensor and RGB measurements.")
    ] = "canyon-v0",
    preset: Annotated[
        str, typer.Option(help="Vehicle preset for the dynamics-only measurement.")
    ] = "ecomapper",
    seconds: Annotated[float, typer.Option(help="Simulated seconds per measurement.")] = 300.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Simulator speed: dynamics alone at 50 Hz, with 8 lasers at 10 Hz + a 64x48 depth camera at 2 Hz,
    and time per 160x120 RGB frame. Targets: >= 1000x and >= 200x real time."""
    from oceanchat.bench.sim_bench import bench_dynamics, bench_rgb, bench_simulator

    out = {
        "dynamics": bench_dynamics(preset, sim_seconds=max(seconds, 60.0)),
        "with_sensors": bench_simulator(scenario, sim_seconds=seconds),
        "rgb_160x120": bench_rgb(scenario),
    }
    if as_json:
        typer.echo(json.dumps(out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"oceanchat bench sim ({preset}, {scenario})")
    t.add_column("measurement")
    t.add_column("result", justify="right")
    t.add_column("target", justify="right")
    t.add_row("dynamics alone, 50 Hz", f"{out['dynamics']['real_time_factor']:.0f}x real time", ">= 1000x")
    t.add_row("  per physics step", f"{out['dynamics']['us_per_physics_step']:.1f} µs", "")
    t.add_row(
        "8 lasers @10 Hz + 64x48 depth @2 Hz",
        f"{out['with_sensors']['real_time_factor']:.0f}x real time",
        ">= 200x",
    )
    t.add_row("  world build (mesh, BVH)", f"{out['with_sensors']['world_build_s']:.2f} s", "")
    t.add_row("RGB frame 160x120", f"{out['rgb_160x120']['ms_per_frame']:.1f} ms", "")
    Console().print(t)


def htn(
    repeats: Annotated[int, typer.Option(help="Plans per mission.")] = 50,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """HTN planning time for the canyon transit, survey and inspect missions (target well under 10 ms)."""
    from oceanchat.bench.htn_bench import run_htn_bench

    out = run_htn_bench(repeats)
    if as_json:
        typer.echo(json.dumps(out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title="oceanchat bench htn")
    for col in ("mission", "status", "actions", "expansions", "median (ms)", "p95 (ms)"):
        t.add_column(col, justify="right" if col != "mission" else "left")
    for name, r in out.items():
        t.add_row(
            name,
            r["status"],
            str(r["actions"]),
            str(r["expansions"]),
            f"{r['median_ms']:.2f}",
            f"{r['p95_ms']:.2f}",
        )
    Console().print(t)
