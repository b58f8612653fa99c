"""The footprint of a downward-looking survey sensor (camera, multibeam or side-scan in a simple
model): the width of seabed it images across the track, as a function of the altitude.

The same model serves both sides of a survey: the executive sets the track spacing from the width at
its *estimated* altitude (DVL), the harness's evaluator scores the true coverage from the width at the
*true* altitude. Keeping one definition means that a survey planned with perfect navigation covers the
area by construction, and every shortfall the evaluator reports comes from the flight, not the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError
from oceanchat.core.frames import FloatArray


@dataclass(frozen=True)
class SurveySwath:
    """Across-track footprint of a downward-looking sensor with a fan of half-angle ``half_angle_deg``.

    ``width_m(altitude) = clip(2 * altitude * tan(half_angle), min_swath_m, max_swath_m)``: the chord
    of the fan on a flat seabed, at least ``min_swath_m`` (the sensor's own aperture and the
    along-track smear of a low pass) and at most ``max_swath_m`` (the range the sensor resolves: the
    fan's far beams lose the bottom beyond it). ``max_altitude_m`` (optional) is the altitude above
    which the sensor sees no bottom at all (a camera beyond its visibility range, a sonar beyond its
    range): the width is 0 there.

    Parameters
    ----------
    half_angle_deg : float
        Half the fan angle, degrees in (0, 90). The default 30 deg gives a swath of 1.15 x altitude.
    max_swath_m : float
        Upper clip [m], > 0.
    min_swath_m : float
        Lower clip [m], in [0, max_swath_m].
    max_altitude_m : float or None
        No footprint above this altitude [m] (None: no limit).
    """

    half_angle_deg: float = 30.0
    max_swath_m: float = 40.0
    min_swath_m: float = 2.0
    max_altitude_m: float | None = None

    def __post_init__(self) -> None:
        if not 0.0 < self.half_angle_deg < 90.0:
            raise ConfigError("swath.half_angle_deg", f"must be in (0, 90), got {self.half_angle_deg!r}")
        if not self.max_swath_m > 0.0:
            raise ConfigError("swath.max_swath_m", f"must be > 0, got {self.max_swath_m!r}")
        if not 0.0 <= self.min_swath_m <= self.max_swath_m:
            raise ConfigError("swath.min_swath_m", f"must be in [0, max_swath_m], got {self.min_swath_m!r}")
        if self.max_altitude_m is not None and not self.max_altitude_m > 0.0:
            raise ConfigError("swath.max_altitude_m", f"must be > 0 or None, got {self.max_altitude_m!r}")

    @property
    def half_angle_rad(self) -> float:
        return math.radians(self.half_angle_deg)

    def width_m(self, altitude_m: ArrayLike) -> FloatArray:
        """Swath width [m] at ``altitude_m`` (scalar or array; same shape; NaN altitude gives 0).

        Parameters
        ----------
        altitude_m : array_like
            Height of the sensor above the seabed [m]; <= 0 (on or below the bottom) gives 0.

        Returns
        -------
        numpy.ndarray
            The width, a 0-d array for a scalar input (``float(...)`` it).
        """
        h = np.asarray(altitude_m, dtype=float)
        w = np.clip(2.0 * h * math.tan(self.half_angle_rad), self.min_swath_m, self.max_swath_m)
        blind = ~(h > 0.0)  # NaN altitude: no bottom seen
        if self.max_altitude_m is not None:
            blind |= h > self.max_altitude_m
        return np.where(blind, 0.0, w)

    def track_spacing_m(self, altitude_m: float, overlap: float = 0.1) -> float:
        """Distance between parallel survey lines [m] for a fractional side ``overlap`` in [0, 1)."""
        if not 0.0 <= overlap < 1.0:
            raise ConfigError("overlap", f"must be in [0, 1), got {overlap!r}")
        return float(self.width_m(altitude_m)) * (1.0 - overlap)
