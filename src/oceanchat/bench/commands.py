"""`oceanchat bench ...`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer


def register(app: typer.Typer) -> None:
    bench = typer.Typer(
        help="Benchmarks: the paper's experiment (canyon), simulator speed, planners, depth from RGB.", no_args_is_help=True
    )
    bench.command("sim")(sim)
    bench.command("htn")(htn)
    bench.command("motion")(motion)
    bench.command("depth")(depth)
    from oceanchat.bench.canyon_bench import canyon_command

    bench.command("canyon")(canyon_command)
    from oceanchat.bench.missions_bench import missions_command

    bench.command("missions")(missions_command)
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
    and time per 160x120 RGB frame and per photo. Targets: >= 1000x and >= 200x real time, a photo
    under 200 ms."""
    from oceanchat.bench.sim_bench import bench_dynamics, bench_rgb, bench_simulator
    from oceanchat.harness.photos import PHOTO_HEIGHT_PX, PHOTO_WIDTH_PX

    out = {
        "dynamics": bench_dynamics(preset, sim_seconds=max(seconds, 60.0)),
        "with_sensors": bench_simulator(scenario, sim_seconds=seconds),
        "rgb_160x120": bench_rgb(scenario),
        "photo": bench_rgb(scenario, frames=5, width=PHOTO_WIDTH_PX, height=PHOTO_HEIGHT_PX),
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
    t.add_row(f"photo {PHOTO_WIDTH_PX}x{PHOTO_HEIGHT_PX} (the pan-tilt camera's frame)",
              f"{out['photo']['ms_per_frame']:.0f} ms", "< 200 ms")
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


def motion(
    scenario: Annotated[str, typer.Option(help="Canyon scenario whose worlds are the maps.")] = "canyon-v0",
    seeds: Annotated[str, typer.Option(help="World seeds, e.g. 0-2 or 0,3,5.")] = "0-2",
    synthetic: Annotated[int, typer.Option(help="Extra seeded synthetic corridors.")] = 0,
    ompl: Annotated[bool, typer.Option(help="Compare with OMPL's Dubins car (needs the ompl wheel).")] = True,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """A* per-horizon plan time (targets: median <= 20 ms, p95 <= 100 ms), expansions, path length
    against the optimum on the fully known map, both heuristics, and OMPL side by side."""
    from oceanchat.bench.motion_bench import run_motion_bench

    out = run_motion_bench(scenario=scenario, seeds=parse_seeds(seeds), synthetic=synthetic, ompl=ompl)
    if as_json:
        typer.echo(json.dumps(out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"oceanchat bench motion ({scenario}, seeds {seeds}): per-horizon planning")
    for col in ("unknown space / heuristic", "reached exit", "median ms", "p95 ms (worst map)", "expansions"):
        t.add_column(col, justify="left" if col.startswith("unknown") else "right")
    for k, r in out["summary"].items():
        if k == "targets":
            continue
        t.add_row(
            k,
            f"{r['reached_goal']}/{r['maps']}",
            f"{r['plan_time_ms_median_of_maps']:.1f}",
            f"{r['plan_time_ms_p95_worst_map']:.1f}",
            f"{r['expansions_median_of_maps']:.0f}",
        )
    c = Console()
    c.print(t)
    p = Table(title="path length (m) on each map")
    for col in (
        "map",
        "lower bound",
        "A* full map",
        "OMPL Dubins RRT (first solution)",
        "flown, receding horizon",
    ):
        p.add_column(col, justify="left" if col == "map" else "right")
    for m in out["maps"]:
        full = m.get("astar_full_map") or {}
        om = m.get("ompl_full_map") or {}
        flown = m["receding_horizon"].get("pessimistic/euclidean", {})
        om_txt = (
            f"{om['path_length_m']:.0f} in {1e3 * om['time_s']:.0f} ms"
            if om.get("solved")
            else ("not installed" if not om.get("available", False) else "no solution")
        )
        p.add_row(
            m["name"],
            f"{m['geodesic_lower_bound_m']:.0f}",
            f"{full.get('path_length_m', float('nan')):.0f}",
            om_txt,
            f"{flown.get('travelled_m', float('nan')):.0f}",
        )
    c.print(p)


MAX_SEED = 2**32 - 1  # the range of a world seed (MissionConfig, the web app)
MAX_SEEDS = 10_000  # per sweep: the paper's experiment is 100 seeds; 10,000 missions is days of CPU


def parse_seeds(text: str, max_count: int = MAX_SEEDS) -> list[int]:
    """'0-99' -> [0..99]; '1,4,7' -> [1, 4, 7]; each seed in [0, 2**32 - 1], a seed listed twice kept
    once, at most ``max_count`` seeds. Bad text is a ConfigError (checked before anything is listed)."""
    import re

    from oceanchat.core.errors import ConfigError

    shown = repr(text if len(text) <= 40 else text[:37] + "...")
    parts: list[tuple[int, int]] = []
    for part in text.split(","):
        if not part.strip():
            continue
        m = re.fullmatch(r"\s*(-?\d{1,20})\s*(?:-\s*(-?\d{1,20})\s*)?", part)  # (int() of 5,000 digits raises)
        if m is None:
            raise ConfigError("--seeds", f"{shown} is not a seed list; write e.g. 0-99 or 1,4,7")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        if hi < lo:
            raise ConfigError("--seeds", f"{part.strip()!r} runs backwards; write the smaller seed first, e.g. 0-99")
        parts.append((lo, hi))
    if not parts:
        raise ConfigError("--seeds", "no seeds given; write e.g. 0-99 or 1,4,7")
    for lo, hi in parts:
        for v in (lo, hi):
            if not 0 <= v <= MAX_SEED:
                raise ConfigError("--seeds", f"seed {v} is outside [0, {MAX_SEED}]")
    count = sum(hi - lo + 1 for lo, hi in parts)
    if count > max_count:
        raise ConfigError("--seeds", f"{shown} lists {count} seeds; at most {max_count} per sweep (a sweep "
                                     "resumes in the same --out, so run it in parts, e.g. 0-999 then 1000-1999)")
    return list(dict.fromkeys(s for lo, hi in parts for s in range(lo, hi + 1)))


def depth(
    water: Annotated[str, typer.Option(help="Jerlov water types, comma-separated.")] = "I,II,III,1C,3C,5C",
    frames: Annotated[int, typer.Option(help="Frames per world (2 calibration and 2 test worlds).")] = 12,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
    run: Annotated[list[Path] | None, typer.Option(
        "--run", help="A run folder of `oceanchat pilot` (repeatable): score the agent-view frames of that "
                      "flown mission instead of posed canyon frames.")] = None,
) -> None:
    """Depth-from-RGB error by water type against the ground-truth depth camera: absolute relative
    error, RMSE and delta<1.25 by range band, for ULAP, our backscatter model and a constant baseline."""
    from oceanchat.bench.depth_bench import run_depth_bench

    if run:
        from oceanchat.bench.depth_bench import print_flown_depth_bench, run_flown_depth_bench

        flown = run_flown_depth_bench(run, frames_per_run=2 * frames)
        if as_json:
            typer.echo(json.dumps(flown))
        else:
            print_flown_depth_bench(flown)
        return
    out = run_depth_bench(
        water_types=[w.strip() for w in water.split(",") if w.strip()], frames_per_world=frames
    )
    if as_json:
        typer.echo(json.dumps(out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title="oceanchat bench depth: abs rel error / delta<1.25 by true range (test worlds)")
    first = next(iter(out["water_types"].values()))
    bands = list(first["constant"].keys())
    t.add_column("water")
    t.add_column("estimator")
    for b in bands:
        t.add_column(b.replace("_m", " m"), justify="right")
    for wt, row in out["water_types"].items():
        for name, res in row.items():
            t.add_row(wt, name, *[f"{res[b]['abs_rel']:.2f} / {res[b]['delta_1_25']:.2f}" for b in bands])
    Console().print(t)
