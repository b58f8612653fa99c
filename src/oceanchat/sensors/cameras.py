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
    linear = direct + b_inf * (1.0 - t_b)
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
