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
reset to the fix, and the leg flown since the previous fix (or the launch position) calibrates the
compass and the DVL. The compass reads ``true + e(heading)`` with ``e = b + a1 sin h + c1 cos h + a2 sin 2h
+ c2 cos 2h`` (a bias and the one- and two-cycle deviation, :class:`~oceanchat.sensors.navigation.Compass`),
and the DVL ``(1 + k)`` times the true speed. To first order the true displacement of a leg is
``S + k S - sum_i e(h_i) J d_i`` (``d_i`` the raw dead-reckoned steps on compass headings ``h_i``, ``S`` their
sum, ``J`` a quarter turn): linear in ``(k, b, a1, c1, a2, c2)``. Each leg between two fixes is one
two-dimensional measurement of them (the noise: both fixes' GPS error); a Bayesian least-squares fit over
every leg so far, with the prior the datasheet gives (:class:`NavDatasheet`: the spread of the bias, the
deviation amplitudes and the scale error; a vague one where the datasheet names none), gives the
corrections the dead reckoning then applies at each compass heading. A constant heading correction (one
angle per leg) cannot do this: the loiter circles a vehicle flies to surface and dive sweep every heading,
and over a circle the one-cycle deviation does not cancel (about ``pi r A`` of displacement per turn:
1.6 m for a 30 m circle and a 1 degree deviation); over a leg of a few hundred metres that tilted the
fitted angle by degrees. The bound's drift rate starts at the datasheet figure
(:attr:`NavDatasheet.drift_fraction`) and, for legs flown with the fit's corrections (however short their
net span: a survey's lanes go back and forth), follows the larger of the drift rates the last two fixes
measured (never below the floor, never above the datasheet figure).

Tilt (``tilt=True``, on for suites with error models): the DVL measures in the body frame, and a vehicle
climbing or diving at 10-20 degrees of pitch covers ``cos(pitch)`` of its body-axis speed horizontally. The
pitch and roll come from the IMU's accelerometer (the specific force, low-passed: gravity dominates it on
an AUV), and the horizontal velocity is the body velocity levelled by them. Without it the surfacing and
diving circles read about 1 % long. The v0 scenarios keep the yaw-only rotation (their published numbers
stay reproducible; their vehicles fly level but for the depth changes).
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
    bias_sigma_rad: float = 0.0
    """The compass bias alone (its fixed part and per-run spread, root-sum-square)."""
    deviation1_rad: float = 0.0
    """Amplitude of the one-cycle deviation."""
    deviation2_rad: float = 0.0
    """Amplitude of the two-cycle deviation."""

    @classmethod
    def from_specs(cls, sensor_specs: Mapping[str, Any] | None) -> NavDatasheet:
        heading, deviation, scale, gps = 0.0, 0.0, 0.0, 1.5
        bias = dev1 = dev2 = 0.0
        for spec in (sensor_specs or {}).values():
            kind = getattr(spec, "type", None)
            if kind == "CompassSensor":
                deviation = math.radians(math.hypot(spec.deviation_deg, spec.quadrantal_deviation_deg))
                heading = math.radians(math.sqrt(spec.bias_deg ** 2 + spec.bias_sigma_deg ** 2 + spec.deviation_deg ** 2
                                                 + spec.quadrantal_deviation_deg ** 2))
                bias = math.radians(math.hypot(spec.bias_deg, spec.bias_sigma_deg))
                dev1, dev2 = math.radians(spec.deviation_deg), math.radians(spec.quadrantal_deviation_deg)
            elif kind == "DVLSensor":
                scale = math.hypot(spec.scale_factor_error, spec.scale_factor_sigma) + spec.velocity_bias_sigma_m_s / 1.5
            elif kind == "GPSSensor":
                gps = float(spec.sigma_m)
        return cls(heading, deviation, scale, gps, bias, dev1, dev2)

    @property
    def modelled(self) -> bool:
        """Whether the datasheet names any heading or scale error (an EcoMapper-class suite)."""
        return bool(self.heading_sigma_rad or self.scale_sigma)

    def calibration_prior(self) -> FloatArray:
        """The prior standard deviations of the calibrated terms ``(k, b, a1, c1, a2, c2)``: the scale
        error, the bias and the sine and cosine parts of each deviation (a random phase puts half of the
        amplitude's square in each). Where the datasheet names no error, a vague prior (5 degrees of bias,
        2 of each deviation, 2 % of scale): the fixes then decide alone."""
        if not self.modelled:
            return np.array([0.02, math.radians(5.0)] + [math.radians(2.0) / math.sqrt(2.0)] * 4)
        floor = math.radians(0.1)
        d1 = max(self.deviation1_rad, floor) / math.sqrt(2.0)
        d2 = max(self.deviation2_rad, floor) / math.sqrt(2.0)
        return np.array([max(self.scale_sigma, 1e-4), max(self.bias_sigma_rad, floor), d1, d1, d2, d2])

    @property
    def drift_fraction(self) -> float:
        """The unaided drift rate (fraction of the distance flown): the heading error turns the track by
        ``sin`` of it, the scale error stretches it. Never below :data:`FLOOR_DRIFT_FRACTION`, that floor
        for a suite without error models."""
        return max(FLOOR_DRIFT_FRACTION, math.hypot(math.sin(self.heading_sigma_rad), self.scale_sigma))


class DeadReckoning:
    """Dead-reckoning navigation (changing state). Start it from the position the operator gave.

    ``drift_fraction`` is the drift rate of the local bound the mapper uses; the absolute bound
    :attr:`sigma_m` grows at ``datasheet``'s drift rate (the same ``drift_fraction`` without one).
    ``calibrate``: learn the heading and scale errors from GPS fixes; ``tilt``: level the DVL velocity by
    the pitch and roll the IMU's accelerometer gives (see the module docstring)."""

    TILT_TIME_CONSTANT_S = 2.0
    """Low-pass time constant of the specific force the pitch and roll are read from."""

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
        tilt: bool = False,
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
        self.speed_scale = 1.0
        self.calibrations = 0
        self.fixes = 0
        self._rates: list[float] = []
        self._ref_ne_m = self.position_ned_m[:2].copy()
        self._raw_since_ref_ne_m = np.zeros(2)
        # the fit of (k, b, a1, c1, a2, c2): the information matrix (prior included) and vector so far, the
        # deviation terms it gives (b, a1, c1, a2, c2), and this leg's sum of J d_i h(h_i)^T (2 x 5)
        prior = self.datasheet.calibration_prior()
        self._info = np.diag(1.0 / prior ** 2)
        self._info_vec = np.zeros(6)
        self._deviation = np.zeros(5)
        self._leg_m = np.zeros((2, 5))
        self._calibrated = False
        self._compass_raw_rad = self.yaw_rad
        self.tilt = bool(tilt)
        self._specific_force = np.array([0.0, 0.0, -9.80665])
        self._last_imu_t: float | None = None
        self.pitch_rad = 0.0
        self.roll_rad = 0.0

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

    @staticmethod
    def _harmonics(heading_rad: float) -> FloatArray:
        """The deviation's regressors at a heading: (1, sin h, cos h, sin 2h, cos 2h)."""
        return np.array([1.0, math.sin(heading_rad), math.cos(heading_rad),
                         math.sin(2.0 * heading_rad), math.cos(2.0 * heading_rad)])

    def compass_error_rad(self, compass_rad: float) -> float:
        """The compass error the calibration has found at a compass heading (0 before any)."""
        return float(self._harmonics(compass_rad) @ self._deviation) if self._calibrated else 0.0

    @property
    def heading_correction_rad(self) -> float:
        """The correction applied to the compass at the present heading (rad)."""
        return -self.compass_error_rad(self._compass_raw_rad)

    def reset_to_fix(self, fix_ned_m: FloatArray) -> float:
        """Reset the horizontal estimate to a GPS fix; the drift accumulated so far is forgiven (the
        uncertainty restarts). With ``calibrate``, the leg since the previous fix joins the fit of the
        compass and DVL errors (see the module docstring); it counts as a calibration when it spans at least
        ``min_baseline_m``. Returns how far (m) the estimate was from the fix."""
        fix = np.asarray(fix_ned_m, dtype=float)
        err = float(np.hypot(*(self.position_ned_m[:2] - fix[:2])))
        flown = self.distance_m - self._fix_at_m
        if self.calibrate:
            if self._calibrated and flown > 0.0:
                # the drift rate the legs flown with the fit's corrections showed, however short their span
                # (a survey's lanes go back and forth): the larger of the last two (one leg can be lucky),
                # inside [floor, datasheet]
                self._rates = [*self._rates[-1:], err / flown]
                self.absolute_drift_fraction = min(self.datasheet_fraction, max(FLOOR_DRIFT_FRACTION, *self._rates))
            raw = self._raw_since_ref_ne_m
            baseline = float(np.hypot(raw[0], raw[1]))
            # the leg: true displacement - raw = k S - (sum J d_i h_i^T) x, with noise from both fixes
            h = np.column_stack([raw, -self._leg_m])
            r = fix[:2] - self._ref_ne_m - raw
            var = 2.0 * self.datasheet.gps_sigma_m ** 2 + (0.002 * baseline) ** 2
            self._info += h.T @ h / var
            self._info_vec += h.T @ r / var
            est = np.linalg.solve(self._info, self._info_vec)
            self.speed_scale = float(1.0 + est[0])
            self._deviation = np.asarray(est[1:], dtype=float)
            self._calibrated = True
            if baseline >= self.min_baseline_m:
                self.calibrations += 1
            self._ref_ne_m = fix[:2].copy()
            self._raw_since_ref_ne_m = np.zeros(2)
            self._leg_m = np.zeros((2, 5))
        self.position_ned_m[:2] = fix[:2]
        self._fix_at_m = self.distance_m
        self.fixes += 1
        return err

    def _level(self, v_body: FloatArray) -> tuple[float, float]:
        """The body velocity's horizontal part in the yaw frame: levelled by the IMU's pitch and roll with
        ``tilt``, else the body x and y components."""
        if not self.tilt:
            return float(v_body[0]), float(v_body[1])
        cp, sp = math.cos(self.pitch_rad), math.sin(self.pitch_rad)
        cr, sr = math.cos(self.roll_rad), math.sin(self.roll_rad)
        vx, vy, vz = float(v_body[0]), float(v_body[1]), float(v_body[2])
        return cp * vx + sp * (sr * vy + cr * vz), cr * vy - sr * vz

    def _update_tilt(self, observation: Any) -> None:
        if "imu" not in observation or not observation["imu"].fresh:
            return
        r = observation["imu"]
        t = float(r.time_s)
        f = np.asarray(r.values, dtype=float)[0:3]
        if self._last_imu_t is None:
            self._specific_force = f.copy()
        else:
            a = min(1.0, max(0.0, t - self._last_imu_t) / self.TILT_TIME_CONSTANT_S)
            self._specific_force += a * (f - self._specific_force)
        self._last_imu_t = t
        fx, fy, fz = (float(x) for x in self._specific_force)
        # a level vehicle at rest reads f = (0, 0, -g); nose up by pitch p and rolled by r it reads
        # g (sin p, -cos p sin r, -cos p cos r)
        self.pitch_rad = math.atan2(fx, math.hypot(fy, fz))
        self.roll_rad = math.atan2(-fy, -fz)

    def pose(self) -> NavPose:
        """The pose handed to the mapper, with the local uncertainty (see the module docstring)."""
        return NavPose(self.position_ned_m.copy(), self.yaw_rad, self.local_sigma_m)

    def update(self, observation: Any, current: CurrentEstimate | None = None) -> None:
        """Take the fresh readings of ``observation``; ``current`` (if given) receives DVL current samples."""
        for name in observation:
            if observation[name].fresh:
                self.last_fresh_s[name] = float(observation[name].time_s)
        if self.tilt:
            self._update_tilt(observation)
        if "compass" in observation and observation["compass"].fresh:
            compass_yaw = float(observation["compass"].values[0])
            self._compass_raw_rad = compass_yaw
            self.yaw_rad = (compass_yaw if not self._calibrated
                            else float(wrap_to_pi(compass_yaw - self.compass_error_rad(compass_yaw))))
        if "depth" in observation and observation["depth"].fresh:
            self.position_ned_m[2] = float(observation["depth"].values[0])
        if "dvl" in observation and observation["dvl"].fresh:
            d = observation["dvl"]
            t = float(d.time_s)
            c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
            bottom = bool(np.asarray(d.bottom_valid).reshape(-1)[0])
            vb = np.asarray(d.values if bottom else d.water_track_m_s, dtype=float)
            hx, hy = self._level(vb)
            v_ne = np.array([c * hx - s * hy, s * hx + c * hy])
            drift_ne = None  # the estimated current, which carries the vehicle where bottom lock is lost
            if bottom:
                if current is not None and t - self._last_current_t >= self.current_sample_period_s:
                    self._last_current_t = t
                    current.add_dvl(self.position_ned_m[:2], vb, np.asarray(d.water_track_m_s), self.yaw_rad)
            else:
                if current is not None:
                    drift_ne = current.velocity_ne_m_s(self.position_ned_m[None, :2])[0]
                    v_ne = v_ne + drift_ne
            if self.speed_scale != 1.0:
                v_ne = v_ne * self.speed_scale
            if self._last_dvl_t is not None:
                dt = max(0.0, t - self._last_dvl_t)
                if self.calibrate:
                    # the same step as the sensors saw it (on the compass heading, unscaled), and its part
                    # of the fit: J d h(compass heading)^T
                    hc = self._compass_raw_rad
                    cc, sc = math.cos(hc), math.sin(hc)
                    dn, de = (cc * hx - sc * hy) * dt, (sc * hx + cc * hy) * dt
                    self._raw_since_ref_ne_m += (dn, de)
                    if drift_ne is not None:
                        self._raw_since_ref_ne_m += drift_ne * dt
                    self._leg_m += np.outer((-de, dn), self._harmonics(hc))
                step = v_ne * dt
                self.position_ned_m[:2] += step
                self.distance_m += float(np.hypot(step[0], step[1]))
            self._last_dvl_t = t
            self.velocity_ne_m_s = v_ne
            alt = float(np.asarray(d.altitude_m).reshape(-1)[0])
            self.altitude_m = alt if alt >= 0 else math.nan
