"""CLI commands of the pictures: ``oceanchat scenario snapshot ID`` (registered by
:mod:`oceanchat.world.commands`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer


def snapshot_cmd(
    scenario_id: Annotated[str, typer.Argument(metavar="ID", help="Scenario id, e.g. reef-survey-v0.")],
    out: Annotated[Path, typer.Option("--out", help="Folder for rgb.png and depth.png.")],
    seed: Annotated[int, typer.Option("--seed", help="World seed.")] = 0,
    pose: Annotated[str | None, typer.Option(
        "--pose", metavar="N,E,D,HEADING_DEG",
        help="Camera pose: north, east, depth (m) and heading (deg from north). Default: the start pose.")] = None,
    tilt_deg: Annotated[float, typer.Option("--tilt-deg", help="Downward tilt of the camera (deg).")] = 30.0,
    width: Annotated[int, typer.Option("--width", help="Image width in pixels (height is 3/4 of it).")] = 160,
) -> None:
    """Render the agent-view camera (forward-down, auto-exposed) at a pose: writes rgb.png and depth.png
    and prints JSON with rgb_std, the nearest surface in view and the water's visibility range."""
    from oceanchat.viz.snapshot import parse_pose, snapshot
    from oceanchat.world import build_world, get_scenario

    parsed = parse_pose(pose) if pose is not None else None
    world = build_world(get_scenario(scenario_id), int(seed))
    typer.echo(json.dumps(snapshot(world, out, pose=parsed, width_px=width, tilt_deg=tilt_deg, seed=seed), indent=2))
