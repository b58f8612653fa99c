"""Heading, depth and speed autopilots for a torpedo AUV: :class:`Autopilot`.

* Heading: PID on the wrapped yaw error with yaw-rate damping,
  ``rudder = Kp e_psi + Ki int(e_psi) - Kd r`` (positive rudder turns to starboard), saturated at
  ``max_fin_rad`` with conditional-integration anti-windup. Gains were chosen for the Nomoto model
  of the presets (K ~ 0.3 1/s, T ~ 1-2 s at cruise speed).
* Depth: successive loop closure as in Fossen (2021, §16.x, REMUS 100 example): an outer PI loop
  turns the depth error into a pitch setpoint ``theta_d = sat(Kp_z (z - z_d) + Ki_z int(z - z_d))``
  (deeper than wanted -> bow up; integrating only while neither loop saturates), an inner PID loop turns the pitch error into the stern-plane angle
  ``stern = Kp_th (theta - theta_d) + Ki_th int(theta - theta_d) + Kd_th q`` (positive stern plane
  pitches the bow down).
* Speed: feed-forward propeller rpm from the model's steady speed map (speed through water, still
  water), tabulated once per autopilot.

All angles in radians, depth positive down (m), speeds m/s. The autopilot holds only its integrator
states; :meth:`Autopilot.reset` clears them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from oceanchat.core.errors import check_range
from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.vehicle.dynamics import ActuatorCommand, VehicleState
from oceanchat.vehicle.params import VehicleParams


@dataclass(frozen=True, slots=True)
class AutopilotSetpoint:
    """Desired heading (rad, clockwise from north), depth (m, positive down) and speed through water (m/s)."""

    heading_rad: float
    depth_m: float
    speed_m_s: float

    @classmethod
    def validated(
        cls, params: VehicleParams, heading_rad: float, depth_m: float, speed_m_s: float
    ) -> AutopilotSetpoint:
        """Build a setpoint, raising ParameterRangeError for a depth outside [0, depth_rating_m] or a
        speed outside [0, max_speed_m_s]."""
        check_range("heading_rad", heading_rad, -100.0, 100.0, "rad")
        return cls(
            heading_rad=float(wrap_to_pi(heading_rad)),
            depth_m=check_range("depth_m", depth_m, 0.0, params.depth_rating_m, "m"),
            speed_m_s=check_range("speed_m_s", speed_m_s, 0.0, params.max_speed_m_s, "m/s"),
        )


@dataclass(frozen=True)
class AutopilotGains:
    """Gains of :class:`Autopilot` (SI units: rad/rad, rad/(rad s), s; depth loop rad/m, rad/(m s))."""

    heading_kp: float = 1.2
    heading_ki: float = 0.02
    heading_kd: float = 1.5
    depth_kp_rad_m: float = 0.1
    depth_ki_rad_m_s: float = 0.001
    max_pitch_rad: float = math.radians(20.0)
    pitch_kp: float = 3.0
    pitch_ki: float = 0.2
    pitch_kd: float = 1.5


@functools.lru_cache(maxsize=16)
def _speed_rpm_table(params: VehicleParams) -> tuple[FloatArray, FloatArray]:
    """The steady speed map of ``params`` tabulated (speed m/s, rpm), read-only; kept per parameter
    set, since every simulator reset builds an autopilot."""
    top = params.steady_surge_m_s(params.max_rpm)
    speed_m_s = np.linspace(0.0, top, 129)
    rpm = np.array([params.rpm_for_speed(s) for s in speed_m_s])
    rpm[-1] = params.max_rpm
    speed_m_s.setflags(write=False)
    rpm.setflags(write=False)
    return speed_m_s, rpm


class Autopilot:
    """Heading, depth and speed autopilot producing :class:`ActuatorCommand` s for ``params``."""

    def __init__(self, params: VehicleParams, gains: AutopilotGains | None = None) -> None:
        self.params = params
        self.gains = gains or AutopilotGains()
        self._speed_table_m_s, self._rpm_table = _speed_rpm_table(params)
        self.reset()

    def reset(self) -> None:
        """Clear the integrators (call at the start of every run)."""
        self._int_psi = 0.0
        self._int_z = 0.0
        self._int_theta = 0.0

    def rpm_for_speed(self, speed_m_s: float) -> float:
        """Feed-forward rpm for a speed through water (m/s), from the tabulated steady speed map."""
        return float(np.interp(speed_m_s, self._speed_table_m_s, self._rpm_table))

    def update(self, state: VehicleState, setpoint: AutopilotSetpoint, dt_s: float) -> ActuatorCommand:
        """One control step of ``dt_s`` seconds: returns the command to hold until the next call."""
        g = self.gains
        fin = self.params.max_fin_rad
        x = state.vector
        theta, psi = x[4], x[5]
        q, r = x[10], x[11]
        z = x[2]

        # heading
        e_psi = (setpoint.heading_rad - psi + math.pi) % (2.0 * math.pi) - math.pi
        rudder_u = g.heading_kp * e_psi + g.heading_ki * self._int_psi - g.heading_kd * r
        rudder = min(max(rudder_u, -fin), fin)
        if rudder == rudder_u or (rudder_u > fin) != (e_psi > 0.0):
            self._int_psi += e_psi * dt_s

        # depth (outer) -> pitch (inner)
        e_z = z - setpoint.depth_m
        theta_u = g.depth_kp_rad_m * e_z + g.depth_ki_rad_m_s * self._int_z
        theta_d = min(max(theta_u, -g.max_pitch_rad), g.max_pitch_rad)
        e_th = theta - theta_d
        stern_u = g.pitch_kp * e_th + g.pitch_ki * self._int_theta + g.pitch_kd * q
        stern = min(max(stern_u, -fin), fin)
        if stern == stern_u or (stern_u > fin) != (e_th > 0.0):
            self._int_theta += e_th * dt_s
        # outer integrator only while neither loop saturates (the vehicle can follow theta_d)
        if theta_d == theta_u and stern == stern_u:
            self._int_z += e_z * dt_s

        rpm = self.rpm_for_speed(setpoint.speed_m_s)
        return ActuatorCommand(rudder_rad=rudder, stern_rad=stern, rpm=rpm)
