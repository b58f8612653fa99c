"""The photo payload: renders the RGB camera on demand from the simulator's *true* state, pointed by the
executive's :class:`~oceanchat.core.requests.PhotoRequest`, and records each shot in the run folder.

Truth-side code (it reads the simulator): the executive only builds requests from its belief; the
harness calls :func:`take_photo` with them and files the result.

Camera
------
The simulator's RGB camera spec (its mount, field of view, lamp, gamma and noise: the running suite's
RGB camera, else the scenario's, which is disabled in the default periodic suite; photos are taken on
demand, :func:`simulator_camera_spec`) at the photo resolution
(:data:`PHOTO_WIDTH_PX` x :data:`PHOTO_HEIGHT_PX`, a modest machine-vision resolution: with the metering
frame a photo costs about 0.1 s of CPU on these machines, ``tests/harness/test_photos.py`` holds it under
0.2 s), on a pan-tilt unit: the camera frame is
``R_body_to_ned @ R(mount_roll, mount_pitch + tilt, mount_yaw + pan)`` (ZYX Euler angles). With the
mount's roll at 0 (every scenario so far) this is exactly a pan about the body z axis followed by a
tilt about the panned camera's y axis; with a rolled mount the pan is about the mount's z instead.

Exposure
--------
The periodic agent-view camera has a fixed exposure (``RGBCameraSpec.exposure``, 20): it is set for
daylight near the surface, so at 30 m depth in coastal water the whole scene lies in the lowest few
grey levels (issue 14). A photo camera meters, as a real one does, *before* it takes the picture: a
noise-free metering frame at :data:`METER_WIDTH_PX` gives the scene's linear radiance, and the
exposure is set so that the centre-weighted mean luminance maps to 18 % grey without clipping more
than the brightest 0.5 % of the central pixels (:func:`metered_exposure`). The photo is then rendered with that
exposure, so the gain acts on the linear radiance before the sensor noise and the 8-bit quantisation:
nothing is stretched after the fact. The exposure reaches at most :data:`MAX_INTEGRATION_GAIN` x the
base by a longer integration (noise unchanged in display units) and another :data:`MAX_SENSOR_GAIN` x
by analogue gain, which amplifies the noise by the same factor. The exposure used is recorded:
``linear radiance = (pixel / 255) ** gamma / exposure``.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray
from oceanchat.core.requests import PhotoRequest

# the exposure meter lives with the camera (the agent view and snapshots meter too); re-exported here
from oceanchat.sensors.cameras import (
    MAX_INTEGRATION_GAIN,
    MAX_SENSOR_GAIN,
    METER_HIGHLIGHT,
    METER_MEAN_GREY,
    METER_SIGMA_FRACTION,
    MIN_EXPOSURE_FACTOR,
    REC709_LUMA,
    exposed_spec,
    metered_exposure,
    metering_weights,
    render_rgb,
    rgb_std,
)
from oceanchat.sensors.config import RGBCameraSpec, default_sensor_config, parse_suite_config
from oceanchat.sim.recording import JsonlWriter
from oceanchat.sim.simulator import Simulator

__all__ = [
    "MAX_INTEGRATION_GAIN", "MAX_SENSOR_GAIN", "METER_HIGHLIGHT", "METER_MEAN_GREY", "METER_SIGMA_FRACTION",
    "METER_WIDTH_PX", "MIN_EXPOSURE_FACTOR", "PHOTOS_DIR", "PHOTOS_JSONL", "PHOTO_HEIGHT_PX", "PHOTO_WIDTH_PX",
    "REC709_LUMA", "PhotoRecord", "exposed_spec", "metered_exposure", "metering_weights", "photo_camera_spec",
    "photo_file_name", "pointed_spec", "rgb_std", "simulator_camera_spec", "take_photo",
]

PHOTO_WIDTH_PX = 320
PHOTO_HEIGHT_PX = 240
METER_WIDTH_PX = 80
"""Width of the metering frame (height in the photo's aspect)."""
PHOTOS_DIR = "photos"
PHOTOS_JSONL = "photos.jsonl"


@dataclass(frozen=True)
class PhotoRecord:
    """One photo: where the file is, what it was for, and the true and believed pose at the shot.

    Angles in radians; positions NED metres. ``pan_rad`` / ``tilt_rad`` are the request's pan-tilt
    angles on top of the mount ``mount_rpy_rad`` (see the module docstring for the convention).
    ``rgb_std`` is the standard deviation of the 0-255 pixel values over the image, per channel,
    averaged over the three channels: 0 for a frame of one colour, whatever the colour.
    ``exposure`` is the metered gain from linear radiance to display units (see the module).
    """

    file: str
    """Path relative to the run folder, e.g. ``photos/003-wreck.png`` (``""`` when not written)."""
    time_s: float
    task_index: int
    target_id: str | None
    label: str
    pan_rad: float
    tilt_rad: float
    true_position_ned_m: tuple[float, float, float]
    true_rpy_rad: tuple[float, float, float]
    nav_position_ned_m: tuple[float, float, float]
    nav_yaw_rad: float
    rgb_std: float
    hfov_rad: float
    vfov_rad: float
    water_type: str
    width_px: int = PHOTO_WIDTH_PX
    height_px: int = PHOTO_HEIGHT_PX
    exposure: float = 20.0
    mount_rpy_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    mount_position_body_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def to_json(self) -> dict[str, Any]:
        """A plain JSON-able dict (tuples become lists)."""
        d = asdict(self)
        return {k: list(v) if isinstance(v, tuple) else v for k, v in d.items()}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> PhotoRecord:
        """The inverse of :meth:`to_json` (a line of ``photos.jsonl``)."""
        kw = dict(d)
        for k in ("true_position_ned_m", "true_rpy_rad", "nav_position_ned_m", "mount_rpy_rad",
                  "mount_position_body_m"):
            if k in kw:
                kw[k] = tuple(float(x) for x in kw[k])
        return cls(**kw)


def _vec3(v: Any) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))


def photo_camera_spec(sensor_config: dict[str, Any] | None, *, width_px: int = PHOTO_WIDTH_PX,
                      height_px: int = PHOTO_HEIGHT_PX) -> RGBCameraSpec:
    """The scenario's RGB camera (the first ``RGBCamera`` of ``sensor_config``, enabled or not; the
    default suite's ``rgb`` if the config has none) at the photo resolution.

    Parameters
    ----------
    sensor_config : dict or None
        A scenario's ``sensors`` table (None: the default suite).
    width_px, height_px : int
        The photo resolution.
    """
    cfg: dict[str, Any] = dict(sensor_config) if sensor_config is not None else default_sensor_config()
    if set(cfg) == {"sensors"} and isinstance(cfg["sensors"], dict):
        cfg = dict(cfg["sensors"])
    rgb_names = [n for n, raw in cfg.items()
                 if isinstance(raw, dict) and (raw.get("type") == "RGBCamera" or ("type" not in raw and n == "rgb"))]
    spec = RGBCameraSpec.model_validate({})
    if rgb_names:
        name = rgb_names[0]
        parsed = parse_suite_config({name: {**cfg[name], "enabled": True}})
        spec = parsed[name]
    return spec.model_copy(update={"width_px": int(width_px), "height_px": int(height_px)})


def simulator_camera_spec(sim: Simulator, *, width_px: int = PHOTO_WIDTH_PX,
                          height_px: int = PHOTO_HEIGHT_PX) -> RGBCameraSpec:
    """The camera a photo from ``sim`` is taken with: the suite's RGB camera if one is running (the
    simulator may have been given its own sensor config), else the scenario's
    (:func:`photo_camera_spec`), at the photo resolution."""
    for sensor in sim.sensors.sensors.values():
        if isinstance(sensor.spec, RGBCameraSpec):
            return sensor.spec.model_copy(update={"width_px": int(width_px), "height_px": int(height_px)})
    return photo_camera_spec(sim.spec.sensors, width_px=width_px, height_px=height_px)


def pointed_spec(spec: RGBCameraSpec, pan_rad: float, tilt_rad: float) -> RGBCameraSpec:
    """``spec`` with its mount turned by the pan-tilt unit: yaw + pan, pitch + tilt (degrees in the spec)."""
    r0, p0, y0 = spec.orientation_deg
    return spec.model_copy(update={"orientation_deg": (float(r0), float(p0) + math.degrees(tilt_rad),
                                                       float(y0) + math.degrees(pan_rad))})


_SLUG = re.compile(r"[^A-Za-z0-9_-]+")


def photo_file_name(index: int, label: str) -> str:
    """``photos/<index:03d>-<label>.png`` with the label reduced to letters, digits, ``_`` and ``-``."""
    slug = _SLUG.sub("-", label).strip("-")[:40] or "photo"
    return f"{PHOTOS_DIR}/{index:03d}-{slug}.png"


def _write_png(path: Path, rgb: np.ndarray) -> None:
    import imageio.v3 as iio

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    iio.imwrite(tmp, rgb, extension=".png")
    os.replace(tmp, path)  # a reader never sees half a PNG


def take_photo(sim: Simulator, request: PhotoRequest, nav_position_ned_m: FloatArray | Any, nav_yaw_rad: float,
               run_dir: Path | None, index: int, *, width_px: int = PHOTO_WIDTH_PX,
               height_px: int = PHOTO_HEIGHT_PX,
               rng: np.random.Generator | None = None) -> tuple[PhotoRecord, np.ndarray]:
    """Take one photo now from the simulator's true vehicle state, pointed by ``request``.

    Parameters
    ----------
    sim : Simulator
        The simulator (true state, world ray caster, water type, scenario sensor config).
    request : PhotoRequest
        What the executive asked for (pan/tilt, target, task, label).
    nav_position_ned_m, nav_yaw_rad
        The executive's navigation estimate at the shot (recorded next to the truth).
    run_dir : Path or None
        The run folder: the PNG goes to ``run_dir/photos/`` and the record is appended to
        ``run_dir/photos.jsonl`` (one flushed line). None: nothing is written (``file`` is ``""``).
    index : int
        Sequence number of the photo in the run (names the file).
    width_px, height_px : int
        Photo resolution.
    rng : numpy.random.Generator or None
        Sensor noise; None derives one from the simulator's seed and ``index`` (reproducible).

    Returns
    -------
    (PhotoRecord, numpy.ndarray)
        The record and the (H, W, 3) uint8 image.
    """
    state = sim.vehicle.rigid_body()
    water_type = sim.world.water_type
    raycaster = sim.world.raycaster
    base = simulator_camera_spec(sim, width_px=width_px, height_px=height_px)
    aimed = pointed_spec(base, float(request.pan_rad), float(request.tilt_rad))
    meter_h = max(1, round(METER_WIDTH_PX * height_px / width_px))
    meter = render_rgb(raycaster, state, aimed.model_copy(update={"width_px": METER_WIDTH_PX, "height_px": meter_h}),
                       water_type, None)
    exposure = metered_exposure(meter.linear, base.exposure)
    if rng is None:
        rng = np.random.default_rng(np.random.SeedSequence([int(sim.seed), 0x70686F74, int(index)]))
    img = render_rgb(raycaster, state, exposed_spec(aimed, exposure), water_type, rng)
    rgb = np.asarray(img.rgb)
    hfov = math.radians(base.hfov_deg)
    vfov = 2.0 * math.atan(math.tan(hfov / 2.0) * height_px / width_px)
    file = photo_file_name(index, request.label) if run_dir is not None else ""
    record = PhotoRecord(
        file=file,
        time_s=float(sim.time_s),
        task_index=int(request.task_index),
        target_id=request.target_id,
        label=request.label,
        pan_rad=float(request.pan_rad),
        tilt_rad=float(request.tilt_rad),
        true_position_ned_m=_vec3(state.position_ned_m),
        true_rpy_rad=_vec3(state.euler_rad),
        nav_position_ned_m=_vec3(nav_position_ned_m),
        nav_yaw_rad=float(nav_yaw_rad),
        rgb_std=rgb_std(rgb),
        hfov_rad=hfov,
        vfov_rad=vfov,
        water_type=water_type,
        width_px=int(width_px),
        height_px=int(height_px),
        exposure=exposure,
        mount_rpy_rad=_vec3(np.radians(base.orientation_deg)),
        mount_position_body_m=_vec3(base.position_body_m),
    )
    if run_dir is not None:
        run_dir = Path(run_dir)
        _write_png(run_dir / file, rgb)
        with JsonlWriter(run_dir / PHOTOS_JSONL) as w:
            w.write(record.to_json())
    return record, rgb
