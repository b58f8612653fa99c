"""Estimate the ocean current from the DVL along the path (the paper's "Lagrangian data stream").

The DVL measures the vehicle's velocity over ground (bottom track) and relative to the water (water
track), both in the body frame. Their difference is the current at the vehicle, which the heading from
the compass turns into north/east components. Samples are kept with where they were taken, and the
field is estimated anywhere by kernel regression (Nadaraya–Watson, Gaussian kernel of
``length_scale_m``) shrunk toward the mean of all samples where data are sparse, so that the motion
planner can price a path by the current it will meet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from oceanchat.core.errors import check_range
from oceanchat.core.frames import FloatArray


def current_from_dvl(
    bottom_track_body_m_s: np.ndarray, water_track_body_m_s: np.ndarray, yaw_rad: float
) -> FloatArray:
    """North/east current (m/s) from one DVL sample: over-ground minus through-water, rotated by yaw."""
    c_body = np.asarray(bottom_track_body_m_s, float)[:2] - np.asarray(water_track_body_m_s, float)[:2]
    cy, sy = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([cy * c_body[0] - sy * c_body[1], sy * c_body[0] + cy * c_body[1]])


#: A sample whose kernel exponent exceeds this is skipped: its weight, below e^-40 ~ 4e-18, is lost
#: against the prior's pseudo-weight in the last bit of a double.
_FAR_EXPONENT = 40.0


@numba.njit(cache=True)
def _kernel_regression(
    points: np.ndarray, pos: np.ndarray, vel: np.ndarray, inv_two_l2: float, prior_w: float, mean: np.ndarray
) -> np.ndarray:
    """Nadaraya-Watson with a Gaussian kernel, shrunk toward ``mean`` by ``prior_w`` pseudo-samples: for
    every point, (sum w v + prior_w mean) / (sum w + prior_w), w = exp(-|p - s|^2 / (2 l^2))."""
    out = np.empty((points.shape[0], 2))
    for i in range(points.shape[0]):
        px = points[i, 0]
        py = points[i, 1]
        wsum = 0.0
        a0 = 0.0
        a1 = 0.0
        for k in range(pos.shape[0]):
            dx = px - pos[k, 0]
            dy = py - pos[k, 1]
            x = (dx * dx + dy * dy) * inv_two_l2
            if x > _FAR_EXPONENT:
                continue
            w = math.exp(-x)
            wsum += w
            a0 += w * vel[k, 0]
            a1 += w * vel[k, 1]
        out[i, 0] = (a0 + prior_w * mean[0]) / (wsum + prior_w)
        out[i, 1] = (a1 + prior_w * mean[1]) / (wsum + prior_w)
    return out


@dataclass
class CurrentEstimate:
    """A spatial estimate of the horizontal current from point samples (changing state)."""

    length_scale_m: float = 150.0
    prior_weight: float = 0.5  # pseudo-samples pulling sparse regions toward the overall mean
    max_samples: int = 5000

    def __post_init__(self) -> None:
        check_range("length_scale_m", self.length_scale_m, 1.0, 1e6, "m")
        check_range("prior_weight", self.prior_weight, 0.0, None)
        # samples in arrival order, rows [0, _n) of growing buffers (one (N, 2) array each, not a list of
        # small arrays to stack on every query)
        self._n = 0
        self._pos = np.empty((16, 2))
        self._vel = np.empty((16, 2))

    @property
    def n_samples(self) -> int:
        return self._n

    def add(self, position_ne_m: np.ndarray, current_ne_m_s: np.ndarray) -> None:
        v = np.asarray(current_ne_m_s, float)[:2]
        if not np.all(np.isfinite(v)):
            return
        if self._n == len(self._pos):
            grow = max(16, 2 * self._n)
            self._pos = np.concatenate([self._pos, np.empty((grow, 2))])
            self._vel = np.concatenate([self._vel, np.empty((grow, 2))])
        self._pos[self._n] = np.asarray(position_ne_m, float)[:2]
        self._vel[self._n] = v
        self._n += 1
        if self._n > self.max_samples:  # keep the newest
            drop = self._n - self.max_samples
            self._pos[: self.max_samples] = self._pos[drop : self._n].copy()
            self._vel[: self.max_samples] = self._vel[drop : self._n].copy()
            self._n = self.max_samples

    def add_dvl(
        self,
        position_ne_m: np.ndarray,
        bottom_track_body_m_s: np.ndarray,
        water_track_body_m_s: np.ndarray,
        yaw_rad: float,
    ) -> None:
        self.add(position_ne_m, current_from_dvl(bottom_track_body_m_s, water_track_body_m_s, yaw_rad))

    def mean_ne_m_s(self) -> FloatArray:
        if not self._n:
            return np.zeros(2)
        return np.mean(self._vel[: self._n], axis=0)

    def velocity_ne_m_s(self, points_ne_m: np.ndarray) -> FloatArray:
        """Estimated current (N, 2) at points (N, 2); zeros before any sample."""
        p = np.atleast_2d(np.asarray(points_ne_m, float))[:, :2]
        if not self._n:
            return np.zeros((len(p), 2))
        v = self._vel[: self._n]
        return _kernel_regression(
            np.ascontiguousarray(p), self._pos[: self._n], v, 0.5 / self.length_scale_m**2,
            float(self.prior_weight), v.mean(axis=0),
        )
