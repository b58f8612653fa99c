"""What the page is sent, built from the simulator and the mission (see :mod:`oceanchat.web.protocol`).

The page shows ground truth (the true bathymetry, the true position) next to what the vehicle knows:
these payloads are for the display only, never an input to a planner.
"""

from __future__ import annotations

import base64
import io
import math
from typing import Any

import numpy as np

MAX_TERRAIN_VERTICES = 40_000
MAX_BELIEF_CELLS = 150_000


def _round(a: np.ndarray, digits: int = 1) -> list[Any]:
    out: list[Any] = np.round(np.asarray(a, dtype=float), digits).tolist()
    return out


def world_message(sim: Any, scene: Any) -> dict[str, Any]:
    """The ``world`` message: the true heightfield (decimated), landmarks, entry/exit, current arrows."""
    world = sim.world
    bathy = world.bathymetry
    nx, ny = bathy.shape
    step = max(1, math.ceil(math.sqrt(nx * ny / MAX_TERRAIN_VERTICES)))
    depth = bathy.seabed_depth_m[::step, ::step]
    dn, de = bathy.spacing_m
    n0, _, e0, _ = bathy.bounds
    landmarks = [
        {"id": lm.id, "kind": str(lm.kind), "label": lm.description or lm.id.replace("_", " "),
         "position_ned_m": _round(lm.position_ned_m), "radius_m": round(float(np.max(lm.size_m)) / 2.0, 1)}
        for lm in world.landmarks
    ]
    region = scene.canyons()[0] if scene.canyons() else None
    # current arrows on a coarse grid at the operating depth (t = 0)
    ns = np.linspace(bathy.bounds[0], bathy.bounds[1], 9)[1:-1]
    es = np.linspace(bathy.bounds[2], bathy.bounds[3], 9)[1:-1]
    nn, ee = np.meshgrid(ns, es, indexing="ij")
    pts = np.column_stack([nn.ravel(), ee.ravel(), np.full(nn.size, float(world.operating_depth_m))])
    state = world.current.initial_state(np.random.default_rng(int(sim.seed)))  # turbulence: a sample
    vel = world.current.velocity_ned_m_s(pts, 0.0, state)
    currents = [{"position_ne_m": _round(p[:2]), "velocity_ne_m_s": _round(v[:2], 3)}
                for p, v in zip(pts, vel, strict=True) if float(np.hypot(v[0], v[1])) > 1e-3]
    return {
        "type": "world",
        "scenario": sim.spec.id,
        "seed": int(sim.seed),
        "origin_ne_m": [float(n0), float(e0)],
        "resolution_m": [float(dn * step), float(de * step)],
        "shape": [int(depth.shape[0]), int(depth.shape[1])],
        "depth_m": _round(depth.ravel()),
        "landmarks": landmarks,
        "entry_ne_m": _round(region.entry_ned_m[:2]) if region is not None and region.entry_ned_m is not None else None,
        "exit_ne_m": _round(region.exit_ned_m[:2]) if region is not None and region.exit_ned_m is not None else None,
        "start_ned_m": _round(world.start_position_ned_m),
        "operating_depth_m": float(world.operating_depth_m),
        "currents": currents,
    }


def belief_message(grid: Any) -> dict[str, Any]:
    """The ``belief`` message: the occupancy states, pooled (occupied wins over free over unknown)
    so that at most :data:`MAX_BELIEF_CELLS` cells are sent."""
    st = grid.states()
    nx, ny = st.shape
    k = max(1, math.ceil(math.sqrt(nx * ny / MAX_BELIEF_CELLS)))
    if k > 1:
        px, py = (-nx) % k, (-ny) % k
        st = np.pad(st, ((0, px), (0, py)), constant_values=-1)
        blocks = st.reshape(st.shape[0] // k, k, st.shape[1] // k, k)
        pooled = blocks.max(axis=(1, 3))  # 1 > 0 > -1
        st = pooled.astype(np.int8)
    n0, e0 = grid.spec.origin_ne_m
    return {
        "type": "belief",
        "origin_ne_m": [float(n0), float(e0)],
        "resolution_m": float(grid.spec.resolution_m) * k,
        "shape": [int(st.shape[0]), int(st.shape[1])],
        "states_b64": base64.b64encode(np.ascontiguousarray(st, dtype=np.int8).tobytes()).decode("ascii"),
        "known_fraction": round(float(grid.known_fraction()), 4),
    }


def png_b64(rgb: np.ndarray) -> str:
    import imageio.v3 as iio

    buf = io.BytesIO()
    iio.imwrite(buf, np.ascontiguousarray(rgb, dtype=np.uint8), extension=".png")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def camera_message(sim: Any, observation: Any, width_px: int = 160) -> dict[str, Any]:
    """The ``camera`` message: the agent-view RGB picture (the forward-down, auto-exposed camera of
    :mod:`oceanchat.viz.agent_view`, rendered from the true pose, for the display) and the depth
    camera's image, as PNG. The picture is what that camera delivered: its exposure was metered on the
    scene's radiance before the noise and quantisation, and nothing is stretched afterwards; the
    ``rgb_caption`` says how it was taken (exposure, gain, nearest surface in view)."""
    from oceanchat.viz.agent_view import agent_view_spec, render_agent_view
    from oceanchat.viz.animation import depth_colour_image

    rng = np.random.default_rng(np.random.SeedSequence([int(sim.seed), 0x63616D, round(float(sim.time_s) * 10)]))
    view = render_agent_view(sim.world.raycaster, sim.vehicle.rigid_body(), sim.world.water_type,
                             agent_view_spec(int(width_px)), rng)
    near = view.nearest_surface_m
    msg: dict[str, Any] = {
        "type": "camera", "time_s": float(sim.time_s), "rgb_png_b64": png_b64(view.rgb),
        "rgb_caption": view.caption(), "exposure_factor": round(view.exposure_factor, 2),
        "analogue_gain": round(view.analogue_gain, 2), "rgb_std": round(view.rgb_std, 2),
        "scene_std": round(view.scene_std, 2),
        "nearest_surface_m": None if near is None else round(near, 1),
    }
    if observation is not None and "depth_camera" in observation:
        depth = np.asarray(observation["depth_camera"].values, dtype=float)
        msg["depth_png_b64"] = png_b64(depth_colour_image(depth))
    return msg
