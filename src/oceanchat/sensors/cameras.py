"""Ray-cast cameras: metric depth and a physically parameterised underwater RGB camera.

Camera frame = sensor frame: the optical axis is the sensor's x (mounted with the default orientation it
looks forward along the body x), image columns go to starboard (+y), image rows go down (+z). A pinhole
with square pixels: focal length f = (W / 2) / tan(hfov / 2) pixels, the ray of pixel (row i, column j)
is (1, (j + 0.5 - W/2) / f, (i + 0.5 - H/2) / f), normalised.

Depth images hold **z-depth**: the distance along the optical axis (range * cos(angle to the axis)), so
a fronto-parallel wall reads the same in every pixel. Pixels with nothing within ``max_range_m`` read -1
and are 0 in the ``valid`` mask.

The RGB image follows the Akkaynak–Treibitz model (see :mod:`oceanchat.sensors.optics`) with, for each
pixel at range z (m) hitting a Lambertian surface of albedo rho_c and normal n::

    J_c  = rho_c / pi * ( E0 * exp(-Kd_c * depth_hit) * shade_sun(n)
                          + I_lamp * cos(theta_lamp) / z^2 * exp(-beta^D_c * z) )
    I_c  = J_c * exp(-beta^D_c * z) + B^inf_c * (1 - exp(-beta^B_c * z))
    B^inf_c = (B^inf_c / E_c) * E0 * exp(-Kd_c * depth_camera)

with E0 = sin(sun elevation) the surface downwelling irradiance relative to an overhead sun (white
balanced to 1 per band), shade_sun(n) = (1 - f_d) max(0, n.l_w) / cos(theta_w) + f_d (1 - n_z) / 2 for
the refracted sun direction l_w (Snell, n_water = 1.34, zenith theta_w) and a diffuse share f_d, and
the lamp a point source at the camera (inverse square, attenuated on the way out and back). Where
nothing is hit, z = inf and the pixel shows the veiling light B^inf. ``linear`` is I_c (radiance per
unit surface irradiance, 1/sr); the uint8 image is 255 * clip(exposure * I_c + noise, 0, 1)^(1/gamma).
Not photoreal (no forward-scatter blur, no lamp backscatter, no shadows), but every term is physical,
so brightness and colour carry distance information.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from oceanchat.core.errors import ConfigError
from oceanchat.core.frames import FloatArray
from oceanchat.core.state import RigidBodyState
from oceanchat.sensors.base import (
    Mount,
    RayRequest,
    Reading,
    Sensor,
    SensorContext,
    SensorState,
    base_space,
    box,
    frozen,
)
from oceanchat.sensors.config import DepthCameraSpec, RGBCameraSpec, parse_sensor_spec
from oceanchat.sensors.optics import water_optics
from oceanchat.world.raycast import RayCaster, RayHits

N_WATER = 1.34
"""Refractive index of sea water (visible light), for the refracted sun direction."""
MIN_LAMP_RANGE_M = 0.1


@dataclass(frozen=True)
class CameraGeometry:
    """Pixel rays of a pinhole camera in the **body** frame, precomputed once."""

    width_px: int
    height_px: int
    hfov_rad: float
    directions_body: FloatArray  # (H*W, 3), unit
    axis_cos: FloatArray  # (H*W,), cos of the angle between each ray and the optical axis
    mount: Mount

    @property
    def vfov_rad(self) -> float:
        f = (self.width_px / 2) / np.tan(self.hfov_rad / 2)
        return float(2 * np.arctan((self.height_px / 2) / f))

    @classmethod
    def from_spec(cls, spec: DepthCameraSpec | RGBCameraSpec) -> CameraGeometry:
        w, h = int(spec.width_px), int(spec.height_px)
        hfov = float(np.radians(spec.hfov_deg))
        f = (w / 2) / np.tan(hfov / 2)
        jj, ii = np.meshgrid(np.arange(w), np.arange(h))
        rays = np.stack([np.full(h * w, 1.0), (jj.ravel() + 0.5 - w / 2) / f, (ii.ravel() + 0.5 - h / 2) / f], axis=1)
        norm = np.linalg.norm(rays, axis=1)
        rays /= norm[:, None]
        mount = Mount.from_spec(spec.position_body_m, spec.orientation_deg)
        dirs = np.ascontiguousarray(rays @ mount.sensor_to_body.T)
        return cls(w, h, hfov, dirs, 1.0 / norm, mount)

    def world_rays(self, state: RigidBodyState,
                   r_body_to_ned: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
        """Camera centre (3,) and unit pixel rays (H*W, 3) in NED. ``r_body_to_ned`` is
        ``state.rotation()`` if the caller has it already (a sensor context's ``rotation``)."""
        r = state.rotation() if r_body_to_ned is None else r_body_to_ned
        return self.mount.origin_ned_m(state, r), self.directions_body @ r.T


_GEOMETRY_CACHE: dict[tuple[Any, ...], CameraGeometry] = {}
_GEOMETRY_CACHE_SIZE = 8
_GEOMETRY_LOCK = threading.Lock()


def _cached_geometry(spec: DepthCameraSpec | RGBCameraSpec) -> CameraGeometry:
    """``CameraGeometry.from_spec(spec)`` for :func:`render_depth` / :func:`render_rgb`, remembered for
    the last few cameras (a renderer of frames asks for the same camera at every frame).

    The key is what the geometry depends on, the floats by their exact bits (``float.hex``: -0.0 and 0.0
    are different keys, as they may give different signs of zero); the arrays are made read-only."""
    key = (int(spec.width_px), int(spec.height_px), float(spec.hfov_deg).hex(),
           tuple(float(x).hex() for x in spec.position_body_m), tuple(float(x).hex() for x in spec.orientation_deg))
    with _GEOMETRY_LOCK:
        geom = _GEOMETRY_CACHE.get(key)
        if geom is None:
            geom = CameraGeometry.from_spec(spec)
            frozen(geom.directions_body)
            frozen(geom.axis_cos)
            if len(_GEOMETRY_CACHE) >= _GEOMETRY_CACHE_SIZE:
                del _GEOMETRY_CACHE[next(iter(_GEOMETRY_CACHE))]
            _GEOMETRY_CACHE[key] = geom
    return geom


def _as_spec(camera_cfg: Any, kind: type[DepthCameraSpec] | type[RGBCameraSpec], type_name: str) -> Any:
    if isinstance(camera_cfg, kind):
        return camera_cfg
    if isinstance(camera_cfg, Mapping):
        spec = parse_sensor_spec("camera", {"type": type_name, **camera_cfg})
        if not isinstance(spec, kind):
            raise ConfigError("sensors.camera.type", f"expected {type_name}")
        return spec
    raise ConfigError("camera_cfg", f"must be a {kind.__name__} or a mapping, got {type(camera_cfg).__name__}")


# --------------------------------------------------------------------------------------------- depth


@dataclass(frozen=True)
class DepthImage:
    """``depth_m`` (H, W) float32 z-depth (m), -1 where nothing was hit; ``valid`` (H, W) bool."""

    depth_m: np.ndarray
    valid: np.ndarray


def _depth(geom: CameraGeometry, spec: DepthCameraSpec, raycaster: RayCaster, state: RigidBodyState,
           rng: np.random.Generator | None) -> DepthImage:
    origin, dirs = geom.world_rays(state)
    return _depth_from_hits(geom, spec, raycaster.cast(origin, dirs, spec.max_range_m), rng)


def _depth_from_hits(geom: CameraGeometry, spec: DepthCameraSpec, hits: RayHits,
                     rng: np.random.Generator | None) -> DepthImage:
    z = hits.distance_m * geom.axis_cos
    if rng is not None and spec.noise_sigma_m > 0:
        z = z + rng.standard_normal(z.shape) * spec.noise_sigma_m
    valid = hits.hit
    depth = np.where(valid, np.maximum(z, 0.0), -1.0).astype(np.float32).reshape(geom.height_px, geom.width_px)
    return DepthImage(depth, valid.reshape(geom.height_px, geom.width_px))


def render_depth(raycaster: RayCaster, state: RigidBodyState, camera_cfg: DepthCameraSpec | Mapping[str, Any],
                 rng: np.random.Generator | None = None) -> DepthImage:
    """Render a z-depth image from ``state`` with a DepthCamera config (spec or dict of its fields).
    ``rng`` is used for the noise (none if ``None`` or ``noise_sigma_m`` is 0)."""
    spec = _as_spec(camera_cfg, DepthCameraSpec, "DepthCamera")
    return _depth(_cached_geometry(spec), spec, raycaster, state, rng)


@dataclass(frozen=True)
class DepthCameraReading(Reading):
    """``values`` (H, W) float32 z-depth in metres (-1 = no hit); ``valid`` (H, W) int8."""

    valid: np.ndarray


class DepthCamera(Sensor):
    kind = "DepthCamera"

    def __init__(self, name: str, spec: DepthCameraSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.s: DepthCameraSpec = spec
        self.geometry = CameraGeometry.from_spec(spec)

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        origin, dirs = self.geometry.world_rays(ctx.state, ctx.rotation)
        return RayRequest(origin, dirs, self.s.max_range_m, surface=False)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> DepthCameraReading:
        img = _depth_from_hits(self.geometry, self.s, hits, st.rng)
        return DepthCameraReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(img.depth_m),
                                       valid=frozen(img.valid.astype(np.int8)))

    def empty(self) -> DepthCameraReading:
        shape = (self.geometry.height_px, self.geometry.width_px)
        return DepthCameraReading(False, -1.0, frozen(np.full(shape, -1.0, np.float32)),
                                  frozen(np.zeros(shape, np.int8)))

    def space(self) -> spaces.Dict:
        shape = (self.geometry.height_px, self.geometry.width_px)
        d: dict[str, Any] = base_space()
        d["values"] = box(shape, -1.0, float(self.s.max_range_m) + 10.0 * self.s.noise_sigma_m + 1.0, np.float32)
        d["valid"] = spaces.MultiBinary(shape)
        return spaces.Dict(d)


# ----------------------------------------------------------------------------------------------- RGB


@dataclass(frozen=True)
class RGBImage:
    """``rgb`` (H, W, 3) uint8; ``linear`` (H, W, 3) float32 radiance per unit surface irradiance (1/sr),
    noise included; ``range_m`` (H, W) float32 true range along each ray (-1 = no hit; ground truth, for
    calibration only); ``valid`` (H, W) bool hit mask."""

    rgb: np.ndarray
    linear: np.ndarray
    range_m: np.ndarray
    valid: np.ndarray


def sun_direction_in_water(sun_elevation_deg: float, sun_azimuth_deg: float) -> tuple[FloatArray, float]:
    """Unit NED vector pointing *towards* the refracted sun, and cos of its zenith angle in water."""
    zenith_air = np.radians(90.0 - np.clip(sun_elevation_deg, 0.0, 90.0))
    zenith_w = np.arcsin(np.sin(zenith_air) / N_WATER)
    az = np.radians(sun_azimuth_deg)
    l_w = np.array([np.sin(zenith_w) * np.cos(az), np.sin(zenith_w) * np.sin(az), -np.cos(zenith_w)])
    return l_w, float(np.cos(zenith_w))


def _rgb(geom: CameraGeometry, spec: RGBCameraSpec, raycaster: RayCaster, state: RigidBodyState, water_type: str,
         sun_elevation_deg: float, rng: np.random.Generator | None) -> RGBImage:
    origin, dirs = geom.world_rays(state)
    hits = raycaster.cast(origin, dirs, spec.max_range_m)
    return _rgb_from_hits(geom, spec, origin, dirs, hits, water_type, sun_elevation_deg, rng)


def _rgb_from_hits(geom: CameraGeometry, spec: RGBCameraSpec, origin: FloatArray, dirs: FloatArray, hits: RayHits,
                   water_type: str, sun_elevation_deg: float, rng: np.random.Generator | None) -> RGBImage:
    optics = water_optics(water_type)
    hit = hits.hit
    r = np.where(hit, hits.distance_m, np.inf)
    e0 = max(float(np.sin(np.radians(sun_elevation_deg))), 0.0)
    l_w, cos_zw = sun_direction_in_water(sun_elevation_deg, spec.sun_azimuth_deg)
    f_d = float(spec.diffuse_fraction)

    n = hits.normal_ned
    facing = np.einsum("ij,ij->i", n, dirs)
    n = n * np.where(facing > 0.0, -1.0, 1.0)[:, None]  # normals towards the camera
    cos_lamp = np.clip(-np.einsum("ij,ij->i", n, dirs), 0.0, 1.0)
    shade = (1.0 - f_d) * np.maximum(n @ l_w, 0.0) / cos_zw + f_d * (1.0 - n[:, 2]) / 2.0

    # The light from the surface, J_c exp(-beta^D_c z), computed for the rays that hit (elsewhere it is 0):
    # elementwise, so each hit ray's terms are the same floats as computed over all rays
    r_hit = r[hit]
    depth_hit = origin[2] + r_hit * dirs[hit, 2]
    sun = optics.downwelling(depth_hit) * (e0 * shade[hit])[:, None]  # (n_hit, 3)
    t_d = np.exp(-r_hit[:, None] * optics.beta_d_per_m)  # (n_hit, 3)
    lamp = (spec.lamp_intensity * cos_lamp[hit] / np.maximum(r_hit, MIN_LAMP_RANGE_M) ** 2)[:, None] * t_d
    j = hits.albedo_rgb[hit] / np.pi * (sun + lamp)
    direct = np.zeros((hit.shape[0], 3))
    direct[hit] = j * t_d
    b_inf = optics.b_inf_per_irradiance * optics.downwelling(origin[2]) * e0  # (3,)
    t_b = np.exp(-r[:, None] * optics.beta_b_per_m)  # 0 where no hit
    return _develop(geom, spec, direct + b_inf * (1.0 - t_b), r, hit, rng)


def _develop(geom: CameraGeometry, spec: RGBCameraSpec, linear: FloatArray, r: FloatArray, hit: np.ndarray,
             rng: np.random.Generator | None) -> RGBImage:
    """The sensor: noise on the linear radiance (in display units), the exposure, clipping, gamma, 8 bits."""
    if rng is not None and spec.noise_sigma > 0:
        linear = linear + rng.standard_normal(linear.shape) * (spec.noise_sigma / spec.exposure)
    display = np.clip(linear * spec.exposure, 0.0, 1.0) ** (1.0 / spec.gamma)
    h, w = geom.height_px, geom.width_px
    return RGBImage(
        rgb=np.rint(display * 255.0).astype(np.uint8).reshape(h, w, 3),
        linear=linear.astype(np.float32).reshape(h, w, 3),
        range_m=np.where(hit, r, -1.0).astype(np.float32).reshape(h, w),
        valid=hit.reshape(h, w),
    )


def render_rgb(raycaster: RayCaster, state: RigidBodyState, camera_cfg: RGBCameraSpec | Mapping[str, Any],
               water_type: str, rng: np.random.Generator | None = None, *,
               sun_elevation_deg: float = 60.0) -> RGBImage:
    """Render an underwater RGB image (see the module docstring for the model).

    ``camera_cfg`` is an :class:`RGBCameraSpec` or a dict of its fields (``width_px``, ``hfov_deg``,
    ``lamp_intensity``, ``exposure`` ...); ``water_type`` a Jerlov type; ``rng`` drives the sensor noise
    (noise-free if ``None``).
    """
    spec = _as_spec(camera_cfg, RGBCameraSpec, "RGBCamera")
    return _rgb(_cached_geometry(spec), spec, raycaster, state, water_type, sun_elevation_deg, rng)


# ------------------------------------------------------------------------------------- auto-exposure

METER_MEAN_GREY = 0.18
"""Linear display value the mean luminance is exposed to (the photographic mid grey)."""
METER_HIGHLIGHT = 0.95
"""Linear display value the 99.5th-percentile channel value of the central half of the frame may reach
at most (the subject's highlights kept)."""
METER_SIGMA_FRACTION = 0.2
"""Width of the centre-weighted metering Gaussian, as a fraction of the frame's width."""
MIN_EXPOSURE_FACTOR = 1.0 / 64.0
"""Shortest integration relative to the spec's base exposure (bright scenes near the surface)."""
MAX_INTEGRATION_GAIN = 64.0
"""Longest integration relative to the base exposure (about 1/1000 s -> 1/15 s)."""
MAX_SENSOR_GAIN = 64.0
"""Largest analogue gain on top of the longest integration (about ISO 100 -> 6400); it amplifies the noise."""
REC709_LUMA = np.array([0.2126, 0.7152, 0.0722])


def metering_weights(height_px: int, width_px: int) -> np.ndarray:
    """Centre-weighted metering (H, W), summing to 1: a Gaussian of :data:`METER_SIGMA_FRACTION` of the
    frame's width about the centre, where the pan-tilt unit puts the subject."""
    y = (np.arange(height_px) + 0.5 - height_px / 2) / width_px
    x = (np.arange(width_px) + 0.5 - width_px / 2) / width_px
    w = np.exp(-0.5 * (y[:, None] ** 2 + x[None, :] ** 2) / METER_SIGMA_FRACTION**2)
    return np.asarray(w / w.sum())


def metered_exposure(linear: np.ndarray, base_exposure: float) -> float:
    """The exposure a metering camera picks for a scene of linear radiance ``linear`` (H, W, 3).

    Centre-weighted (:func:`metering_weights`): ``min(METER_MEAN_GREY / weighted mean luminance,
    METER_HIGHLIGHT / 99.5th percentile of the channels in the central half of the frame)``, clipped to
    ``base_exposure * [MIN_EXPOSURE_FACTOR, MAX_INTEGRATION_GAIN * MAX_SENSOR_GAIN]``. The subject
    sets the exposure; bright surroundings at the edges (sunlit sand below a dark hull) may clip, as
    in any centre-weighted photograph. A black scene gets the longest exposure.
    """
    x = np.asarray(linear, dtype=float)
    if x.ndim != 3 or x.shape[2] != 3:
        raise ConfigError("linear", f"must be an (H, W, 3) image, got shape {x.shape}")
    h, w = x.shape[:2]
    lo = base_exposure * MIN_EXPOSURE_FACTOR
    hi = base_exposure * MAX_INTEGRATION_GAIN * MAX_SENSOR_GAIN
    mean_y = float(np.sum((x @ REC709_LUMA) * metering_weights(h, w)))
    centre = x[h // 4: h - h // 4 or None, w // 4: w - w // 4 or None]
    peak = float(np.percentile(centre if centre.size else x, 99.5))
    candidates = [hi]
    if mean_y > 0.0:
        candidates.append(METER_MEAN_GREY / mean_y)
    if peak > 0.0:
        candidates.append(METER_HIGHLIGHT / peak)
    return float(np.clip(min(candidates), lo, hi))


def exposed_spec(spec: RGBCameraSpec, exposure: float) -> RGBCameraSpec:
    """``spec`` at ``exposure``; beyond the longest integration the analogue gain amplifies the noise."""
    gain = max(1.0, exposure / (spec.exposure * MAX_INTEGRATION_GAIN))
    return spec.model_copy(update={"exposure": float(exposure), "noise_sigma": float(spec.noise_sigma) * gain})




def rgb_std(rgb: np.ndarray) -> float:
    """Per-channel standard deviation of the 0-255 pixel values, averaged over the channels."""
    x = np.asarray(rgb, dtype=float).reshape(-1, 3)
    return float(np.mean(x.std(axis=0)))


@dataclass(frozen=True)
class MeteredImage:
    """An auto-exposed frame: ``image`` (its ``rgb`` is what the camera delivered), the metered
    ``exposure`` (gain from linear radiance to display units), the ``base_exposure`` of the camera's
    spec, and ``spec``, the spec the frame was developed with (exposure and noise as used)."""

    image: RGBImage
    exposure: float
    base_exposure: float
    spec: RGBCameraSpec
    noise_free_rgb: np.ndarray
    """The same radiance developed at the same exposure without sensor noise (H, W, 3) uint8: what the
    scene itself contributes to the picture (for figures: ``rgb_std`` of it is the scene's contrast)."""

    @property
    def exposure_factor(self) -> float:
        """The metered exposure relative to the base (fixed) exposure."""
        return self.exposure / self.base_exposure

    @property
    def analogue_gain(self) -> float:
        """The share of the exposure made by amplification beyond the longest integration (>= 1)."""
        return max(1.0, self.exposure / (self.base_exposure * MAX_INTEGRATION_GAIN))


def render_rgb_metered(raycaster: RayCaster, state: RigidBodyState, camera_cfg: RGBCameraSpec | Mapping[str, Any],
                       water_type: str, rng: np.random.Generator | None = None, *,
                       sun_elevation_deg: float = 60.0) -> MeteredImage:
    """Render like :func:`render_rgb` with the exposure metered first, as an auto-exposing camera does.

    The scene's noise-free linear radiance is metered (:func:`metered_exposure`, the same meter as the
    photo payload's), then the sensor develops the *same* radiance at that exposure: noise (amplified
    by any analogue gain beyond the longest integration, :func:`exposed_spec`), clipping, gamma and
    8-bit quantisation. Nothing is stretched after the fact, so a frame of open water stays a frame of
    veiling light and noise, and ``linear = (pixel / 255) ** gamma / exposure`` recovers the radiance.
    One ray cast per frame (the metering reuses it).
    """
    spec = _as_spec(camera_cfg, RGBCameraSpec, "RGBCamera")
    geom = _cached_geometry(spec)
    origin, dirs = geom.world_rays(state)
    hits = raycaster.cast(origin, dirs, spec.max_range_m)
    clean = _rgb_from_hits(geom, spec, origin, dirs, hits, water_type, sun_elevation_deg, None)
    exposure = metered_exposure(clean.linear, spec.exposure)
    exposed = exposed_spec(spec, exposure)
    r = np.where(hits.hit, hits.distance_m, np.inf)
    linear = clean.linear.reshape(-1, 3).astype(float)
    img = _develop(geom, exposed, linear, r, hits.hit, rng)
    noise_free = img if rng is None else _develop(geom, exposed, linear, r, hits.hit, None)
    return MeteredImage(img, exposure, float(spec.exposure), exposed, noise_free.rgb)


@dataclass(frozen=True)
class RGBReading(Reading):
    """``values`` (H, W, 3) uint8 image; ``linear`` (H, W, 3) float32 linear radiance (1/sr, relative to
    the surface irradiance)."""

    linear: np.ndarray


class RGBCamera(Sensor):
    kind = "RGBCamera"

    def __init__(self, name: str, spec: RGBCameraSpec, period_steps: int, physics_hz: float) -> None:
        super().__init__(name, spec, period_steps, physics_hz)
        self.s: RGBCameraSpec = spec
        self.geometry = CameraGeometry.from_spec(spec)

    uses_rays = True

    def ray_request(self, ctx: SensorContext) -> RayRequest:
        origin, dirs = self.geometry.world_rays(ctx.state, ctx.rotation)
        return RayRequest(origin, dirs, self.s.max_range_m)

    def measure_hits(self, ctx: SensorContext, st: SensorState, req: RayRequest, hits: RayHits) -> RGBReading:
        img = _rgb_from_hits(self.geometry, self.s, req.origins_ned_m, req.directions_ned, hits, ctx.water_type,
                             ctx.sun_elevation_deg, st.rng)
        return RGBReading.make(fresh=True, time_s=float(ctx.time_s), values=frozen(img.rgb), linear=frozen(img.linear))

    def empty(self) -> RGBReading:
        shape = (self.geometry.height_px, self.geometry.width_px, 3)
        return RGBReading(False, -1.0, frozen(np.zeros(shape, np.uint8)), frozen(np.zeros(shape, np.float32)))

    def space(self) -> spaces.Dict:
        shape = (self.geometry.height_px, self.geometry.width_px, 3)
        d: dict[str, Any] = base_space()
        d["values"] = spaces.Box(0, 255, shape=shape, dtype=np.uint8)
        d["linear"] = box(shape, -np.inf, np.inf, np.float32)
        return spaces.Dict(d)
