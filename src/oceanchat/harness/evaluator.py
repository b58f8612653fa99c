"""Independent verification of the executive's claims against ground truth.

The executive decides from its own belief when a task is done; this module, which may read the
:class:`~oceanchat.world.World`, checks each claim from the *true* trajectory and scene, and answers
with a :class:`Verdict` (verified or not, why, and the evidence as JSON-able values).

- Photos (:func:`verify_photo`): the true landmark lies inside the camera's field of view at the shot
  (the camera's orientation recomputed from the true attitude, the mount and the pan-tilt angles of
  the record, not taken from the renderer), its nearest surface is within the visibility range of the
  water, and the lines of sight to it are not blocked by the seabed or another object (the world's ray
  caster). See :func:`verify_photo` for what "a meaningful part in view" means.
- Orbits and inspections: :func:`swept_angle_deg` (the true angle swept around a centre),
  :func:`photo_bearings_deg` and :func:`distinct_bearings` (photos of a target from distinct sides).
- Surveys (:func:`survey_coverage`): the share of an area's cells within half a swath of the true
  track, the swath (:class:`~oceanchat.sensors.swath.SurveySwath`) taken at the *true* altitude.
- Positions: :func:`distance_to_point_m`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import cKDTree

from oceanchat.core.errors import ConfigError
from oceanchat.core.frames import FloatArray, rotation_body_to_ned
from oceanchat.harness.photos import PhotoRecord
from oceanchat.sensors.optics import visibility_range_m
from oceanchat.sensors.swath import SurveySwath
from oceanchat.world.landmarks import Landmark
from oceanchat.world.raycast import TERRAIN_INDEX
from oceanchat.world.world import World

SURFACE_SAMPLES = 600
"""Points sampled on a landmark's surface to judge how much of it a photo shows."""
FRAME_GRID_PX = (48, 36)
"""Rays cast through the frame (columns, rows) to measure the share of the picture the target fills."""
MIN_SEEN_SAMPLES = 3
"""At least this many of the target's surface directions must be seen (in view, in range, unblocked)."""
MIN_IN_VIEW_FRACTION = 0.25
"""... and at least this share of the target *as it appears from the camera* (the surface directions
that show the target within the visibility range, whatever the camera's pointing) must be in the frame,"""
MIN_APPARENT_SIZE_PX = 10.0
"""The seen part of the target must span at least this many pixels of the photo (its larger image extent):
a smaller target is a speck nobody could recognise, whatever the visibility."""
MIN_FRAME_FRACTION = 0.25
"""... or the target must fill at least this share of the frame (a target larger than the view: a quarter of
the picture is a picture of it)."""


@dataclass(frozen=True)
class Verdict:
    """The evaluator's answer about one claim: ``verified``, a one-line ``reason`` in plain words, and
    the ``evidence`` (JSON-able: floats, ints, bools, strings, lists)."""

    verified: bool
    reason: str
    evidence: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"verified": bool(self.verified), "reason": self.reason, "evidence": dict(self.evidence)}


# --------------------------------------------------------------------------------------------- helpers


def distance_to_point_m(true_position_ned_m: ArrayLike, point_ned_m: ArrayLike, *, horizontal: bool = False) -> float:
    """Euclidean distance [m] between a true position and a point (NED; ``horizontal``: north-east only)."""
    a = np.asarray(true_position_ned_m, dtype=float).reshape(-1)
    b = np.asarray(point_ned_m, dtype=float).reshape(-1)
    n = 2 if horizontal else min(a.size, b.size)
    return float(np.linalg.norm(a[:n] - b[:n]))


def camera_pose_ned(record: PhotoRecord) -> tuple[FloatArray, FloatArray]:
    """The camera's true centre (3,) and camera-to-NED rotation (3, 3) at the shot of ``record``.

    ``R = R_body_to_ned(true_rpy) @ R(mount_roll, mount_pitch + tilt, mount_yaw + pan)``; the optical
    axis is ``R[:, 0]``, image columns go along ``R[:, 1]`` and rows along ``R[:, 2]``.
    """
    r_body = rotation_body_to_ned(*(float(x) for x in record.true_rpy_rad))
    mr, mp, my = (float(x) for x in record.mount_rpy_rad)
    r_cam = r_body @ rotation_body_to_ned(mr, mp + float(record.tilt_rad), my + float(record.pan_rad))
    centre = np.asarray(record.true_position_ned_m, dtype=float) + r_body @ np.asarray(record.mount_position_body_m)
    return centre, r_cam


def _fibonacci_directions(n: int) -> FloatArray:
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = math.pi * (1.0 + math.sqrt(5.0)) * k
    rho = np.sqrt(1.0 - z * z)
    return np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z])


def landmark_surface_points(landmark: Landmark, n: int = SURFACE_SAMPLES) -> FloatArray:
    """``n`` points (n, 3) NED on the surface of a landmark (all its shapes are convex).

    Directions spread evenly on the unit sphere are stretched by the half extents (so an elongated
    shape is sampled along its length, not only near its middle), turned into the landmark's frame,
    and each ray from the centre is bisected to the surface (``signed_distance`` = 0).
    """
    u = _fibonacci_directions(int(n)) * (0.5 * landmark.size_m)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    c, s = math.cos(landmark.yaw_rad), math.sin(landmark.yaw_rad)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    d = u @ rot.T
    lo = np.zeros(len(d))
    hi = np.full(len(d), landmark.bounding_radius_m * 1.01)
    centre = landmark.position_ned_m
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        inside = landmark.signed_distance(centre + mid[:, None] * d) < 0.0
        lo = np.where(inside, mid, lo)
        hi = np.where(inside, hi, mid)
    return np.asarray(centre + (0.5 * (lo + hi))[:, None] * d)


def _in_fov(v_cam: FloatArray, hfov_rad: float, vfov_rad: float) -> np.ndarray:
    """Which camera-frame vectors (N, 3) fall inside a pinhole frame of these fields of view."""
    x = v_cam[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray((x > 0.0)
                          & (np.abs(v_cam[:, 1]) <= x * math.tan(0.5 * hfov_rad))
                          & (np.abs(v_cam[:, 2]) <= x * math.tan(0.5 * vfov_rad)))


def _frame_rays_cam(hfov_rad: float, vfov_rad: float, cols: int, rows: int) -> FloatArray:
    """Unit rays (rows*cols, 3) through a coarse pixel grid of the frame, in the camera frame."""
    ty = math.tan(0.5 * hfov_rad) * ((np.arange(cols) + 0.5) / cols * 2.0 - 1.0)
    tz = math.tan(0.5 * vfov_rad) * ((np.arange(rows) + 0.5) / rows * 2.0 - 1.0)
    yy, zz = np.meshgrid(ty, tz)
    rays = np.column_stack([np.ones(yy.size), yy.ravel(), zz.ravel()])
    return np.asarray(rays / np.linalg.norm(rays, axis=1, keepdims=True))


def _blocker_name(world: World, index: int) -> str:
    if index == TERRAIN_INDEX:
        return "the seabed"
    if 0 <= index < len(world.landmarks):
        return f"the {world.landmarks[index].id}"
    return "something"


# ---------------------------------------------------------------------------------------------- photos


def verify_photo(world: World, record: PhotoRecord, *, visibility_m: float | None = None,
                 run_dir: Path | None = None) -> Verdict:
    """Does the photo of ``record`` truly show its target?

    For a record with a ``target_id``, verified when all of these hold at the moment of the shot:

    1. the nearest surface of the true landmark is within ``visibility_m`` of the camera;
    2. a meaningful part of it is in the frame and seen: of ``SURFACE_SAMPLES`` points on its surface,
       the directions from the camera towards them whose first hit (world ray caster) is the target
       within the visibility range "show the target"; those inside the frame (the camera's true
       orientation and the record's fields of view) are "seen". At least ``MIN_SEEN_SAMPLES`` must be
       seen, and either ``MIN_IN_VIEW_FRACTION`` of the showing directions are seen or the target
       fills ``MIN_FRAME_FRACTION`` of a coarse grid of rays through the frame; and the seen part spans
       at least ``MIN_APPARENT_SIZE_PX`` pixels of the photo;
    3. which fails, with the blocker named, where the lines of sight inside the frame and range hit the
       seabed or another object first.

    For a record without a target there is nothing to check but the file: verified when the file is in
    ``run_dir``. With ``run_dir`` given, a record whose file is missing is never verified.

    Parameters
    ----------
    world : World
        The true world of the run.
    record : PhotoRecord
        The photo's record (true pose at the shot, pan/tilt, fields of view, water type).
    visibility_m : float or None
        Visibility range [m]; None: :func:`~oceanchat.sensors.optics.visibility_range_m` of the
        record's water type.
    run_dir : Path or None
        The run folder, to check that the file exists (None: not checked, ``file_exists`` is None).

    Returns
    -------
    Verdict
        Evidence: ``file``, ``file_exists``, ``target_id``, ``visibility_m`` and, for a target,
        ``distance_m`` (camera to the nearest surface), ``centre_distance_m``, ``off_axis_deg`` (optical
        axis to the landmark's centre), ``centre_in_fov``, ``in_fov`` (condition 2), ``seen_samples``,
        ``in_view_fraction``, ``frame_fraction``, ``apparent_size_px``, ``blocked_fraction`` and ``blocked_by``.
    """
    vis = float(visibility_m) if visibility_m is not None else visibility_range_m(record.water_type)
    file_exists: bool | None = None
    if run_dir is not None:
        file_exists = bool(record.file) and (Path(run_dir) / record.file).is_file()
    ev: dict[str, Any] = {"file": record.file, "file_exists": file_exists, "target_id": record.target_id,
                          "visibility_m": vis}
    if file_exists is False:
        return Verdict(False, f"the photo file {record.file or '(none)'} is not in the run folder", ev)
    if record.target_id is None:
        if file_exists:
            return Verdict(True, "a photo with no target: the file is in the run folder (nothing else to check)",
                           ev)
        return Verdict(False, "a photo with no target and no run folder to find its file in", ev)
    ids = [lm.id for lm in world.landmarks]
    if record.target_id not in ids:
        return Verdict(False, f"there is no landmark {record.target_id!r} in the world", ev)
    index = ids.index(record.target_id)
    lm = world.landmarks[index]
    name = lm.id

    centre, r_cam = camera_pose_ned(record)
    distance = max(0.0, float(lm.signed_distance(centre[None, :])[0]))
    to_centre = lm.position_ned_m - centre
    centre_dist = float(np.linalg.norm(to_centre))
    off_axis = math.degrees(math.acos(float(np.clip(r_cam[:, 0] @ to_centre / max(centre_dist, 1e-12), -1.0, 1.0))))
    centre_in_fov = bool(_in_fov((to_centre @ r_cam)[None, :], record.hfov_rad, record.vfov_rad)[0])
    ev.update(distance_m=distance, centre_distance_m=centre_dist, off_axis_deg=off_axis,
              centre_in_fov=centre_in_fov)

    # Lines of sight towards points on the target's surface.
    pts = landmark_surface_points(lm)
    v = pts - centre
    rng_pts = np.linalg.norm(v, axis=1)
    dirs = v / np.maximum(rng_pts, 1e-12)[:, None]
    in_fov_pts = _in_fov(v @ r_cam, record.hfov_rad, record.vfov_rad)
    hits = world.raycaster.cast(centre, np.ascontiguousarray(dirs), float(rng_pts.max() + 1.0))
    shows = hits.hit & (hits.object_index == index) & (hits.distance_m <= vis)
    seen = shows & in_fov_pts
    near_in_frame = in_fov_pts & (rng_pts <= vis + 0.5 * float(np.max(lm.size_m)))
    blocked = near_in_frame & hits.hit & (hits.object_index != index) & (hits.distance_m < rng_pts)
    n_seen = int(seen.sum())
    n_shows = int(shows.sum())
    in_view_fraction = n_seen / n_shows if n_shows else 0.0
    blocked_fraction = float(blocked.sum() / max(int(near_in_frame.sum()), 1))
    blocked_by = None
    if blocked.any():
        blocked_by = _blocker_name(world, int(np.bincount(hits.object_index[blocked] + 2).argmax() - 2))

    # Share of the frame the target fills (within the visibility range).
    cols, rows = FRAME_GRID_PX
    frame_dirs = np.ascontiguousarray(_frame_rays_cam(record.hfov_rad, record.vfov_rad, cols, rows) @ r_cam.T)
    fh = world.raycaster.cast(centre, frame_dirs, vis)
    frame_fraction = float(np.mean(fh.hit & (fh.object_index == index)))

    apparent_px = 0.0
    if n_seen:
        q = v[seen] @ r_cam  # camera frame: x along the axis, y to the columns, z to the rows
        f_px = 0.5 * record.width_px / math.tan(0.5 * record.hfov_rad)
        u, w = f_px * q[:, 1] / q[:, 0], f_px * q[:, 2] / q[:, 0]
        apparent_px = float(max(np.ptp(u), np.ptp(w)))

    meaningful = n_seen >= MIN_SEEN_SAMPLES and (in_view_fraction >= MIN_IN_VIEW_FRACTION
                                                 or frame_fraction >= MIN_FRAME_FRACTION)
    ev.update(in_fov=bool(meaningful), seen_samples=n_seen, showing_samples=n_shows, apparent_size_px=apparent_px,
              in_view_fraction=float(in_view_fraction), frame_fraction=frame_fraction,
              blocked_fraction=blocked_fraction, blocked_by=blocked_by)
    if distance > vis:
        return Verdict(False, f"the {name} is {distance:.1f} m away, beyond the visibility range of "
                              f"{vis:.1f} m in Jerlov {record.water_type} water", ev)
    if meaningful and apparent_px < MIN_APPARENT_SIZE_PX:
        return Verdict(False, f"the {name} is in the frame but only {apparent_px:.0f} px across (at least "
                              f"{MIN_APPARENT_SIZE_PX:.0f} px needed to make it out)", ev)
    if meaningful:
        return Verdict(True, f"the {name} is in the frame at {distance:.1f} m ({100 * in_view_fraction:.0f}% of it "
                             f"in view, {100 * frame_fraction:.0f}% of the frame)", ev)
    if not in_fov_pts.any():
        return Verdict(False, f"the {name} is outside the camera's field of view (its centre {off_axis:.0f} deg "
                              "off the optical axis)", ev)
    if blocked_by is not None and blocked_fraction >= 0.5:
        return Verdict(False, f"the line of sight to the {name} is blocked by {blocked_by}", ev)
    if n_seen == 0:
        return Verdict(False, f"no part of the {name} in the frame is within the visibility range of {vis:.1f} m "
                              f"(its nearest surface is {distance:.1f} m away, out of the frame)", ev)
    return Verdict(False, f"too little of the {name} is in the frame ({n_seen} of {SURFACE_SAMPLES} surface points "
                          f"seen, {100 * in_view_fraction:.0f}% of it in view, {100 * frame_fraction:.0f}% "
                          "of the frame)", ev)


def photo_bearings_deg(world: World, records: Iterable[PhotoRecord], target_id: str, *,
                       visibility_m: float | None = None, run_dir: Path | None = None) -> list[float]:
    """The side of the target each photo shows, as a true bearing [deg, 0-360, clockwise from north]
    from the target toward the camera, of the ``records`` of ``target_id`` that :func:`verify_photo`
    verifies, in the records' order.

    The side seen is the one the camera looks at: the bearing of the optical axis reversed. (For a
    camera off to one side and aimed at the object that is the bearing from the object's centre to the
    camera; for a shot taken passing over the object it is the way the pass came from, where the
    bearing to the camera's position, nearly above the centre, says nothing.) A camera looking within
    15 deg of straight down sees the top from everywhere: its bearing is that of its position."""
    lm = world.landmark(target_id)
    out = []
    for rec in records:
        if rec.target_id != target_id:
            continue
        if not verify_photo(world, rec, visibility_m=visibility_m, run_dir=run_dir).verified:
            continue
        centre, r_cam = camera_pose_ned(rec)
        back = -r_cam[:, 0]
        if math.hypot(float(back[0]), float(back[1])) > math.sin(math.radians(15.0)):
            d = back
        else:
            d = centre - lm.position_ned_m
        out.append(round(math.degrees(math.atan2(float(d[1]), float(d[0]))), 9) % 360.0)
    return out


def distinct_bearings(bearings_deg: Sequence[float], min_separation_deg: float = 45.0) -> int:
    """The largest number of the bearings that are pairwise at least ``min_separation_deg`` apart on
    the circle (greedy from each starting bearing, which is optimal on a circle)."""
    if min_separation_deg <= 0.0:
        raise ConfigError("min_separation_deg", f"must be > 0, got {min_separation_deg!r}")
    b = sorted(float(x) % 360.0 for x in bearings_deg)
    best = 0
    for i in range(len(b)):
        order = b[i:] + [x + 360.0 for x in b[:i]]
        chosen = [order[0]]
        for x in order[1:]:
            if x - chosen[-1] >= min_separation_deg - 1e-9 and chosen[0] + 360.0 - x >= min_separation_deg - 1e-9:
                chosen.append(x)
        best = max(best, len(chosen))
    return best


# ------------------------------------------------------------------------------------ orbits, surveys


def swept_angle_deg(true_positions_ne_m: ArrayLike, centre_ne_m: ArrayLike) -> float:
    """The absolute total signed angle [deg] swept around ``centre_ne_m`` by a track (N, 2) (or (N, 3):
    the first two columns): the bearing from the centre, unwrapped, last minus first. A track that goes
    back and forth sweeps only the net angle; two full circles sweep 720.

    Consecutive points must be less than 180 deg apart as seen from the centre (any sampled track)."""
    p = np.asarray(true_positions_ne_m, dtype=float)
    if p.ndim != 2 or p.shape[1] < 2:
        raise ConfigError("true_positions_ne_m", f"must be (N, 2), got shape {p.shape}")
    if len(p) < 2:
        return 0.0
    c = np.asarray(centre_ne_m, dtype=float).reshape(-1)[:2]
    theta = np.unwrap(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))
    return float(abs(math.degrees(float(theta[-1] - theta[0]))))


@dataclass(frozen=True)
class SurveyArea:
    """A rectangle on the seabed: centre (north, east) [m], ``length_m`` along ``yaw_rad`` (clockwise
    from north), ``width_m`` across it."""

    centre_ne_m: tuple[float, float]
    width_m: float
    length_m: float
    yaw_rad: float = 0.0

    def __post_init__(self) -> None:
        for name in ("width_m", "length_m"):
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"area.{name}", f"must be > 0, got {getattr(self, name)!r}")

    def cell_centres_ne_m(self, cell_m: float) -> FloatArray:
        """Centres (M, 2) of the area's square cells of side about ``cell_m`` (a whole number per side)."""
        n_len = max(1, round(self.length_m / cell_m))
        n_wid = max(1, round(self.width_m / cell_m))
        a = ((np.arange(n_len) + 0.5) / n_len - 0.5) * self.length_m
        c = ((np.arange(n_wid) + 0.5) / n_wid - 0.5) * self.width_m
        aa, cc = np.meshgrid(a, c, indexing="ij")
        cy, sy = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        n = self.centre_ne_m[0] + aa.ravel() * cy - cc.ravel() * sy
        e = self.centre_ne_m[1] + aa.ravel() * sy + cc.ravel() * cy
        return np.column_stack([n, e])


def _resample_track(p_ne: FloatArray, radius_m: FloatArray, step_m: float) -> tuple[FloatArray, FloatArray]:
    """The polyline and its per-point radius resampled every ``step_m`` of horizontal arc length."""
    if len(p_ne) < 2:
        return p_ne, radius_m
    seg = np.linalg.norm(np.diff(p_ne, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0.0:
        return p_ne[:1], radius_m[:1]
    t = np.linspace(0.0, s[-1], max(2, math.ceil(s[-1] / step_m) + 1))
    out = np.column_stack([np.interp(t, s, p_ne[:, 0]), np.interp(t, s, p_ne[:, 1])])
    return out, np.interp(t, s, radius_m)


def survey_coverage(true_positions_ned_m: ArrayLike, area: SurveyArea, swath: SurveySwath | None = None, *,
                    true_altitudes_m: ArrayLike | None = None, world: World | None = None,
                    cell_m: float = 2.0) -> float:
    """Fraction in [0, 1] of ``area``'s cells (side ``cell_m``) whose centre lies within half a swath of
    the true track.

    The swath at each true position is ``swath.width_m(true altitude)``; the track is resampled every
    ``cell_m / 2`` along its length (the half-swath interpolated) and each sample covers a disc of that
    radius: the footprint of a downward-looking sensor swept along the track.

    Parameters
    ----------
    true_positions_ned_m : array_like (N, 3)
        The true track.
    area : SurveyArea
        The area to cover.
    swath : SurveySwath or None
        The sensor's footprint model (None: the default :class:`SurveySwath`).
    true_altitudes_m : array_like (N,) or None
        True altitude above the seabed at each position; None computes it from ``world``'s bathymetry
        (outside the map: no footprint).
    world : World or None
        The true world, needed when ``true_altitudes_m`` is None.
    cell_m : float
        Cell size [m].
    """
    sw = swath if swath is not None else SurveySwath()
    p = np.asarray(true_positions_ned_m, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ConfigError("true_positions_ned_m", f"must be (N, 3), got shape {p.shape}")
    if not cell_m > 0.0:
        raise ConfigError("cell_m", f"must be > 0, got {cell_m!r}")
    if true_altitudes_m is not None:
        alt = np.asarray(true_altitudes_m, dtype=float).reshape(-1)
        if alt.shape[0] != p.shape[0]:
            raise ConfigError("true_altitudes_m", f"needs one altitude per position ({p.shape[0]}), got {alt.shape[0]}")
    elif world is not None:
        alt = world.bathymetry.seabed_depth_at(p[:, 0], p[:, 1], outside="nan") - p[:, 2]
    else:
        raise ConfigError("true_altitudes_m", "give the true altitudes or the world to compute them")
    cells = area.cell_centres_ne_m(cell_m)
    if len(p) == 0:
        return 0.0
    track, radius = _resample_track(p[:, :2], 0.5 * sw.width_m(alt), 0.5 * cell_m)
    keep = radius > 0.0
    if not keep.any():
        return 0.0
    tree = cKDTree(cells)
    covered = np.zeros(len(cells), dtype=bool)
    for idx in tree.query_ball_point(track[keep], r=radius[keep]):
        covered[idx] = True
    return float(covered.mean())


def verify_survey(coverage: float, min_coverage: float = 0.9) -> Verdict:
    """A survey is verified when its true ``coverage`` (from :func:`survey_coverage`) reaches ``min_coverage``."""
    ok = coverage >= min_coverage
    reason = (f"the track covered {100 * coverage:.0f}% of the area" if ok else
              f"the track covered only {100 * coverage:.0f}% of the area (at least {100 * min_coverage:.0f}% needed)")
    return Verdict(bool(ok), reason, {"coverage": float(coverage), "min_coverage": float(min_coverage)})


def verify_orbits(true_positions_ne_m: ArrayLike, centre_ne_m: ArrayLike, turns: float,
                  tolerance_deg: float = 10.0) -> Verdict:
    """Orbits are verified when the true track swept at least ``turns * 360 - tolerance_deg`` around
    the centre."""
    swept = swept_angle_deg(true_positions_ne_m, centre_ne_m)
    need = 360.0 * float(turns) - float(tolerance_deg)
    ok = swept >= need
    reason = (f"{swept:.0f} deg flown around the centre" if ok else
              f"only {swept:.0f} deg flown around the centre ({360.0 * turns:.0f} deg asked)")
    return Verdict(bool(ok), reason, {"swept_deg": swept, "turns": float(turns), "needed_deg": need})
