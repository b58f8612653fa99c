"""``oceanchat scenario snapshot``: the agent-view camera at one pose of a scenario, with figures.

Writes ``rgb.png`` (the auto-exposed forward-down agent view, :mod:`oceanchat.viz.agent_view`) and
``depth.png`` (the z-depth through the same camera geometry, coloured as in ``animation.gif``: near
is bright, far dark, no return dark blue-grey) and returns the figures that say what the camera could
see: the nearest surface in view against the water's visibility range, ``rgb_std`` of the picture
and of its noise-free twin (``scene_std``), and the exposure the camera metered.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError
from oceanchat.core.state import RigidBodyState
from oceanchat.sensors.optics import visibility_range_m
from oceanchat.viz.agent_view import (
    AGENT_VIEW_TILT_DEG,
    agent_view_spec,
    render_agent_depth,
    render_agent_view,
)

DEPTH_PNG_MAX_M = 50.0
"""Range of the depth picture's colour scale (as in the animation's depth panel)."""


def parse_pose(text: str) -> tuple[float, float, float, float]:
    """``"N,E,D,HEADING_DEG"`` (metres NED, heading clockwise from north in degrees) -> four floats."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 4:
        raise ConfigError("--pose", f"must be N,E,D,HEADING_DEG (four numbers separated by commas), got {text!r}")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ConfigError("--pose", f"must be four numbers N,E,D,HEADING_DEG, got {text!r}") from None
    if not all(math.isfinite(v) for v in vals):
        raise ConfigError("--pose", f"must be finite numbers, got {text!r}")
    if vals[2] < 0.0:
        raise ConfigError("--pose", f"depth D must be >= 0 m (below the surface), got {vals[2]:g}")
    return vals[0], vals[1], vals[2], vals[3]


def snapshot(world: Any, out_dir: str | Path, *, pose: tuple[float, float, float, float] | None = None,
             width_px: int = 160, tilt_deg: float = AGENT_VIEW_TILT_DEG, seed: int = 0) -> dict[str, Any]:
    """Render the agent view of ``world`` at ``pose`` (default: the scenario's start pose), write
    ``rgb.png`` and ``depth.png`` into ``out_dir`` and return the figures as a JSON-able dict.

    Raises ConfigError for a pose inside a solid or outside the map, or a bad width or tilt.
    """
    if not 16 <= int(width_px) <= 1024:
        raise ConfigError("--width", f"must be 16-1024 pixels, got {width_px}")
    if not -90.0 <= float(tilt_deg) <= 90.0:
        raise ConfigError("--tilt-deg", f"must be in [-90, 90] degrees, got {tilt_deg:g}")
    if pose is None:
        pos = np.asarray(world.start_position_ned_m, dtype=float)
        yaw = float(world.start_yaw_rad)
    else:
        pos = np.array(pose[:3], dtype=float)
        yaw = math.radians(pose[3])
    n0, n1, e0, e1 = world.bathymetry.bounds
    if not (n0 <= pos[0] <= n1 and e0 <= pos[1] <= e1):
        raise ConfigError("--pose", f"({pos[0]:g}, {pos[1]:g}) is outside the map (north {n0:g}..{n1:g} m, "
                                    f"east {e0:g}..{e1:g} m)")
    clearance = float(world.hull_clearance_m(pos[None, :])[0])
    if clearance < 0.0:
        raise ConfigError("--pose", f"({pos[0]:g}, {pos[1]:g}, {pos[2]:g}) is inside the seabed or a landmark "
                                    f"({-clearance:.1f} m deep)")
    state = RigidBodyState(0.0, pos, np.array([0.0, 0.0, yaw]))
    spec = agent_view_spec(int(width_px), tilt_deg=float(tilt_deg))
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 0x736E6170]))
    view = render_agent_view(world.raycaster, state, world.water_type, spec, rng)
    depth = render_agent_depth(world.raycaster, state, spec)

    from oceanchat.viz.animation import depth_colour_image

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _write_png(out / "rgb.png", view.rgb)
    _write_png(out / "depth.png", depth_colour_image(depth, DEPTH_PNG_MAX_M))
    vis = visibility_range_m(world.water_type)
    near = view.nearest_surface_m
    valid = view.valid
    within = float(np.mean(valid & (view.range_m <= vis)))
    zs = depth[depth >= 0]
    return {
        "scenario": world.scenario_id,
        "seed": int(world.seed),
        "pose": {"north_m": round(float(pos[0]), 3), "east_m": round(float(pos[1]), 3),
                 "depth_m": round(float(pos[2]), 3), "heading_deg": round(math.degrees(yaw) % 360.0, 3)},
        "clearance_m": round(clearance, 2),
        "water_type": world.water_type,
        "visibility_range_m": round(vis, 2),
        "camera": {"width_px": spec.width_px, "height_px": spec.height_px, "hfov_deg": spec.hfov_deg,
                   "tilt_down_deg": float(tilt_deg), "lamp_intensity": spec.lamp_intensity},
        "nearest_surface_m": None if near is None else round(near, 2),
        "nearest_z_depth_m": round(float(zs.min()), 2) if zs.size else None,
        "hit_fraction": round(float(valid.mean()), 4),
        "within_visibility_fraction": round(within, 4),
        "rgb_std": round(view.rgb_std, 3),
        "scene_std": round(view.scene_std, 3),
        "rgb_mean": [round(float(v), 1) for v in view.rgb.reshape(-1, 3).mean(axis=0)],
        "exposure": round(view.exposure, 3),
        "exposure_factor": round(view.exposure_factor, 2),
        "analogue_gain": round(view.analogue_gain, 2),
        "caption": view.caption(),
        "files": {"rgb": str(out / "rgb.png"), "depth": str(out / "depth.png")},
    }


def _write_png(path: Path, rgb: np.ndarray) -> None:
    import imageio.v3 as iio

    tmp = path.with_name(path.name + ".tmp")
    iio.imwrite(tmp, np.ascontiguousarray(rgb, dtype=np.uint8), extension=".png")
    os.replace(tmp, path)
