"""Landmarks: named objects on or above the seabed (reefs, wrecks, gliders, pipelines, rocks).

Each landmark is a simple collision shape in its own local frame (x along its length, y to its
starboard, z down), placed at ``position_ned_m`` (the shape's centre) and rotated by ``yaw_rad``
(clockwise from north) about the NED z axis. ``size_m`` = (length, width, height) are full extents:

- ``sphere``: radius = length / 2 (width and height must equal length);
- ``box``: half extents = size / 2;
- ``cylinder``: axis along local x, length = size[0], radius = size[1] / 2 (size[2] must equal size[1]);
- ``capsule``: axis along local x, overall length = size[0] (caps included), radius = size[1] / 2.

``signed_distance`` is exact for all four shapes (negative inside); ``to_mesh`` gives an outward-facing
triangle mesh for the sensors' ray caster.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import TYPE_CHECKING, Literal, get_args

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray

if TYPE_CHECKING:
    import trimesh  # imported where a mesh is built: trimesh and its scipy take a second to import

ShapeName = Literal["sphere", "box", "cylinder", "capsule"]
LandmarkKind = Literal["coral_reef", "shipwreck", "warship", "glider", "pipeline", "rock"]
SHAPES: tuple[str, ...] = get_args(ShapeName)
KINDS: tuple[str, ...] = get_args(LandmarkKind)


@dataclass(frozen=True)
class KindDefaults:
    """Default shape, size (length, width, height) [m], albedo and description of a landmark kind."""

    shape: ShapeName
    size_m: tuple[float, float, float]
    albedo_rgb: tuple[float, float, float]
    description: str


# Typical sizes: an Iver2-class glider is ~1.8 m x 0.2 m; a WW2 destroyer ~110 m x 11 m; a small
# coastal wreck ~40 m; patch reefs tens of metres across.
KIND_DEFAULTS: Mapping[str, KindDefaults] = MappingProxyType(
    {
        "coral_reef": KindDefaults("sphere", (16.0, 16.0, 16.0), (0.85, 0.45, 0.40), "a patch coral reef"),
        "shipwreck": KindDefaults("box", (40.0, 8.0, 7.0), (0.45, 0.30, 0.20), "the rusting hull of a wreck"),
        "warship": KindDefaults("capsule", (110.0, 11.0, 11.0), (0.40, 0.42, 0.45), "a sunken warship"),
        "glider": KindDefaults("capsule", (1.8, 0.22, 0.22), (0.95, 0.85, 0.10), "an underwater glider"),
        "pipeline": KindDefaults("cylinder", (200.0, 0.8, 0.8), (0.55, 0.55, 0.50), "a seabed pipeline"),
        "rock": KindDefaults("sphere", (3.0, 3.0, 3.0), (0.35, 0.33, 0.30), "a large rock"),
    }
)


def _yaw_matrix(yaw_rad: float) -> FloatArray:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _default_size() -> FloatArray:
    return np.ones(3)


@dataclass(frozen=True)
class Landmark:
    """One landmark (static description). Positions NED [m], yaw clockwise from north [rad]."""

    id: str
    kind: LandmarkKind
    position_ned_m: FloatArray
    yaw_rad: float = 0.0
    shape: ShapeName = "sphere"
    size_m: FloatArray = field(default_factory=_default_size)
    albedo_rgb: FloatArray = field(default_factory=lambda: np.full(3, 0.5))
    description: str = ""

    def __post_init__(self) -> None:
        if not self.id:
            raise ConfigError("landmark.id", "must be a non-empty string")
        f = f"landmark {self.id}"
        if self.kind not in KINDS:
            raise ConfigError(f"{f}.kind", f"unknown kind {self.kind!r}; known: {', '.join(KINDS)}")
        if self.shape not in SHAPES:
            raise ConfigError(f"{f}.shape", f"unknown shape {self.shape!r}; known: {', '.join(SHAPES)}")
        pos = np.array(self.position_ned_m, dtype=float).reshape(-1)
        size = np.array(self.size_m, dtype=float).reshape(-1)
        albedo = np.array(self.albedo_rgb, dtype=float).reshape(-1)
        if pos.size != 3 or not np.all(np.isfinite(pos)):
            raise ConfigError(
                f"{f}.position_ned_m", f"must be 3 finite numbers (got {self.position_ned_m!r})"
            )
        if size.size != 3:
            raise ConfigError(f"{f}.size_m", f"must be (length, width, height) (got {self.size_m!r})")
        for axis, v in zip(("length", "width", "height"), size, strict=True):
            check_range(f"{f}.size_m.{axis}", float(v), 0.01, 1000.0, "m")
        if albedo.size != 3:
            raise ConfigError(f"{f}.albedo_rgb", f"must be 3 numbers in [0, 1] (got {self.albedo_rgb!r})")
        for ch, v in zip("rgb", albedo, strict=True):
            check_range(f"{f}.albedo_rgb.{ch}", float(v), 0.0, 1.0)
        check_range(f"{f}.yaw_rad", self.yaw_rad, -4 * math.pi, 4 * math.pi, "rad")
        if self.shape == "sphere" and not (size[0] == size[1] == size[2]):
            raise ConfigError(f"{f}.size_m", f"a sphere needs equal extents (got {size.tolist()})")
        if self.shape == "cylinder" and size[1] != size[2]:
            raise ConfigError(f"{f}.size_m", f"a cylinder needs width == height (got {size.tolist()})")
        if self.shape == "capsule" and (size[1] != size[2] or size[0] < size[1]):
            raise ConfigError(
                f"{f}.size_m", f"a capsule needs width == height <= length (got {size.tolist()})"
            )
        for name, arr in (("position_ned_m", pos), ("size_m", size), ("albedo_rgb", albedo)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "yaw_rad", float(self.yaw_rad))

    # ---------------------------------------------------------------------------------- geometry
    def to_local(self, points_ned_m: ArrayLike) -> FloatArray:
        """Points (N,3) NED -> the landmark's local frame."""
        p = np.atleast_2d(np.asarray(points_ned_m, dtype=float)) - self.position_ned_m
        return np.asarray(p @ _yaw_matrix(self.yaw_rad))  # row-vector form of R^T p

    @cached_property
    def bounding_radius_m(self) -> float:
        """Radius of a sphere around ``position_ned_m`` that contains the shape."""
        return float(0.5 * np.linalg.norm(self.size_m))

    def signed_distance(self, points_ned_m: ArrayLike) -> FloatArray:
        """Exact signed distance [m] (N,) from points (N,3) NED to the surface; negative inside."""
        q = self.to_local(points_ned_m)
        length, width, _height = self.size_m
        if self.shape == "sphere":
            return np.asarray(np.linalg.norm(q, axis=1) - 0.5 * length)
        if self.shape == "box":
            d = np.abs(q) - 0.5 * self.size_m
            outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
            inside = np.minimum(d.max(axis=1), 0.0)
            return np.asarray(outside + inside)
        radius = 0.5 * width
        if self.shape == "cylinder":
            dr = np.hypot(q[:, 1], q[:, 2]) - radius
            dx = np.abs(q[:, 0]) - 0.5 * length
            dd = np.column_stack([dx, dr])
            return np.asarray(np.minimum(dd.max(axis=1), 0.0) + np.linalg.norm(np.maximum(dd, 0.0), axis=1))
        # capsule: distance to the axis segment minus the radius
        half_seg = 0.5 * length - radius
        x = np.clip(q[:, 0], -half_seg, half_seg)
        return np.asarray(np.sqrt((q[:, 0] - x) ** 2 + q[:, 1] ** 2 + q[:, 2] ** 2) - radius)

    def to_mesh(self) -> trimesh.Trimesh:
        """An outward-facing triangle mesh of the shape in NED."""
        import trimesh

        length, width, _height = (float(v) for v in self.size_m)
        to_x = trimesh.transformations.rotation_matrix(math.pi / 2, [0.0, 1.0, 0.0])  # local z -> x
        if self.shape == "sphere":
            m = trimesh.creation.icosphere(subdivisions=2 if length < 20 else 3, radius=0.5 * length)
        elif self.shape == "box":
            m = trimesh.creation.box(extents=self.size_m)
        elif self.shape == "cylinder":
            m = trimesh.creation.cylinder(radius=0.5 * width, height=length, sections=24, transform=to_x)
        else:
            radius = 0.5 * width
            m = trimesh.creation.capsule(height=length - 2 * radius, radius=radius, count=[16, 16])
            m.apply_transform(to_x)
        pose = np.eye(4)
        pose[:3, :3] = _yaw_matrix(self.yaw_rad)
        pose[:3, 3] = self.position_ned_m
        m.apply_transform(pose)
        return m


def make_landmark(
    kind: str,
    landmark_id: str,
    position_ned_m: ArrayLike,
    yaw_rad: float = 0.0,
    size_m: ArrayLike | None = None,
    shape: str | None = None,
    albedo_rgb: ArrayLike | None = None,
    description: str | None = None,
) -> Landmark:
    """A landmark of ``kind`` with that kind's defaults for whatever is not given."""
    if kind not in KIND_DEFAULTS:
        raise ConfigError("landmark.kind", f"unknown kind {kind!r}; known: {', '.join(KINDS)}")
    d = KIND_DEFAULTS[kind]
    return Landmark(
        id=landmark_id,
        kind=kind,  # type: ignore[arg-type]
        position_ned_m=np.asarray(position_ned_m, dtype=float),
        yaw_rad=float(yaw_rad),
        shape=(shape or d.shape),  # type: ignore[arg-type]
        size_m=np.asarray(size_m if size_m is not None else d.size_m, dtype=float),
        albedo_rgb=np.asarray(albedo_rgb if albedo_rgb is not None else d.albedo_rgb, dtype=float),
        description=description if description is not None else d.description,
    )
