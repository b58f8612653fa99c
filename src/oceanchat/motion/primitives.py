"""Motion primitives of the paper: ``turn_left(angle)``, ``turn_right(angle)``, ``move_forward(distance)``.

The vehicle cannot turn on the spot: a turn of ``angle`` flies a circular arc of radius ``radius_m``
(at least the identified minimum turning radius) and so also advances by ``radius_m * angle`` of path.
Each primitive is a static description in the *body frame* of its start pose (x forward, y
starboard, heading change positive to starboard) and carries its swept path sampled at most
``sample_spacing_m`` apart (end point included, start point excluded: the start is the previous
primitive's end). The planner rotates/translates these samples once per expansion and checks them
against the clearance map with a safety margin.

Conventions: NED, heading clockwise from north, so ``turn_right`` increases the heading and
``turn_left`` decreases it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.motion.unicycle import UnicycleModel, arc_offsets_body

TURN_LEFT = "turn_left"
TURN_RIGHT = "turn_right"
MOVE_FORWARD = "move_forward"
DEFAULT_SAMPLE_SPACING_M = 1.0


@dataclass(frozen=True)
class MotionPrimitive:
    """One primitive (static, body frame of its start pose).

    ``name``: ``turn_left`` / ``turn_right`` / ``move_forward``; ``value``: the turn angle in radians
    (> 0) or the distance in metres; ``radius_m``: turning radius (``inf`` for move_forward);
    ``length_m``: path length; ``delta_heading_rad``: heading change (positive to starboard);
    ``end_body``: (3,) end offset (x fwd m, y stbd m, dpsi rad); ``samples_body``: (M, 3) sampled
    swept path (x, y, heading change), spacing <= the requested spacing, last row = ``end_body``.
    """

    name: str
    value: float
    radius_m: float
    length_m: float
    delta_heading_rad: float
    end_body: FloatArray = field(repr=False)
    samples_body: FloatArray = field(repr=False)

    @property
    def curvature_1_m(self) -> float:
        """Signed curvature (1/m, positive to starboard)."""
        return 0.0 if math.isinf(self.radius_m) else math.copysign(1.0 / self.radius_m, self.delta_heading_rad)

    def as_tuple(self) -> tuple[str, float]:
        """``(name, angle_rad or distance_m)`` as the task level names it."""
        return (self.name, self.value)

    def swept_path_ne(self, pose: Sequence[float] | FloatArray) -> FloatArray:
        """The sampled swept path (M, 2) in world (north, east) metres from start ``pose`` (n, e, psi)."""
        n0, e0, psi0 = (float(v) for v in pose)
        c, s = math.cos(psi0), math.sin(psi0)
        x = self.samples_body[:, 0]
        y = self.samples_body[:, 1]
        return np.stack([(c * x - s * y) + n0, (s * x + c * y) + e0], axis=1)

    def end_pose(self, pose: Sequence[float] | FloatArray) -> FloatArray:
        """End pose (n, e, psi) from start ``pose``; heading wrapped to [-pi, pi)."""
        n0, e0, psi0 = (float(v) for v in pose)
        c, s = math.cos(psi0), math.sin(psi0)
        x, y, dpsi = (float(v) for v in self.end_body)
        psi = (psi0 + dpsi + math.pi) % (2.0 * math.pi) - math.pi
        return np.array([(c * x - s * y) + n0, (s * x + c * y) + e0, psi])


def _n_samples(length_m: float, spacing_m: float) -> int:
    return max(1, math.ceil(length_m / spacing_m - 1e-9))


def _make(name: str, value: float, radius_m: float, signed_dpsi: float, spacing_m: float) -> MotionPrimitive:
    check_range("sample_spacing_m", spacing_m, 0.05, 10.0, "m")
    if name == MOVE_FORWARD:
        length = value
        curv = 0.0
    else:
        length = radius_m * abs(signed_dpsi)
        curv = math.copysign(1.0 / radius_m, signed_dpsi)
    m = _n_samples(length, spacing_m)
    s = np.linspace(length / m, length, m)
    samples = arc_offsets_body(length, curv, s)
    samples.setflags(write=False)
    end = samples[-1].copy()
    end.setflags(write=False)
    return MotionPrimitive(name, float(value), float(radius_m), float(length), float(signed_dpsi), end, samples)


def turn_left(
    angle_rad: float, radius_m: float, sample_spacing_m: float = DEFAULT_SAMPLE_SPACING_M
) -> MotionPrimitive:
    """Turn to port by ``angle_rad`` (0, pi] on an arc of ``radius_m`` (> 0 m)."""
    a = check_range("angle_rad", angle_rad, 1e-6, math.pi, "rad")
    r = check_range("radius_m", radius_m, 1e-2, 1e5, "m")
    return _make(TURN_LEFT, a, r, -a, sample_spacing_m)


def turn_right(
    angle_rad: float, radius_m: float, sample_spacing_m: float = DEFAULT_SAMPLE_SPACING_M
) -> MotionPrimitive:
    """Turn to starboard by ``angle_rad`` (0, pi] on an arc of ``radius_m`` (> 0 m)."""
    a = check_range("angle_rad", angle_rad, 1e-6, math.pi, "rad")
    r = check_range("radius_m", radius_m, 1e-2, 1e5, "m")
    return _make(TURN_RIGHT, a, r, a, sample_spacing_m)


def move_forward(distance_m: float, sample_spacing_m: float = DEFAULT_SAMPLE_SPACING_M) -> MotionPrimitive:
    """Straight segment of ``distance_m`` (0, 10 000] metres."""
    d = check_range("distance_m", distance_m, 1e-3, 1e4, "m")
    return _make(MOVE_FORWARD, d, math.inf, 0.0, sample_spacing_m)


@dataclass(frozen=True)
class PrimitiveSet:
    """A configurable, immutable set of primitives with stacked samples for vectorised checks.

    Build it with :meth:`from_model` (angles and distances against a :class:`UnicycleModel`) or
    directly from a sequence of :class:`MotionPrimitive`. An empty set raises ConfigError.

    ``stacked_samples_body`` (S, 3) concatenates every primitive's samples; ``sample_slices`` gives
    each primitive's start index in it (for ``np.minimum.reduceat``).
    """

    primitives: tuple[MotionPrimitive, ...]
    stacked_samples_body: FloatArray = field(init=False, repr=False)
    sample_starts: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        prims = tuple(self.primitives)
        if not prims:
            raise ConfigError("primitives", "the primitive set is empty; give at least one turn angle or distance")
        for p in prims:
            if not isinstance(p, MotionPrimitive):
                raise ConfigError("primitives", f"expected MotionPrimitive items, got {type(p).__name__}")
        object.__setattr__(self, "primitives", prims)
        stacked = np.ascontiguousarray(np.concatenate([p.samples_body for p in prims], axis=0))
        stacked.setflags(write=False)
        counts = np.array([p.samples_body.shape[0] for p in prims], dtype=np.int64)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        starts.setflags(write=False)
        object.__setattr__(self, "stacked_samples_body", stacked)
        object.__setattr__(self, "sample_starts", starts)

    def __len__(self) -> int:
        return len(self.primitives)

    def __iter__(self) -> Iterator[MotionPrimitive]:
        return iter(self.primitives)

    def __getitem__(self, i: int) -> MotionPrimitive:
        return self.primitives[i]

    @property
    def max_length_m(self) -> float:
        return max(p.length_m for p in self.primitives)

    @property
    def min_length_m(self) -> float:
        return min(p.length_m for p in self.primitives)

    @classmethod
    def from_model(
        cls,
        model: UnicycleModel,
        turn_angles_rad: Iterable[float] = (math.radians(15.0), math.radians(30.0), math.radians(45.0)),
        forward_distances_m: Iterable[float] = (5.0, 10.0, 20.0),
        turn_radii_m: Iterable[float] | None = None,
        sample_spacing_m: float = DEFAULT_SAMPLE_SPACING_M,
    ) -> PrimitiveSet:
        """Left and right turns for every angle (rad) and radius (m, default: the model's minimum
        turning radius; a radius below it raises ParameterRangeError) plus a straight move for every
        distance (m). Both empty -> ConfigError."""
        angles = [float(a) for a in turn_angles_rad]
        dists = [float(d) for d in forward_distances_m]
        radii = [model.min_turn_radius_m] if turn_radii_m is None else [float(r) for r in turn_radii_m]
        for r in radii:
            check_range("turn_radii_m", r, model.min_turn_radius_m * (1 - 1e-9), 1e5, "m")
        if angles and not radii:
            raise ConfigError("turn_radii_m", "turn angles were given but no turning radius")
        prims: list[MotionPrimitive] = []
        for r in radii:
            for a in angles:
                prims.append(turn_left(a, r, sample_spacing_m))
                prims.append(turn_right(a, r, sample_spacing_m))
        for d in dists:
            prims.append(move_forward(d, sample_spacing_m))
        if not prims:
            raise ConfigError(
                "primitives", "the primitive set is empty: turn_angles_rad and forward_distances_m are both empty"
            )
        return cls(tuple(prims))
