"""The agent-view camera of the pictures (``animation.gif``, the web page, ``oceanchat scenario snapshot``).

A picture for the operator, rendered from the *true* pose: never an input to a planner (the planners
see the lasers and the depth camera; no perception module reads the RGB camera during a mission).

Why the old agent view was one flat colour (issue 14), in figures from ``oceanchat scenario snapshot``:
the camera looked straight ahead from the start pose, where the nearest surface in view lies 31-69 m
away (canyon-v0 42 m, canyon-easy-v0 31 m, canyon-hard-v0 51 m, juan-de-fuca-v0 69 m, reef-survey-v0
50 m), beyond the visibility range of the water (:func:`~oceanchat.sensors.optics.visibility_range_m`:
8.6 m in Jerlov II, 8.1 m in 1C, 3.2 m in 3C, 33 m in IB). So the camera correctly saw veiling light;
and its fixed exposure (20, set for daylight near the surface) put even that into the lowest few grey
levels, so that a wall 5 m away differed from the water by a few levels only.

What a real survey AUV carries instead, and what this module renders:

* a **forward-down** camera: pitched :data:`AGENT_VIEW_TILT_DEG` below the body x axis, so that the
  seabed ahead and below and the walls beside the vehicle are in view;
* an **auto-exposing** camera (:func:`~oceanchat.sensors.cameras.render_rgb_metered`): the exposure is
  metered on the scene's radiance and applied *before* the sensor noise and the 8-bit quantisation,
  within the camera's integration and gain limits. Nothing is stretched afterwards: a frame of open
  water shows veiling light and (amplified) noise, and the exposure used is reported with the frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from oceanchat.core.state import RigidBodyState
from oceanchat.sensors.cameras import (
    CameraGeometry,
    MeteredImage,
    render_depth,
    render_rgb_metered,
    rgb_std,
)
from oceanchat.sensors.config import DepthCameraSpec, RGBCameraSpec

AGENT_VIEW_TILT_DEG = 30.0
"""Downward tilt of the agent-view camera below the body x axis (a forward-down survey camera)."""
AGENT_VIEW_HFOV_DEG = 90.0
AGENT_VIEW_MAX_RANGE_M = 100.0


def agent_view_spec(width_px: int = 160, *, tilt_deg: float = AGENT_VIEW_TILT_DEG,
                    hfov_deg: float = AGENT_VIEW_HFOV_DEG) -> RGBCameraSpec:
    """The agent-view RGB camera: ``width_px`` x 3/4 of it, ``hfov_deg``, pitched ``tilt_deg`` down."""
    return RGBCameraSpec.model_validate({
        "width_px": int(width_px), "height_px": max(1, int(width_px) * 3 // 4), "hfov_deg": float(hfov_deg),
        "max_range_m": AGENT_VIEW_MAX_RANGE_M, "orientation_deg": (0.0, -float(tilt_deg), 0.0),
    })


def depth_spec_like(spec: RGBCameraSpec) -> DepthCameraSpec:
    """A noise-free depth camera with the same pinhole geometry and mount as ``spec``."""
    return DepthCameraSpec.model_validate({
        "width_px": spec.width_px, "height_px": spec.height_px, "hfov_deg": spec.hfov_deg,
        "max_range_m": spec.max_range_m, "orientation_deg": spec.orientation_deg,
        "position_body_m": spec.position_body_m, "noise_sigma_m": 0.0,
    })


@dataclass(frozen=True)
class AgentView:
    """One agent-view frame: the image the camera delivered and what it measured.

    ``range_m`` is the true range along each ray (-1: nothing within ``max_range_m``), for figures only.
    """

    rgb: np.ndarray
    range_m: np.ndarray
    valid: np.ndarray
    exposure: float
    exposure_factor: float
    analogue_gain: float
    spec: RGBCameraSpec
    noise_free_rgb: np.ndarray

    @property
    def rgb_std(self) -> float:
        """Per-channel standard deviation of the 0-255 pixels, averaged over the channels."""
        return rgb_std(self.rgb)

    @property
    def scene_std(self) -> float:
        """:attr:`rgb_std` of the noise-free frame at the same exposure: the contrast the scene gives,
        without the sensor noise that a high gain amplifies (0 for open water, whatever the gain)."""
        return rgb_std(self.noise_free_rgb)

    @property
    def nearest_surface_m(self) -> float | None:
        """Range to the nearest surface in view (m), None when nothing is within ``max_range_m``."""
        r = self.range_m[self.valid]
        return float(r.min()) if r.size else None

    def caption(self) -> str:
        """One line for the operator: what the camera did to make the picture."""
        near = self.nearest_surface_m
        seen = f"nearest surface {near:.0f} m" if near is not None else "no surface within range"
        return (f"forward-down {-self.spec.orientation_deg[1]:.0f} deg, auto exposure x{self.exposure_factor:.0f}"
                + (f" (gain x{self.analogue_gain:.1f}, noisier)" if self.analogue_gain > 1.0 else "") + f", {seen}")


def render_agent_view(raycaster: Any, state: RigidBodyState, water_type: str, spec: RGBCameraSpec | None = None,
                      rng: np.random.Generator | None = None, *, sun_elevation_deg: float = 60.0) -> AgentView:
    """Render the agent view from ``state`` (true pose) with an auto-exposing forward-down camera."""
    spec = spec if spec is not None else agent_view_spec()
    m: MeteredImage = render_rgb_metered(raycaster, state, spec, water_type, rng, sun_elevation_deg=sun_elevation_deg)
    return AgentView(np.asarray(m.image.rgb), np.asarray(m.image.range_m), np.asarray(m.image.valid), m.exposure,
                     m.exposure_factor, m.analogue_gain, spec, np.asarray(m.noise_free_rgb))


def render_agent_depth(raycaster: Any, state: RigidBodyState, spec: RGBCameraSpec | None = None) -> np.ndarray:
    """The z-depth image (m, -1 = no hit) seen through the agent-view camera's geometry."""
    spec = spec if spec is not None else agent_view_spec()
    return np.asarray(render_depth(raycaster, state, depth_spec_like(spec)).depth_m)


def agent_view_vfov_deg(spec: RGBCameraSpec) -> float:
    return float(np.degrees(CameraGeometry.from_spec(spec).vfov_rad))
