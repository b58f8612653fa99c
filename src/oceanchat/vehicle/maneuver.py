"""Naval-architecture tools: open-loop manoeuvres and the planning (unicycle) model.

:func:`run_maneuver` starts the vehicle from rest at 0 deg heading (10 m depth), holds constant
rudder, stern-plane and rpm commands for ``duration_s`` and reports steady values measured over the
last quarter of the run. :func:`identify_planning_model` identifies the unicycle model the motion
planner uses (cruise speed, minimum turning radius, maximum yaw rate) by simulating a straight run
and a full-rudder turn at the same rpm.

Turning diameter: ``2 U_h / |r|`` with U_h the mean horizontal speed *through water* and r the mean
yaw rate over the steady window. In still water this is the geometric diameter of the steady circle
(the tests check it against a circle fitted to the track); in a current the track is a trochoid and
the through-water diameter is the meaningful one. It is ``None`` when |r| < 1e-3 rad/s.
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import rotation_body_to_ned
from oceanchat.vehicle.dynamics import ActuatorCommand, VehicleDynamics
from oceanchat.vehicle.params import VehicleParams
from oceanchat.vehicle.presets import load_preset

START_DEPTH_M = 10.0
MIN_TURN_YAW_RATE_RAD_S = 1e-3


@dataclass(frozen=True)
class ManeuverResult:
    """Result of :func:`run_maneuver` (JSON-able through :meth:`to_dict`).

    ``status`` is ``"steady"`` when surge and yaw rate varied by less than 2 % (0.01 m/s / 0.002
    rad/s at least) over the steady window, else ``"not_steady"`` (run longer).
    ``trajectory`` (when recorded) is a list of ``[t_s, north_m, east_m, down_m, yaw_rad]`` at 1 Hz.
    """

    status: str
    preset: str
    rpm: float
    rudder_deg: float
    stern_deg: float
    duration_s: float
    physics_hz: float
    current_speed_m_s: float
    current_dir_deg: float
    steady_surge_m_s: float
    steady_speed_through_water_m_s: float
    steady_yaw_rate_rad_s: float
    steady_pitch_rad: float
    steady_roll_rad: float
    turning_diameter_m: float | None
    final_position_ned_m: list[float]
    final_heading_rad: float
    trajectory: list[list[float]] | None = field(default=None)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class PlanningModel:
    """Unicycle model for the motion planner, identified by simulation at ``rpm``.

    ``cruise_speed_m_s``: steady straight speed through water; ``min_turn_radius_m``: steady radius
    with full rudder; ``max_yaw_rate_rad_s``: steady yaw rate with full rudder (positive).
    """

    cruise_speed_m_s: float
    min_turn_radius_m: float
    max_yaw_rate_rad_s: float
    rpm: float
    preset: str = ""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _resolve(preset: str | VehicleParams) -> VehicleParams:
    return preset if isinstance(preset, VehicleParams) else load_preset(preset)


def run_maneuver(
    preset: str | VehicleParams,
    rpm: float,
    rudder_deg: float,
    stern_deg: float = 0.0,
    duration_s: float = 300.0,
    current_speed_m_s: float = 0.0,
    current_dir_deg: float = 0.0,
    physics_hz: float = 50.0,
    record_trajectory: bool = False,
) -> ManeuverResult:
    """Open-loop manoeuvre from rest at heading 0 deg and 10 m depth with constant commands.

    ``rudder_deg``/``stern_deg`` within ±max_fin, ``rpm`` within [0, max_rpm] (else
    ParameterRangeError). ``current_dir_deg`` is the direction the current flows *towards*,
    clockwise from north. Steady values are averaged over the last 25 % of ``duration_s``.
    """
    params = _resolve(preset)
    fin_deg = params.max_fin_deg
    rpm = check_range("rpm", rpm, 0.0, params.max_rpm, "rpm")
    rudder_deg = check_range("rudder_deg", rudder_deg, -fin_deg, fin_deg, "deg")
    stern_deg = check_range("stern_deg", stern_deg, -fin_deg, fin_deg, "deg")
    duration_s = check_range("duration_s", duration_s, 10.0, 7200.0, "s")
    current_speed_m_s = check_range("current_speed_m_s", current_speed_m_s, 0.0, 5.0, "m/s")
    current_dir_deg = check_range("current_dir_deg", current_dir_deg, -360.0, 360.0, "deg")
    physics_hz = check_range("physics_hz", physics_hz, 10.0, 2000.0, "Hz")
    steps_per_s = round(physics_hz)
    if abs(steps_per_s - physics_hz) > 1e-9:
        raise ConfigError("physics_hz", f"must be a whole number of steps per second, got {physics_hz:g}")

    dyn = VehicleDynamics(params)
    dt = 1.0 / steps_per_s
    cmd = ActuatorCommand(math.radians(rudder_deg), math.radians(stern_deg), rpm)
    beta = math.radians(current_dir_deg)
    vc = np.array([current_speed_m_s * math.cos(beta), current_speed_m_s * math.sin(beta), 0.0])
    state = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, START_DEPTH_M]), yaw_rad=0.0, surge_m_s=0.0)

    n_seconds = math.ceil(duration_s)
    window_start = n_seconds - max(1, n_seconds // 4)
    samples = []  # steady window, 1 Hz: u, U_h through water, r, theta, phi
    traj: list[list[float]] = []
    if record_trajectory:
        traj.append([0.0, *state.position_ned_m.tolist(), state.yaw_rad])
    for k in range(n_seconds):
        state = dyn.step(state, cmd, current_ned_m_s=vc, dt_s=dt, n_steps=steps_per_s)
        if record_trajectory:
            traj.append([state.time_s, *state.position_ned_m.tolist(), state.yaw_rad])
        if k >= window_start:
            x = state.vector
            nu_c = rotation_body_to_ned(x[3], x[4], x[5]).T @ vc  # current in body axes
            ur, vr = x[6] - nu_c[0], x[7] - nu_c[1]
            samples.append((x[6], math.hypot(ur, vr), x[11], x[4], x[3]))
    arr = np.array(samples)
    u_mean, uh_mean, r_mean, th_mean, ph_mean = arr.mean(axis=0)
    u_span = float(np.ptp(arr[:, 0]))
    r_span = float(np.ptp(arr[:, 2]))
    steady = u_span <= max(0.01, 0.02 * abs(u_mean)) and r_span <= max(0.002, 0.02 * abs(r_mean))
    if current_speed_m_s > 0.0:
        # in a current the ground-referenced surge oscillates with heading while turning
        steady = r_span <= max(0.002, 0.02 * abs(r_mean))
    diameter = 2.0 * uh_mean / abs(r_mean) if abs(r_mean) >= MIN_TURN_YAW_RATE_RAD_S else None
    return ManeuverResult(
        status="steady" if steady else "not_steady",
        preset=params.name,
        rpm=rpm,
        rudder_deg=rudder_deg,
        stern_deg=stern_deg,
        duration_s=float(n_seconds),
        physics_hz=float(steps_per_s),
        current_speed_m_s=current_speed_m_s,
        current_dir_deg=current_dir_deg,
        steady_surge_m_s=float(u_mean),
        steady_speed_through_water_m_s=float(uh_mean),
        steady_yaw_rate_rad_s=float(r_mean),
        steady_pitch_rad=float(th_mean),
        steady_roll_rad=float(ph_mean),
        turning_diameter_m=None if diameter is None else float(diameter),
        final_position_ned_m=[float(v) for v in state.position_ned_m],
        final_heading_rad=state.yaw_rad,
        trajectory=traj if record_trajectory else None,
    )


def identify_planning_model(
    preset: str | VehicleParams, rpm: float | None = None, duration_s: float = 200.0
) -> PlanningModel:
    """Identify the unicycle planning model at ``rpm`` (default: the preset's cruise rpm) from a
    straight run and a full-rudder turn of ``duration_s`` each."""
    params = _resolve(preset)
    rpm_v = params.cruise_rpm if rpm is None else check_range("rpm", rpm, 0.0, params.max_rpm, "rpm")
    if rpm_v <= 0.0:
        raise ConfigError(
            "rpm", "the planning model needs a positive rpm (the vehicle does not move at 0 rpm)"
        )
    return _identify(params, float(rpm_v), float(duration_s))


@functools.lru_cache(maxsize=32)
def _identify(params: VehicleParams, rpm_v: float, duration_s: float) -> PlanningModel:
    """:func:`identify_planning_model` once per (parameters, rpm, duration): the manoeuvres are
    deterministic and every mission identifies its planning model."""
    straight = run_maneuver(params, rpm_v, 0.0, duration_s=duration_s)
    turn = run_maneuver(params, rpm_v, params.max_fin_deg, duration_s=duration_s)
    if turn.turning_diameter_m is None:
        raise ConfigError("rpm", f"no measurable turn at {rpm_v:g} rpm with full rudder")
    return PlanningModel(
        cruise_speed_m_s=straight.steady_speed_through_water_m_s,
        min_turn_radius_m=turn.turning_diameter_m / 2.0,
        max_yaw_rate_rad_s=abs(turn.steady_yaw_rate_rad_s),
        rpm=rpm_v,
        preset=params.name,
    )
