"""Fossen 6-DOF dynamics of a torpedo-shaped AUV: :class:`VehicleDynamics`, :class:`VehicleState`,
:class:`ActuatorCommand`.

Model (Fossen 2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., §8.4.2)::

    eta_dot = J(eta) nu                                  (NED position, ZYX Euler angles)
    M nu_r_dot + C_RB(nu_r) nu_r + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau
    nu_r = nu - nu_c,  nu_c = [R^T v_c_ned, 0, 0, 0]      (uniform current, irrotational)

with M = M_RB + M_A (rigid body about the CO with the CG offset, plus Lamb added mass), C_RB and
C_A the rigid-body and added-mass Coriolis/centripetal matrices (Fossen's REMUS model drops the
added-mass Munk terms in pitch and yaw, see ``VehicleParams.munk_scale``), D linear damping (faded
with speed in surge and sway) plus quadratic hull drag, hull lift (angle of attack), cross-flow drag
(strip theory), g(eta) weight/buoyancy with metacentric height z_g - z_b, and tau the propeller
(thrust and torque with coefficients linear in the advance number), rudder and stern planes (lift
and induced drag). Fins and propeller follow their commands through first-order lags with rate
limits and saturation (±``max_fin_rad``, 0..``max_rpm``).

Integration scheme: classical RK4 with a fixed step ``dt_s`` on the 15-state vector [eta, nu,
rudder, stern, rpm], compiled with numba (``oceanchat.vehicle._kernels``); ``step(..., n_steps=k)``
runs k substeps with a constant command and current in one compiled call. The model is stable at
50 Hz (the fastest poles, fin servo 10 1/s and roll ~6 1/s, give |lambda dt| <= 0.2, far inside the
RK4 region); ``tests/vehicle/test_dynamics.py`` compares 50 Hz with 500 Hz runs.

Not modelled: the free surface (depth < 0 is not prevented; the simulator flags broaching), wave
forces, fin stall, and propeller-hull interaction beyond the constant thrust deduction and wake.

Divergence (non-finite state, |u|,|v|,|w| > ``divergence_speed_m_s`` or |pitch| >
``max_pitch_rad``) raises :class:`~oceanchat.core.errors.PhysicsDivergedError`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, PhysicsDivergedError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.core.state import RigidBodyState
from oceanchat.vehicle import _kernels
from oceanchat.vehicle.params import VehicleParams

_STATUS_TEXT = {
    _kernels.STATUS_NONFINITE: "the state became non-finite",
    _kernels.STATUS_SPEED: "a body velocity exceeded the divergence limit",
    _kernels.STATUS_PITCH: "|pitch| reached the divergence limit (near 90 deg)",
}


class instance_or_class_method:
    """Descriptor: the wrapped function receives the instance when called on one, else the class.

    ``ActuatorCommand.validated(params, rudder_rad=..)`` builds and checks a command;
    ``command.validated(params)`` checks an existing one. Both return a validated command.
    """

    def __init__(self, func: Callable[..., Any]) -> None:
        self.func = func
        functools.update_wrapper(self, func)  # type: ignore[arg-type]

    def __get__(self, obj: object, objtype: type | None = None) -> Callable[..., Any]:
        return functools.partial(self.func, obj if obj is not None else objtype)


def _validated_command(
    target: ActuatorCommand | type[ActuatorCommand],
    params: VehicleParams,
    rudder_rad: float | None = None,
    stern_rad: float | None = None,
    rpm: float | None = None,
) -> ActuatorCommand:
    """Raise ParameterRangeError unless |rudder|, |stern| <= max_fin_rad and 0 <= rpm <= max_rpm.

    Called on an instance, the instance's values are the defaults; on the class, 0."""
    base = target if isinstance(target, ActuatorCommand) else ActuatorCommand()
    fin = params.max_fin_rad
    return ActuatorCommand(
        rudder_rad=check_range("rudder_rad", base.rudder_rad if rudder_rad is None else rudder_rad, -fin, fin, "rad"),
        stern_rad=check_range("stern_rad", base.stern_rad if stern_rad is None else stern_rad, -fin, fin, "rad"),
        rpm=check_range("rpm", base.rpm if rpm is None else rpm, 0.0, params.max_rpm, "rpm"),
    )


@dataclass(frozen=True)
class ActuatorCommand:
    """Commanded rudder angle (rad, positive turns to starboard), stern-plane angle (rad, positive
    pitches the bow down) and propeller speed (rpm, >= 0).

    The constructor does not validate (the control loop builds many of these); validate at the
    edges with ``ActuatorCommand.validated(params, rudder_rad=.., stern_rad=.., rpm=..)`` or
    ``command.validated(params)`` (same as ``command.check(params)``). The dynamics saturate
    whatever they get.
    """

    rudder_rad: float = 0.0
    stern_rad: float = 0.0
    rpm: float = 0.0

    validated: ClassVar[Any] = instance_or_class_method(_validated_command)

    def check(self, params: VehicleParams) -> ActuatorCommand:
        """Return a validated copy if within the limits of ``params``, else raise ParameterRangeError."""
        return _validated_command(self, params)

    def as_array(self) -> FloatArray:
        return np.array([self.rudder_rad, self.stern_rad, self.rpm], dtype=np.float64)


class VehicleState:
    """Changing state of the vehicle (the static part is :class:`VehicleParams`).

    ``eta`` (6): n, e, d (m, NED), phi, theta, psi (rad, ZYX); ``nu`` (6): u, v, w (m/s), p, q, r
    (rad/s), body frame, over ground; actual actuator states ``rudder_rad``, ``stern_rad``, ``rpm``;
    ``time_s``; ``acceleration_body_m_s2`` (linear acceleration over ground in the body frame,
    estimated from the last physics step). The arrays returned are read-only views; ``copy()`` is
    one small array copy.
    """

    __slots__ = ("_acc", "_x", "time_s")

    def __init__(
        self,
        eta: ArrayLike,
        nu: ArrayLike,
        rudder_rad: float = 0.0,
        stern_rad: float = 0.0,
        rpm: float = 0.0,
        time_s: float = 0.0,
        acceleration_body_m_s2: ArrayLike | None = None,
    ) -> None:
        eta_a = np.asarray(eta, dtype=np.float64)
        nu_a = np.asarray(nu, dtype=np.float64)
        if eta_a.shape != (6,) or nu_a.shape != (6,):
            raise ConfigError("eta/nu", f"must be 6-vectors, got shapes {eta_a.shape} and {nu_a.shape}")
        x = np.empty(_kernels.N_STATE)
        x[:6] = eta_a
        x[6:12] = nu_a
        x[12] = rudder_rad
        x[13] = stern_rad
        x[14] = rpm
        if not np.all(np.isfinite(x)):
            raise ConfigError("state", "all state values must be finite")
        acc = np.zeros(3) if acceleration_body_m_s2 is None else np.asarray(acceleration_body_m_s2, float)
        self._set(x, float(time_s), acc)

    def _set(self, x: FloatArray, time_s: float, acc: FloatArray) -> None:
        x.setflags(write=False)
        acc.setflags(write=False)
        self._x = x
        self._acc = acc
        self.time_s = time_s

    @classmethod
    def _from_vector(cls, x: FloatArray, time_s: float, acc: FloatArray) -> VehicleState:
        obj = cls.__new__(cls)
        obj._set(x, time_s, acc)
        return obj

    # ---- views ----------------------------------------------------------------------------------
    @property
    def vector(self) -> FloatArray:
        """The 15-state vector [eta, nu, rudder, stern, rpm] (read-only)."""
        return self._x

    @property
    def eta(self) -> FloatArray:
        return self._x[:6]

    @property
    def nu(self) -> FloatArray:
        return self._x[6:12]

    @property
    def position_ned_m(self) -> FloatArray:
        return self._x[:3]

    @property
    def euler_rad(self) -> FloatArray:
        return self._x[3:6]

    @property
    def depth_m(self) -> float:
        return float(self._x[2])

    @property
    def yaw_rad(self) -> float:
        return float(self._x[5])

    @property
    def pitch_rad(self) -> float:
        return float(self._x[4])

    @property
    def surge_m_s(self) -> float:
        return float(self._x[6])

    @property
    def rudder_rad(self) -> float:
        return float(self._x[12])

    @property
    def stern_rad(self) -> float:
        return float(self._x[13])

    @property
    def rpm(self) -> float:
        return float(self._x[14])

    @property
    def acceleration_body_m_s2(self) -> FloatArray:
        return self._acc

    def copy(self) -> VehicleState:
        return VehicleState._from_vector(self._x.copy(), self.time_s, self._acc.copy())

    def rigid_body(self) -> RigidBodyState:
        """The kinematic view every sensor reads (copies of the arrays)."""
        x = self._x
        return RigidBodyState(
            time_s=self.time_s,
            position_ned_m=x[:3].copy(),
            euler_rad=x[3:6].copy(),
            velocity_body_m_s=x[6:9].copy(),
            angular_velocity_body_rad_s=x[9:12].copy(),
            acceleration_body_m_s2=self._acc.copy(),
        )

    def __repr__(self) -> str:
        x = self._x
        return (
            f"VehicleState(t={self.time_s:.3f} s, pos=({x[0]:.2f}, {x[1]:.2f}, {x[2]:.2f}) m, "
            f"rpy=({np.degrees(x[3]):.1f}, {np.degrees(x[4]):.1f}, {np.degrees(x[5]):.1f}) deg, "
            f"u={x[6]:.3f} m/s, rudder={np.degrees(x[12]):.1f} deg, stern={np.degrees(x[13]):.1f} deg, "
            f"rpm={x[14]:.0f})"
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, VehicleState):
            return NotImplemented
        return bool(self.time_s == other.time_s and np.array_equal(self._x, other._x))

    __hash__ = None  # type: ignore[assignment]


_NEW_STATE = object.__new__
_FLOAT64 = np.dtype(np.float64)


class VehicleDynamics:
    """Integrates a :class:`VehicleState` for one :class:`VehicleParams` (stateless between calls: it
    only keeps the array of the last command, to reuse while the same command object is held)."""

    def __init__(self, params: VehicleParams) -> None:
        self.params = params
        self._p = params.packed()
        self._last_command: ActuatorCommand | None = None
        self._last_command_array = np.zeros(3)

    def initial_state(
        self,
        position_ned_m: ArrayLike = (0.0, 0.0, 0.0),
        yaw_rad: float = 0.0,
        surge_m_s: float = 0.0,
        pitch_rad: float = 0.0,
        roll_rad: float = 0.0,
        rpm: float | None = None,
        time_s: float = 0.0,
    ) -> VehicleState:
        """A state at ``position_ned_m`` with the given attitude, moving straight ahead at
        ``surge_m_s`` (through still water). ``rpm`` defaults to the rpm holding that speed."""
        pos = np.asarray(position_ned_m, dtype=np.float64)
        if pos.shape != (3,):
            raise ConfigError("position_ned_m", f"must be a 3-vector (north, east, down), got shape {pos.shape}")
        p = self.params
        surge = check_range("surge_m_s", surge_m_s, -p.max_speed_m_s, p.divergence_speed_m_s / 2, "m/s")
        check_range("pitch_rad", pitch_rad, -1.2, 1.2, "rad")
        if rpm is None:
            rpm = p.rpm_for_speed(surge) if surge > 0 else 0.0
        rpm = check_range("rpm", rpm, 0.0, p.max_rpm, "rpm")
        eta = np.array([pos[0], pos[1], pos[2], roll_rad, pitch_rad, yaw_rad], dtype=np.float64)
        nu = np.array([surge, 0.0, 0.0, 0.0, 0.0, 0.0])
        return VehicleState(eta, nu, rpm=rpm, time_s=time_s)

    def step(
        self,
        state: VehicleState,
        command: ActuatorCommand,
        current_ned_m_s: ArrayLike | None = None,
        dt_s: float = 0.02,
        n_steps: int = 1,
    ) -> VehicleState:
        """Integrate ``n_steps`` RK4 steps of ``dt_s`` seconds with a constant command and a uniform
        current ``current_ned_m_s`` (north, east, down in m/s; default still water). Returns a new
        state; raises PhysicsDivergedError if the integration diverges."""
        if current_ned_m_s is None:
            vc = np.zeros(3)
        else:
            cur = current_ned_m_s
            if type(cur) is np.ndarray and cur.dtype is _FLOAT64:
                vc = cur  # what np.asarray(cur, dtype=np.float64) returns
            else:
                vc = np.asarray(cur, dtype=np.float64)
            if vc.shape != (3,):
                raise ConfigError("current_ned_m_s", f"must be a 3-vector in NED (m/s), got shape {vc.shape}")
            c0, c1, c2 = vc.tolist()
            if not math.isfinite(c0 + c1 + c2):
                raise ConfigError("current_ned_m_s", f"must be finite, got {vc.tolist()}")
        if not 0.0 < dt_s <= 0.5:
            check_range("dt_s", dt_s, 1e-6, 0.5, "s")
        if n_steps < 0:
            check_range("n_steps", n_steps, 0)
        # A controller holds one command over several integration chunks: its array is built once
        # (the kernel only reads it; ActuatorCommand is frozen, so the same object means the same values).
        if command is self._last_command and type(command) is ActuatorCommand:
            cmd = self._last_command_array
        else:
            cmd = np.array([command.rudder_rad, command.stern_rad, command.rpm], dtype=np.float64)
            self._last_command = command
            self._last_command_array = cmd
        x_out = np.empty(_kernels.N_STATE)
        acc = np.empty(3)
        status = _kernels.integrate(state._x, cmd, vc, self._p, float(dt_s), int(n_steps), x_out, acc)
        if status != _kernels.STATUS_OK:
            raise PhysicsDivergedError(
                f"vehicle {self.params.name!r}: {_STATUS_TEXT.get(status, 'integration failed')} "
                f"at t = {state.time_s:.2f}..{state.time_s + n_steps * dt_s:.2f} s (dt_s = {dt_s:g}); "
                "reduce dt_s or check the inputs"
            )
        x_out.setflags(write=False)
        acc.setflags(write=False)
        new = _NEW_STATE(VehicleState)
        new._x = x_out
        new._acc = acc
        new.time_s = state.time_s + n_steps * dt_s
        return new

    def derivative(
        self, state: VehicleState, command: ActuatorCommand, current_ned_m_s: ArrayLike | None = None
    ) -> FloatArray:
        """d/dt of the 15-state vector (the model's right-hand side), for analysis and tests."""
        vc = np.zeros(3) if current_ned_m_s is None else np.asarray(current_ned_m_s, dtype=np.float64)
        out = np.empty(_kernels.N_STATE)
        _kernels.rhs(np.array(state._x), command.as_array(), vc, self._p, out)
        return out
