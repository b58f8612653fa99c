"""The vehicle's navigation estimate from its own sensors (dead reckoning), never from ground truth.

* yaw: the compass (10 Hz, 1 degree white noise by default), the last fresh reading held between samples;
* depth: the pressure depth sensor;
* north/east: the DVL bottom-track velocity (body frame, over ground) rotated by the compass yaw and
  integrated over the time since the previous DVL sample (5 Hz). Every ``current_sample_period_s`` a DVL
  sample (bottom track minus water track) is handed to the current estimate. Where bottom track is lost (altitude
  beyond the DVL's range) the water-track velocity plus the current estimated so far is used instead.

Dead reckoning drifts: the position error grows with distance travelled. The estimate carries a 1-sigma
bound ``sigma_m = sigma0 + drift_fraction * distance`` (default 0.5 % of the distance flown, a typical
figure for a DVL-aided AUV without an INS: e.g. Paull et al., "AUV navigation and localization: a
review", IEEE J. Oceanic Eng. 2014, quote 0.1-1 % of distance travelled for DVL dead reckoning), which
bounds the absolute position error. The mapper widens its wall hits by the *local* bound instead,
``sigma0 + drift_fraction * min(distance, local_window_m)``: the belief map is used to avoid walls near
the vehicle, and the error between where a wall was seen and where the vehicle is when it passes it is
the drift accumulated in between (a few hundred metres of flight), not since the start. Widening every
hit by the absolute bound (8.5 m after 1.6 km) filled a 70 m canyon with phantom wall late in a mission.

Aiding (:class:`DeadReckoning` with ``calibrate=True``): at each GPS fix the horizontal estimate is
reset to the fix, and once the vehicle has flown at least ``min_baseline_m`` since the fix (or the
launch position) it last calibrated from, the dead-reckoned displacement of that leg is compared with
the true one the two fixes give: the angle between them is the compass's heading error (its bias plus
the deviation at the headings flown) and their length ratio the DVL's scale-factor error. Both are
removed from the dead reckoning that follows. The absolute bound's drift rate starts at the datasheet
figure (:attr:`NavDatasheet.drift_fraction`) and, after calibrated legs, follows the larger of the drift rates
the last two fixes measured (never below the floor, never above the datasheet figure). That can
under-estimate: the compass deviation changes with the heading, so a leg flown on another heading drifts
more than the last two did (:attr:`NavDatasheet.residual_fraction` is that part of the datasheet figure).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from oceanchat.core.errors import check_range
from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import NavPose

FLOOR_DRIFT_FRACTION = 0.005
"""The drift rate of the bound for an ideal suite (and the floor for any): 0.5 % of the distance."""


@dataclass(frozen=True)
class NavDatasheet:
    """What the vehicle's specifications say of its navigation sensors (what its operator knows; not the
    errors drawn for a run): the compass's heading error (bias, its per-run spread and both deviation
    terms, root-sum-square) and the deviation alone (radians), the DVL's scale-factor error (with its
    velocity bias relative to 1.5 m/s), and the GPS's noise (m)."""

    heading_sigma_rad: float = 0.0
    deviation_rad: float = 0.0
    scale_sigma: float = 0.0
    gps_sigma_m: float = 1.5

    @classmethod
    def from_specs(cls, sensor_specs: Mapping[str, Any] | None) -> NavDatasheet:
        heading, deviation, scale, gps = 0.0, 0.0, 0.0, 1.5
        for spec in (sensor_specs or {}).values():
            kind = getattr(spec, "type", None)
            if kind == "CompassSensor":
                deviation = math.radians(math.hypot(spec.deviation_deg, spec.quadrantal_deviation_deg))
                heading = math.radians(math.sqrt(spec.bias_deg ** 2 + spec.bias_sigma_deg ** 2 + spec.deviation_deg ** 2
                                                 + spec.quadrantal_deviation_deg ** 2))
            elif kind == "DVLSensor":
                scale = math.hypot(spec.scale_factor_error, spec.scale_factor_sigma) + spec.velocity_bias_sigma_m_s / 1.5
            elif kind == "GPSSensor":
                gps = float(spec.sigma_m)
        return cls(heading, deviation, scale, gps)

    @property
    def drift_fraction(self) -> float:
        """The unaided drift rate (fraction of the distance flown): the heading error turns the track by
        ``sin`` of it, the scale error stretches it. Never below :data:`FLOOR_DRIFT_FRACTION`, that floor
        for a suite without error models."""
        return max(FLOOR_DRIFT_FRACTION, math.hypot(math.sin(self.heading_sigma_rad), self.scale_sigma))

    @property
    def residual_fraction(self) -> float:
        """The drift rate a heading calibration leaves: the deviation changes with the heading, so a
        correction learnt on one heading does not hold on another."""
        return max(FLOOR_DRIFT_FRACTION, math.sin(self.deviation_rad))


class DeadReckoning:
    """Dead-reckoning navigation (changing state). Start it from the position the operator gave.

    ``drift_fraction`` is the drift rate of the local bound the mapper uses; the absolute bound
    :attr:`sigma_m` grows at ``datasheet``'s drift rate (the same ``drift_fraction`` without one).
    ``calibrate``: learn the heading and scale errors from GPS fixes (see the module docstring)."""

    def __init__(
        self,
        start_position_ned_m: FloatArray,
        start_yaw_rad: float,
        *,
        drift_fraction: float = FLOOR_DRIFT_FRACTION,
        sigma0_m: float = 0.5,
        current_sample_period_s: float = 2.0,
        local_window_m: float = 200.0,
        calibrate: bool = False,
        min_baseline_m: float = 200.0,
        datasheet: NavDatasheet | None = None,
    ) -> None:
        self.position_ned_m = np.asarray(start_position_ned_m, dtype=float).copy()
        self.yaw_rad = float(start_yaw_rad)
        self.drift_fraction = check_range("drift_fraction", drift_fraction, 0.0, 1.0)
        self.datasheet = datasheet or NavDatasheet()
        self.datasheet_fraction = self.datasheet.drift_fraction if datasheet is not None else self.drift_fraction
        self.absolute_drift_fraction = self.datasheet_fraction
        self.sigma0_m = check_range("sigma0_m", sigma0_m, 0.0, 1e4, "m")
        self.distance_m = 0.0
        self._fix_at_m = 0.0  # odometer reading at the last GPS fix
        self.local_window_m = check_range("local_window_m", local_window_m, 0.0, 1e7, "m")
        self.altitude_m = math.nan
        self.velocity_ne_m_s = np.zeros(2)
        self._last_dvl_t: float | None = None
        self._last_current_t = -math.inf
        self.current_sample_period_s = check_range("current_sample_period_s", current_sample_period_s, 0.0, 3600.0, "s")
        self.last_fresh_s: dict[str, float] = {}
        # calibration from fixes: the corrections applied, and the raw (uncorrected) displacement since the
        # fix (or launch position) the next calibration compares with
        self.calibrate = bool(calibrate)
        self.min_baseline_m = check_range("min_baseline_m", min_baseline_m, 1.0, 1e7, "m")
        self.heading_correction_rad = 0.0
        self.speed_scale = 1.0
        self.calibrations = 0
        self.fixes = 0
        self._rates: list[float] = []
        self._ref_ne_m = self.position_ned_m[:2].copy()
        self._raw_since_ref_ne_m = np.zeros(2)

    @property
    def sigma_m(self) -> float:
        return self.sigma0_m + self.absolute_drift_fraction * (self.distance_m - self._fix_at_m)

    @property
    def local_sigma_m(self) -> float:
        """1-sigma error (m) relative to what was seen within the last ``local_window_m`` of flight."""
        return self.sigma0_m + self.drift_fraction * min(self.distance_m - self._fix_at_m, self.local_window_m)

    def gps_fix(self, observation: Any, sensor: str = "gps") -> FloatArray | None:
        """The GPS position (NED m) of ``observation`` when it holds a fresh fix, else None."""
        if sensor not in observation:
            return None
        r = observation[sensor]
        if not r.fresh or not bool(np.asarray(getattr(r, "fix", [1])).reshape(-1)[0]):
            return None
        return np.asarray(r.values, dtype=float).copy()

    def reset_to_fix(self, fix_ned_m: FloatArray) -> float:
        """Reset the horizontal estimate to a GPS fix; the drift accumulated so far is forgiven (the
        uncertainty restarts). With ``calibrate``, a leg of at least ``min_baseline_m`` since the last
        calibration also re-estimates the heading and scale corrections. Returns how far (m) the
        estimate was from the fix."""
        fix = np.asarray(fix_ned_m, dtype=float)
        err = float(np.hypot(*(self.position_ned_m[:2] - fix[:2])))
        flown = self.distance_m - self._fix_at_m
        if self.calibrate:
            if self.calibrations and flown > 0.0:
                # the drift rate the calibrated legs showed: the larger of the last two (one leg can be
                # lucky), inside [floor, datasheet]
                self._rates = [*self._rates[-1:], err / flown]
                self.absolute_drift_fraction = min(self.datasheet_fraction, max(FLOOR_DRIFT_FRACTION, *self._rates))
            raw = self._raw_since_ref_ne_m
            if float(np.hypot(raw[0], raw[1])) >= self.min_baseline_m:
                # NE as complex numbers (north real): a rotation by the heading error and a stretch by
                # the scale error take the raw displacement to the true one
                q = complex(fix[0] - self._ref_ne_m[0], fix[1] - self._ref_ne_m[1]) / complex(raw[0], raw[1])
                self.heading_correction_rad = math.atan2(q.imag, q.real)
                self.speed_scale = abs(q)
                self.calibrations += 1
                self._ref_ne_m = fix[:2].copy()
                self._raw_since_ref_ne_m = np.zeros(2)
        self.position_ned_m[:2] = fix[:2]
        self._fix_at_m = self.distance_m
        self.fixes += 1
        return err

    def pose(self) -> NavPose:
        """The pose handed to the mapper, with the local uncertainty (see the module docstring)."""
        return NavPose(self.position_ned_m.copy(), self.yaw_rad, self.local_sigma_m)

    def update(self, observation: Any, current: CurrentEstimate | None = None) -> None:
        """Take the fresh readings of ``observation``; ``current`` (if given) receives DVL current samples."""
        for name in observation:
            if observation[name].fresh:
                self.last_fresh_s[name] = float(observation[name].time_s)
        if "compass" in observation and observation["compass"].fresh:
            compass_yaw = float(observation["compass"].values[0])
            self.yaw_rad = (compass_yaw if not self.heading_correction_rad
                            else float(wrap_to_pi(compass_yaw + self.heading_correction_rad)))
        if "depth" in observation and observation["depth"].fresh:
            self.position_ned_m[2] = float(observation["depth"].values[0])
        if "dvl" in observation and observation["dvl"].fresh:
            d = observation["dvl"]
            t = float(d.time_s)
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            if bool(np.asarray(d.bottom_valid).reshape(-1)[0]):
                vb = np.asarray(d.values, dtype=float)
                v_ne = np.array([c * vb[0] - s * vb[1], s * vb[0] + c * vb[1]])
                if current is not None and t - self._last_current_t >= self.current_sample_period_s:
                    self._last_current_t = t
                    current.add_dvl(self.position_ned_m[:2], vb, np.asarray(d.water_track_m_s), self.yaw_rad)
            else:
                vw = np.asarray(d.water_track_m_s, dtype=float)
                v_ne = np.array([c * vw[0] - s * vw[1], s * vw[0] + c * vw[1]])
                if current is not None:
                    v_ne = v_ne + current.velocity_ne_m_s(self.position_ned_m[None, :2])[0]
            if self.speed_scale != 1.0:
                v_ne = v_ne * self.speed_scale
            if self._last_dvl_t is not None:
                dt = max(0.0, t - self._last_dvl_t)
                if self.calibrate:
                    # the same step as the sensors saw it: undo the corrections (rotation and stretch)
                    back = complex(v_ne[0], v_ne[1]) / (self.speed_scale * complex(
                        math.cos(self.heading_correction_rad), math.sin(self.heading_correction_rad)))
                    self._raw_since_ref_ne_m += np.array([back.real, back.imag]) * dt
                step = v_ne * dt
                self.position_ned_m[:2] += step
                self.distance_m += float(np.hypot(step[0], step[1]))
            self._last_dvl_t = t
            self.velocity_ne_m_s = v_ne
            alt = float(np.asarray(d.altitude_m).reshape(-1)[0])
            self.altitude_m = alt if alt >= 0 else math.nan
