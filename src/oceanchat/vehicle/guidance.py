"""Line-of-sight (LOS) waypoint guidance: :class:`LOSGuidance`.

Lookahead-based LOS (Fossen 2021, §12.x): for the path segment from p_{k-1} to p_k with path angle
``pi_p = atan2(dE, dN)``, along-track ``s`` and cross-track ``e`` (positive to starboard of the
path), the desired heading is ``chi_d = pi_p - atan(e / Delta)`` with lookahead ``Delta``. The
desired depth is interpolated linearly between the waypoint depths along the track.

Switching: the target advances to the next waypoint when the vehicle is within the acceptance
radius (horizontal distance) **or** when the along-track coordinate passes the end of the segment
(``s >= segment length``). The second rule is what prevents orbiting a waypoint that the vehicle,
with its minimum turning radius, cannot hit. The first segment starts at the position given in the
first :meth:`LOSGuidance.update` call. Once done, ``update`` keeps returning the path angle of the
last segment flown and the last waypoint's depth, with ``done = True``.

Positions are NED metres (depth = down); headings radians clockwise from north.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray


class LOSGuidance:
    """LOS guidance along a sequence of NED waypoints ``(N, 3)``."""

    def __init__(self, waypoints_ned_m: ArrayLike, lookahead_m: float = 8.0, acceptance_radius_m: float = 3.0) -> None:
        wp = np.asarray(waypoints_ned_m, dtype=np.float64)
        if wp.ndim != 2 or wp.shape[1] != 3 or wp.shape[0] < 1:
            raise ConfigError("waypoints_ned_m", f"must be an (N, 3) array with N >= 1, got shape {wp.shape}")
        if not np.all(np.isfinite(wp)):
            raise ConfigError("waypoints_ned_m", "all waypoint coordinates must be finite")
        self.waypoints_ned_m: FloatArray = wp
        self.waypoints_ned_m.setflags(write=False)
        # the same coordinates as Python floats: update() does scalar arithmetic on them (the same
        # IEEE operations as on numpy float64 scalars, without their per-element overhead)
        self._wp: tuple[tuple[float, float, float], ...] = tuple(
            (float(n), float(e), float(d)) for n, e, d in wp.tolist()
        )
        self.lookahead_m = check_range("lookahead_m", lookahead_m, 0.1, 1e4, "m")
        self.acceptance_radius_m = check_range("acceptance_radius_m", acceptance_radius_m, 0.0, 1e4, "m")
        self.reset()

    def reset(self) -> None:
        """Restart from the first waypoint; the next update() position becomes the start of the path."""
        self._index = 0
        self._start: FloatArray | None = None
        self._start_f: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._done = False
        self._path_angle_rad = 0.0

    @property
    def target_index(self) -> int:
        """Index of the waypoint currently steered to (``len(waypoints)`` once done)."""
        return self._index

    @property
    def done(self) -> bool:
        return self._done

    def _segment_start(self) -> FloatArray:
        if self._index == 0:
            assert self._start is not None
            return self._start
        return self.waypoints_ned_m[self._index - 1]

    def cross_track_error_m(self, position_ned_m: ArrayLike) -> float:
        """Signed horizontal cross-track error (m, positive to starboard of the active segment)."""
        pos = np.asarray(position_ned_m, dtype=np.float64)
        if self._start is None or self._done:
            return 0.0
        a = self._segment_start()
        b = self.waypoints_ned_m[self._index]
        ang = math.atan2(b[1] - a[1], b[0] - a[0])
        return -(pos[0] - a[0]) * math.sin(ang) + (pos[1] - a[1]) * math.cos(ang)

    def update(self, position_ned_m: ArrayLike) -> tuple[float, float, bool]:
        """Desired ``(heading_rad, depth_m, done)`` for the vehicle at ``position_ned_m``."""
        if type(position_ned_m) is np.ndarray and position_ned_m.dtype == np.float64:
            pos = position_ned_m
        else:
            pos = np.asarray(position_ned_m, dtype=np.float64)
        if pos.shape != (3,):
            raise ConfigError("position_ned_m", f"must be a finite 3-vector (north, east, down), got {pos!r}")
        pn, pe, pd = pos.tolist()
        if not (math.isfinite(pn) and math.isfinite(pe) and math.isfinite(pd)):
            raise ConfigError("position_ned_m", f"must be a finite 3-vector (north, east, down), got {pos!r}")
        if self._start is None:
            self._start = pos.copy()
            self._start_f = (pn, pe, pd)
        wps = self._wp
        n_wp = len(wps)
        while not self._done:
            a = self._start_f if self._index == 0 else wps[self._index - 1]
            b = wps[self._index]
            dn, de = b[0] - a[0], b[1] - a[1]
            seg_len = math.hypot(dn, de)
            dist = math.hypot(b[0] - pn, b[1] - pe)
            along = ((pn - a[0]) * dn + (pe - a[1]) * de) / seg_len if seg_len > 1e-9 else 0.0
            if dist <= self.acceptance_radius_m or along >= seg_len:
                self._index += 1
                if self._index >= n_wp:
                    self._done = True
                continue
            ang = math.atan2(de, dn)
            self._path_angle_rad = ang
            e = -(pn - a[0]) * math.sin(ang) + (pe - a[1]) * math.cos(ang)
            heading = ang - math.atan(e / self.lookahead_m)
            frac = min(max(along / seg_len, 0.0), 1.0)
            depth = a[2] + frac * (b[2] - a[2])
            return (heading + math.pi) % (2.0 * math.pi) - math.pi, depth, False
        # done: hold the direction of the last segment flown and the last waypoint's depth
        return float(self._path_angle_rad), wps[-1][2], True
