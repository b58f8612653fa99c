"""Turning sensor readings into occupancy-grid updates: :class:`BeliefMapper`.

The mapper keeps the vehicle's belief of the horizontal slice at the operating depth (an
:class:`~oceanchat.perception.occupancy.OccupancyGrid`). It uses only what the vehicle itself knows:

* its **navigation estimate** (:class:`NavPose`: dead-reckoned north/east, depth sensor, compass yaw,
  and a position uncertainty ``sigma_m`` that widens the hits), never the true pose;
* the **static geometry of its own sensors** (beam azimuths/elevations and camera intrinsics from the
  sensor configuration, in the body frame);
* the fresh readings of the laser range finders and the depth camera.

Range beams: every fresh horizontal beam (|elevation| below ``max_beam_elevation_rad``; the paper's
``down`` beam only gives altitude) is cast from the navigation position along the body direction
rotated by the compass yaw (the vehicle is assumed level: pitch and roll are small at constant depth,
a 3 degree pitch moves a 50 m beam end 2.6 m vertically, inside the slice). A reading of -1 on a valid
beam means free water out to the beam's maximum range; a beam marked invalid (dropout) is ignored.

Depth images: pixels are back-projected with the camera's pinhole geometry (z-depth divided by the
cosine to the optical axis gives the slant range). A pixel whose hit lies in the depth slice
(± ``slice_half_thickness_m``) marks an occupied cell; the part of every pixel ray that runs inside the
slice before its end (hit or maximum range) is free water. Only rows within ``camera_row_band_rad`` of
the horizon and every ``camera_column_stride``-th column are used (the others leave the slice within a
few metres): a 64x48 image gives a few hundred rays.

The water around the vehicle is free (it is there): a disc of ``self_free_radius_m`` around the
navigation position is cleared of *unknown* (never of cells believed occupied), so that a pessimistic
planner (unknown = obstacle) can start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.perception.occupancy import GridSpec, InverseSensorModel, OccupancyGrid, hit_kernel


@numba.njit(cache=True)
def _integrate_beams(
    log_odds: np.ndarray,
    i_off: int,
    j_off: int,
    nx: int,
    ny: int,
    n0: float,
    e0: float,
    res: float,
    origin: np.ndarray,
    dirs: np.ndarray,
    ranges: np.ndarray,
    hit: np.ndarray,
    lo_free: float,
    lo_occ: float,
    offs: np.ndarray,
    weights: np.ndarray,
    clamp: float,
) -> tuple[int, int]:  # pragma: no cover - compiled
    """The inverse sensor model of :meth:`OccupancyGrid.update_beams` as one compiled pass: each beam
    adds ``lo_free`` once to every cell it crosses (sampled every half cell, up to one cell short of a
    hit) and ``lo_occ * weight`` to the cells around its end point when it hit. ``log_odds`` is the box
    of the grid from row ``i_off`` and column ``j_off`` (the grid is ``nx`` x ``ny`` cells); a cell of the
    grid outside the box is not written and counted in the second result (the caller's box was short)."""
    wx, wy = log_odds.shape
    missed = 0
    step = 0.5 * res
    touched = 0
    for b in range(dirs.shape[0]):
        r = ranges[b]
        if not (r >= 0.0):
            continue
        dn, de = dirs[b, 0], dirs[b, 1]
        free_len = r - res if hit[b] else r
        if free_len < 0.0:
            free_len = 0.0
        k = int(np.ceil(free_len / step))
        last_i, last_j = -(1 << 30), -(1 << 30)
        for s in range(k):
            t = (s + 0.5) * step
            if t > free_len:
                t = free_len
            i = int(np.floor((origin[0] + dn * t - n0) / res))
            j = int(np.floor((origin[1] + de * t - e0) / res))
            if i == last_i and j == last_j:
                continue
            last_i, last_j = i, j
            if 0 <= i < nx and 0 <= j < ny:
                a, c = i - i_off, j - j_off
                if not (0 <= a < wx and 0 <= c < wy):
                    missed += 1
                    continue
                v = log_odds[a, c] + lo_free
                log_odds[a, c] = v if v > -clamp else -clamp
                touched += 1
        if hit[b]:
            ci = int(np.floor((origin[0] + dn * r - n0) / res))
            cj = int(np.floor((origin[1] + de * r - e0) / res))
            for q in range(offs.shape[0]):
                i = ci + offs[q, 0]
                j = cj + offs[q, 1]
                if 0 <= i < nx and 0 <= j < ny:
                    a, c = i - i_off, j - j_off
                    if not (0 <= a < wx and 0 <= c < wy):
                        missed += 1
                        continue
                    v = log_odds[a, c] + lo_occ * weights[q]
                    log_odds[a, c] = v if v < clamp else clamp
                    touched += 1
    return touched, missed


@dataclass(frozen=True)
class NavPose:
    """The vehicle's own estimate of where it is: NED position (m), yaw (rad, clockwise from north),
    and a 1-sigma horizontal position uncertainty (m)."""

    position_ned_m: FloatArray
    yaw_rad: float
    sigma_m: float = 0.0

    @property
    def pose_ne_psi(self) -> FloatArray:
        """(north_m, east_m, yaw_rad), the pose a motion planner starts from."""
        return np.array([float(self.position_ned_m[0]), float(self.position_ned_m[1]), float(self.yaw_rad)])


def _rot_z(psi: float) -> FloatArray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class BeamView:
    """The horizontal range-finder beams of one reading (the beams the mapper integrates, in the
    sensor's beam order), seen from a navigation pose. This is what the executive may read of the
    lasers: no ground truth, only the reading, the sensor's static geometry and the vehicle's estimate.

    ``dirs_body`` (K, 3): unit beam directions in the body frame. ``dirs_ne`` (K, 2): their north and
    east components rotated by the compass yaw (the vehicle taken level), so ``dirs_ne * range`` is the
    horizontal offset of a point at that range along the beam (shorter than the range by the cosine of
    the beam's elevation). ``values_m`` (K,): the reading, metres along the beam, -1 for no hit or a
    dropout. ``max_range_m`` (K,): each beam's maximum range. ``hit`` (K,): the beam hit something
    within range (valid and not -1). ``origin_ne_m`` (2,): the navigation position the beams start
    from (the sensor's mount offset, centimetres, is neglected here). ``fresh``: the reading was taken
    this control step. With no range finder (or none in the observation) K is 0."""

    dirs_body: FloatArray
    dirs_ne: FloatArray
    values_m: FloatArray
    max_range_m: FloatArray
    hit: np.ndarray
    origin_ne_m: FloatArray
    fresh: bool

    def __len__(self) -> int:
        return len(self.hit)

    @property
    def lengths_m(self) -> FloatArray:
        """Range along each beam to its end: the hit, or the maximum range when it saw free water."""
        return np.where(self.hit, self.values_m, self.max_range_m)

    def hit_points_ne(self) -> FloatArray:
        """The hits in the navigation frame (H, 2), north/east metres."""
        return self.origin_ne_m[None, :] + self.dirs_ne[self.hit] * self.values_m[self.hit, None]

    def segments_ne(self) -> FloatArray:
        """Every beam as a segment (K, 2, 2) from ``origin_ne_m`` to its end (hit or maximum range)."""
        p0 = np.repeat(self.origin_ne_m[None, :], len(self.hit), axis=0)
        return np.stack([p0, p0 + self.dirs_ne * self.lengths_m[:, None]], axis=1)

    def azimuths_body_rad(self) -> list[float]:
        """Each beam's azimuth in the body frame (rad, clockwise from the bow), ``math.atan2`` of its
        body direction; add the yaw for a heading."""
        return [math.atan2(float(d[1]), float(d[0])) for d in self.dirs_body]


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class MapperStats:
    """Counters of what has been integrated (for logs and tests)."""

    range_updates: int
    camera_updates: int
    hits_in_slice: int


class BeliefMapper:
    """Integrates fresh range-finder beams and depth images into an occupancy grid of the depth slice.

    Parameters
    ----------
    spec:
        The grid (the mission area known from the scene summary: entry, exit plus a margin).
    operating_depth_m:
        Depth of the horizontal slice (m, positive down).
    sensor_config:
        The vehicle's sensor configuration (as for :class:`oceanchat.sensors.SensorSuite`; None: the
        default suite). Only static geometry is read from it (beam directions, camera intrinsics).
    range_sensor / camera_sensor:
        Names of the range finder and depth camera in the observation (``"range"``, ``"depth_camera"``).
    """

    def __init__(
        self,
        spec: GridSpec,
        operating_depth_m: float,
        *,
        sensor_config: Mapping[str, Any] | None = None,
        range_sensor: str = "range",
        camera_sensor: str = "depth_camera",
        slice_half_thickness_m: float = 3.0,
        max_beam_elevation_rad: float = math.radians(20.0),
        camera_row_band_rad: float = math.radians(8.0),
        camera_column_stride: int = 2,
        self_free_radius_m: float = 6.0,
        model: InverseSensorModel | None = None,
    ) -> None:
        from oceanchat.sensors.base import Mount, unit_direction
        from oceanchat.sensors.cameras import CameraGeometry
        from oceanchat.sensors.config import DepthCameraSpec, RangeFinderSpec, parse_suite_config

        self.operating_depth_m = check_range("operating_depth_m", operating_depth_m, 0.0, 11000.0, "m")
        self.slice_half_thickness_m = check_range("slice_half_thickness_m", slice_half_thickness_m, 0.1, 100.0, "m")
        self.self_free_radius_m = check_range("self_free_radius_m", self_free_radius_m, 0.0, 100.0, "m")
        self.laser_depth_slack_m = 3.0
        """The lasers map the slice while the vehicle is within its half thickness plus this of it."""
        check_range("camera_column_stride", camera_column_stride, 1, 64)
        self.grid = OccupancyGrid(spec, model)
        self.range_sensor = range_sensor
        self.camera_sensor = camera_sensor
        specs = parse_suite_config(sensor_config)
        # --- range finder geometry (body frame)
        self._beam_dirs_body: FloatArray | None = None
        self._beam_use: np.ndarray | None = None
        self._beam_mount: FloatArray = np.zeros(3)
        self._beam_dirs_used: FloatArray = _frozen(np.zeros((0, 3)))  # the horizontal beams (K, 3)
        self._beam_index: np.ndarray = _frozen(np.zeros(0, dtype=np.int64))  # their indices in the reading
        rs = specs.get(range_sensor)
        if rs is not None:
            if not isinstance(rs, RangeFinderSpec):
                raise ConfigError(f"sensors.{range_sensor}.type", "must be a RangeFinderSensor for the mapper")
            beams = rs.beam_list()
            az = np.radians([b.azimuth_deg for b in beams])
            el = np.radians([b.elevation_deg for b in beams])
            mount = Mount.from_spec(rs.position_body_m, rs.orientation_deg)
            d = unit_direction(az, el) @ mount.sensor_to_body.T
            self._beam_dirs_body = d
            self._beam_use = np.abs(np.arcsin(np.clip(d[:, 2], -1.0, 1.0))) <= max_beam_elevation_rad
            self._beam_mount = np.asarray(mount.position_body_m, dtype=float)
            self._beam_dirs_used = _frozen(d[self._beam_use])
            self._beam_index = _frozen(np.flatnonzero(self._beam_use))
        # --- depth camera geometry (body frame)
        self._cam_dirs_body: FloatArray | None = None
        self._cam_axis_cos: FloatArray | None = None
        self._cam_index: np.ndarray | None = None
        self._cam_mount: FloatArray = np.zeros(3)
        self._cam_max_range_m = 0.0
        cs = specs.get(camera_sensor)
        if cs is not None:
            if not isinstance(cs, DepthCameraSpec):
                raise ConfigError(f"sensors.{camera_sensor}.type", "must be a DepthCamera for the mapper")
            geom = CameraGeometry.from_spec(cs)
            w, h = geom.width_px, geom.height_px
            _ii, jj = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
            elev = np.arcsin(np.clip(geom.directions_body[:, 2], -1.0, 1.0)).reshape(h, w)
            keep = (np.abs(elev) <= camera_row_band_rad) & (jj % camera_column_stride == 0)
            self._cam_index = np.flatnonzero(keep.ravel())
            self._cam_dirs_body = geom.directions_body[self._cam_index]
            self._cam_axis_cos = geom.axis_cos[self._cam_index]
            self._cam_mount = np.asarray(geom.mount.position_body_m, dtype=float)
            self._cam_max_range_m = float(cs.max_range_m)
        self._kernels: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._centres: tuple[GridSpec, FloatArray, FloatArray] | None = None
        self._range_updates = 0
        self._camera_updates = 0
        self._hits = 0

    @staticmethod
    def area_spec(
        entry_ne_m: FloatArray, exit_ne_m: FloatArray, margin_m: float = 300.0, resolution_m: float = 2.0
    ) -> GridSpec:
        """The grid covering the mission area from the scene summary: the box around entry and exit
        grown by ``margin_m`` on every side (m)."""
        check_range("margin_m", margin_m, 0.0, 1e5, "m")
        a = np.asarray(entry_ne_m, dtype=float)[:2]
        b = np.asarray(exit_ne_m, dtype=float)[:2]
        lo = np.minimum(a, b) - margin_m
        hi = np.maximum(a, b) + margin_m
        return GridSpec.covering(float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]), resolution_m)

    @property
    def stats(self) -> MapperStats:
        return MapperStats(self._range_updates, self._camera_updates, self._hits)

    # ------------------------------------------------------------------ reading the lasers
    @property
    def horizontal_beam_indices(self) -> np.ndarray:
        """Indices, in the range reading, of the horizontal beams the mapper uses (read-only)."""
        return self._beam_index

    def horizontal_beams(self, observation: Any, position_ne_m: FloatArray, yaw_rad: float) -> BeamView:
        """The horizontal beams of the latest range reading in ``observation`` (fresh or not), seen from
        the navigation position ``position_ne_m`` (north, east; a longer NED vector is cut to its first
        two) and compass yaw ``yaw_rad``. Empty when there is no range finder or no reading."""
        origin = np.asarray(position_ne_m, dtype=float)[:2]
        d = self._beam_dirs_used
        if observation is None or self._beam_dirs_body is None or self.range_sensor not in observation:
            z = np.zeros(0)
            return BeamView(d[:0], np.zeros((0, 2)), z, z, np.zeros(0, bool), origin, False)
        r = observation[self.range_sensor]
        idx = self._beam_index
        vals = np.asarray(r.values, dtype=float)
        hit = (np.asarray(r.valid, dtype=bool) & (vals >= 0))[idx]
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        d_ne = np.column_stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]])
        max_r = np.broadcast_to(np.asarray(r.max_range_m, dtype=float), vals.shape)[idx]
        return BeamView(d, d_ne, vals[idx], max_r, hit, origin, bool(r.fresh))

    # ------------------------------------------------------------------ update
    def update(self, observation: Any, nav_pose: NavPose) -> int:
        """Integrate the fresh readings of ``observation`` seen from ``nav_pose``; returns the number of
        cells touched (0 when nothing was fresh)."""
        touched = 0
        rot = _rot_z(float(nav_pose.yaw_rad))
        pos = np.asarray(nav_pose.position_ned_m, dtype=float)
        sigma = float(nav_pose.sigma_m)
        if self._beam_dirs_body is not None and self.range_sensor in observation and abs(
                float(pos[2]) - self.operating_depth_m) <= self.slice_half_thickness_m + self.laser_depth_slack_m:
            # the lasers are horizontal: far above the slice (surfacing, diving) they see the walls at
            # another depth (a canyon's widen upwards) and would clear the slice's walls
            r = observation[self.range_sensor]
            if r.fresh:
                touched += self._update_range(r, pos, rot, sigma)
        if self._cam_dirs_body is not None and self.camera_sensor in observation:
            c = observation[self.camera_sensor]
            if c.fresh:
                touched += self._update_camera(c, pos, rot, sigma)
        if touched:
            touched += self._free_around(pos[:2])
        return touched

    def _box_around(self, centre_ne: FloatArray, radius_m: float) -> tuple[int, int, int, int]:
        """The box of cells (i0, i1, j0, j1, cut to the grid) holding every cell within ``radius_m`` of
        ``centre_ne``, with a cell to spare on each side."""
        spec = self.grid.spec
        res = spec.resolution_m
        return self.grid.clip_box(
            math.floor((centre_ne[0] - radius_m - spec.origin_ne_m[0]) / res) - 1,
            math.floor((centre_ne[0] + radius_m - spec.origin_ne_m[0]) / res) + 2,
            math.floor((centre_ne[1] - radius_m - spec.origin_ne_m[1]) / res) - 1,
            math.floor((centre_ne[1] + radius_m - spec.origin_ne_m[1]) / res) + 2,
        )

    def set_fence(self, area_ne_m: tuple[float, float, float, float], inset_m: float = 10.0) -> int:
        """Believe every cell outside the operating area (n_min, n_max, e_min, e_max), shrunk by
        ``inset_m``, occupied, for good: the operator's fence is a wall to every planner and every
        check, whatever the lasers see beyond it (the grid keeps it as a box, not as stored cells).
        Returns the number of fenced cells."""
        n0, n1, e0, e1 = (float(x) for x in area_ne_m)
        spec = self.grid.spec
        res = spec.resolution_m
        cn = spec.origin_ne_m[0] + (np.arange(spec.shape[0]) + 0.5) * res
        ce = spec.origin_ne_m[1] + (np.arange(spec.shape[1]) + 0.5) * res
        rows = np.flatnonzero((cn >= n0 + inset_m) & (cn <= n1 - inset_m))
        cols = np.flatnonzero((ce >= e0 + inset_m) & (ce <= e1 - inset_m))
        if len(rows) == 0 or len(cols) == 0:
            return self.grid.set_fence((0, 0, 0, 0))
        return self.grid.set_fence((int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1))

    def set_keep_out(self, discs_ne_m: Sequence[tuple[float, float, float]]) -> int:
        """Believe every cell within the horizontal discs (north, east, radius, metres) occupied, for good:
        the operator's no-go zones are walls to every planner and check, as the fence is. Replaces the
        discs set before; returns about how many cells they cover."""
        spec = self.grid.spec
        res = spec.resolution_m
        return self.grid.set_keep_out([((float(n) - spec.origin_ne_m[0]) / res, (float(e) - spec.origin_ne_m[1]) / res,
                                        float(r) / res) for n, e, r in discs_ne_m])

    def shift(self, offset_ne_m: FloatArray) -> tuple[int, int]:
        """Move everything believed by ``offset_ne_m`` (whole cells; the cells uncovered become unknown):
        after a navigation fix moves the estimate, the map seen from the old estimate moves with it (its
        recent part carries the same error the fix removed). The fence stays where it is. Returns the
        shift in cells (rows north, columns east)."""
        g = self.grid
        res = g.spec.resolution_m
        di, dj = (round(float(x) / res) for x in np.asarray(offset_ne_m, dtype=float)[:2])
        if di == 0 and dj == 0:
            return 0, 0
        g.shift_cells(di, dj)
        return di, dj

    def _update_range(self, reading: Any, pos: FloatArray, rot: FloatArray, sigma: float) -> int:
        assert self._beam_dirs_body is not None and self._beam_use is not None
        vals = np.asarray(reading.values, dtype=float)
        valid = np.asarray(reading.valid, dtype=bool)
        max_r = np.asarray(reading.max_range_m, dtype=float)
        # valid -> a hit at that range; -1 without dropout is reported valid=0 too, so tell them apart:
        # a value of -1 is "no hit" (free to max range) unless the sensor dropped out, which the reading
        # cannot distinguish from "no hit"; a dropout therefore counts as free water only if it is not
        # marked. We treat every -1 as free to the maximum range, as HoloOcean users do.
        hit = valid & (vals >= 0.0)
        use = self._beam_use.copy()
        if not use.any():
            return 0
        d_ned = self._beam_dirs_body[use] @ rot.T
        horiz = np.linalg.norm(d_ned[:, :2], axis=1)
        origin = pos + rot @ self._beam_mount
        ranges = np.where(hit[use], vals[use], max_r[use]) * horiz  # horizontal length
        self._range_updates += 1
        self._hits += int(hit[use].sum())
        return self._beams(origin[:2], d_ned[:, :2] / horiz[:, None], ranges, hit[use], sigma)

    def _update_camera(self, reading: Any, pos: FloatArray, rot: FloatArray, sigma: float) -> int:
        assert self._cam_dirs_body is not None and self._cam_axis_cos is not None
        assert self._cam_index is not None
        z = np.asarray(reading.values, dtype=float).reshape(-1)[self._cam_index]
        hit = z > 0.0
        slant = np.where(hit, z / self._cam_axis_cos, self._cam_max_range_m)
        d_ned = self._cam_dirs_body @ rot.T
        origin = pos + rot @ self._cam_mount
        dz = d_ned[:, 2]
        # length along the ray that stays inside the slice (the origin is inside it)
        top = self.operating_depth_m - self.slice_half_thickness_m
        bot = self.operating_depth_m + self.slice_half_thickness_m
        with np.errstate(divide="ignore", invalid="ignore"):
            t_exit = np.where(dz > 1e-9, (bot - origin[2]) / dz, np.where(dz < -1e-9, (top - origin[2]) / dz, np.inf))
        t_exit = np.maximum(t_exit, 0.0)
        end_z = origin[2] + slant * dz
        in_slice = hit & (np.abs(end_z - self.operating_depth_m) <= self.slice_half_thickness_m) & (slant <= t_exit)
        length = np.minimum(slant, t_exit)
        horiz = np.linalg.norm(d_ned[:, :2], axis=1)
        good = (length > 0.0) & (horiz > 1e-6)
        if not good.any():
            return 0
        self._camera_updates += 1
        self._hits += int(in_slice[good].sum())
        hl = length[good] * horiz[good]
        return self._beams(origin[:2], d_ned[good, :2] / horiz[good, None], hl, in_slice[good], sigma)

    def _beams(self, origin_ne: FloatArray, dirs_ne: FloatArray, ranges_m: FloatArray, hit: np.ndarray,
               sigma_m: float) -> int:
        """Integrate horizontal beams (unit directions, horizontal lengths in m) into the grid."""
        g = self.grid
        res = g.spec.resolution_m
        key = round(sigma_m / res * 4.0) / 4.0  # spread kernels on a quarter-cell lattice
        kern = self._kernels.get(key)
        if kern is None:
            kern = hit_kernel(key * res, res)
            self._kernels[key] = kern
        reach = ranges_m[np.isfinite(ranges_m) & (ranges_m >= 0.0)]
        if len(reach) == 0:
            return 0
        kern_rad = float(np.abs(kern[0]).max()) * res if len(kern[0]) else 0.0
        i0, i1, j0, j1 = self._box_around(origin_ne, float(reach.max()) + kern_rad + res)
        if i0 >= i1 or j0 >= j1:
            return 0
        block = g.window(i0, i1, j0, j1)  # the beams' reach, read once, updated, written back
        m = g.model
        nx, ny = g.spec.shape
        n, missed = _integrate_beams(
            block, i0, j0, nx, ny, float(g.spec.origin_ne_m[0]), float(g.spec.origin_ne_m[1]), float(res),
            np.ascontiguousarray(origin_ne, dtype=np.float64), np.ascontiguousarray(dirs_ne, dtype=np.float64),
            np.ascontiguousarray(ranges_m, dtype=np.float64), np.ascontiguousarray(hit, dtype=np.bool_),
            float(m.log_odds_free), float(m.log_odds_occupied), kern[0], kern[1], float(m.clamp),
        )
        if missed:  # pragma: no cover - the box holds every beam's reach by construction
            raise RuntimeError(f"{missed} beam cells fell outside the box {(i0, i1, j0, j1)} read for them")
        g.write_window(i0, j0, block)
        g.version += 1
        return int(n)

    def _cell_centres(self) -> tuple[FloatArray, FloatArray]:
        """North of every grid row's cell centres and east of every column's (as ``center_of``)."""
        spec = self.grid.spec
        if self._centres is None or self._centres[0] is not spec:
            n0, e0 = spec.origin_ne_m
            res = spec.resolution_m
            rows = n0 + (np.arange(spec.shape[0], dtype=float) + 0.5) * res
            cols = e0 + (np.arange(spec.shape[1], dtype=float) + 0.5) * res
            self._centres = (spec, rows, cols)
        return self._centres[1], self._centres[2]

    def _free_around(self, centre_ne: FloatArray) -> int:
        """Clear unknown cells within ``self_free_radius_m`` of the vehicle (the water it is in)."""
        rad = self.self_free_radius_m
        if rad <= 0.0:
            return 0
        g = self.grid
        res = g.spec.resolution_m
        k = math.ceil(rad / res)
        n0, e0 = g.spec.origin_ne_m
        ci = math.floor((float(centre_ne[0]) - n0) / res)  # = g.cell_of(centre_ne), for one point
        cj = math.floor((float(centre_ne[1]) - e0) / res)
        nx, ny = g.spec.shape
        i0, i1 = max(ci - k, 0), min(ci + k + 1, nx)
        j0, j1 = max(cj - k, 0), min(cj + k + 1, ny)
        if i0 >= i1 or j0 >= j1:
            return 0
        # cell centres (as OccupancyGrid.center_of computes them) relative to the vehicle, by row and
        # column: the disc test broadcasts them instead of building every (i, j) pair
        rows, cols = self._cell_centres()
        inside = np.hypot(rows[i0:i1, None] - centre_ne[0], cols[None, j0:j1] - centre_ne[1]) <= rad
        block = g.window(i0, i1, j0, j1)
        occ_lo = math.log(g.model.occupied_threshold / (1.0 - g.model.occupied_threshold))
        sel = inside & (block < occ_lo)
        block[sel] = np.minimum(block[sel], np.float32(g.model.log_odds_free * 3.0))
        g.write_window(i0, j0, block)
        g.version += 1
        return int(sel.sum())
