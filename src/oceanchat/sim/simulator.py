"""The simulator: a world (ground truth), a vehicle (6-DOF dynamics) and its sensors, stepped at a
fixed physics rate.

``Simulator(scenario, seed)`` follows the Gymnasium shape: ``reset(*, seed)`` returns the first
observation and ``step(command)`` advances one *control period* (``physics_hz // control_hz`` physics
steps) and returns a :class:`StepResult` with the observation, the events of that period and separate
``terminated`` / ``truncated`` flags. Sensors run at their own rates, each dividing the physics rate.
The observation is built once, at the end of the control period: at the physics steps inside it the
sensors due only advance (:meth:`oceanchat.sensors.SensorSuite.advance`: the same random draws and
state updates, and the same readings where anyone sees them, as observing at every step).

Ground truth (the true vehicle state, the current at the vehicle, the clearance to the nearest solid)
is available from :meth:`Simulator.ground_truth` for evaluation only: planners must use observations.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field

import numpy as np

from oceanchat.core.errors import ConfigError, PhysicsDivergedError, check_range
from oceanchat.core.frames import FloatArray, rotation_body_to_ned, wrap_to_pi
from oceanchat.sensors import Observation, SensorContext, SensorSuite
from oceanchat.sim.events import TERMINAL_EVENTS, SimEvent, SimEventKind
from oceanchat.vehicle import (
    ActuatorCommand,
    Autopilot,
    AutopilotSetpoint,
    VehicleDynamics,
    VehicleParams,
    VehicleState,
    load_preset,
)
from oceanchat.world import ScenarioSpec, World, build_world, resolve_scenario
from oceanchat.world.currents import CurrentState

Command = AutopilotSetpoint | ActuatorCommand


@dataclass(frozen=True)
class GroundTruth:
    """The true situation, for evaluation and plots only."""

    time_s: float
    vehicle: VehicleState
    current_ned_m_s: FloatArray
    clearance_m: float  # hull surface to the nearest solid; < 0 means contact


@dataclass(frozen=True)
class StepResult:
    observation: Observation
    events: tuple[SimEvent, ...]
    terminated: bool
    truncated: bool
    time_s: float
    info: dict[str, float] = field(default_factory=dict)


def _hull_points_body(params: VehicleParams) -> FloatArray:
    """Points along the hull axis (body frame) used for collision checks: nose to tail."""
    half = 0.5 * params.length_m
    xs = np.linspace(-half, half, 5)
    return np.column_stack([xs, np.zeros_like(xs), np.zeros_like(xs)])


class Simulator:
    """World + vehicle + sensors with fixed-rate stepping and collision events.

    Parameters
    ----------
    scenario:
        A registered scenario id (``"canyon-v0"``), the path of a scenario TOML file, or a
        :class:`ScenarioSpec`.
    seed:
        Seeds the world generator, sensor noise and currents (one seed reproduces a run exactly).
    sensors:
        Overrides the scenario's sensor configuration (dict, see :mod:`oceanchat.sensors`).
    end_on_collision:
        End the episode (``terminated``) on the first collision; otherwise only report it.
    max_time_s:
        Truncate the episode after this much simulated time (None: no limit).
    """

    def __init__(
        self,
        scenario: str | ScenarioSpec,
        seed: int = 0,
        *,
        sensors: dict | None = None,
        physics_hz: int | None = None,
        control_hz: int | None = None,
        end_on_collision: bool = True,
        max_time_s: float | None = None,
    ) -> None:
        self.spec: ScenarioSpec = resolve_scenario(scenario) if isinstance(scenario, str) else scenario
        self.physics_hz = int(physics_hz or self.spec.sim.physics_hz)
        self.control_hz = int(control_hz or self.spec.sim.control_hz)
        check_range("sim.physics_hz", self.physics_hz, 1, 1000, "Hz")
        check_range("sim.control_hz", self.control_hz, 1, self.physics_hz, "Hz")
        if self.physics_hz % self.control_hz:
            raise ConfigError(
                "sim.control_hz",
                f"{self.control_hz} Hz does not divide physics_hz {self.physics_hz} Hz; pick a divisor",
            )
        if max_time_s is not None:
            check_range("max_time_s", max_time_s, 0.0, None, "s")
        self.dt_s = 1.0 / self.physics_hz
        self.steps_per_control = self.physics_hz // self.control_hz
        self.end_on_collision = end_on_collision
        self.max_time_s = max_time_s
        self.params: VehicleParams = load_preset(self.spec.vehicle.preset)
        self.dynamics = VehicleDynamics(self.params)
        sensor_cfg = sensors if sensors is not None else self.spec.sensors
        self.sensors = SensorSuite.from_config(sensor_cfg, self.physics_hz)
        self._hull_body = _hull_points_body(self.params)
        self._seed = int(seed)
        self.world: World = build_world(self.spec, self._seed)
        self._reset_state(self._seed)

    # ------------------------------------------------------------------ state
    def _reset_state(self, seed: int) -> None:
        root = np.random.SeedSequence(seed)
        s_sensors, s_current = root.spawn(2)
        self.sensors.reset(np.random.default_rng(s_sensors))
        self._current_rng = np.random.default_rng(s_current)
        self._current_state = self.world.current.initial_state(self._current_rng)
        self.autopilot = Autopilot(self.params)
        self.autopilot.reset()
        self.vehicle = self.dynamics.initial_state(
            position_ned_m=np.asarray(self.world.start_position_ned_m, dtype=float),
            yaw_rad=float(self.world.start_yaw_rad),
            surge_m_s=0.0,
        )
        self.step_index = 0
        self.time_s = 0.0
        self.terminated = False
        self._collided = False
        self._current_cache: tuple[VehicleState, float, CurrentState, FloatArray] | None = None
        self._clearance_cache: tuple[VehicleState, World, float] | None = None
        self.observation = self._observe()

    def reset(self, *, seed: int | None = None) -> Observation:
        """Start a new episode. A new seed regenerates the world (procedural scenarios)."""
        if seed is not None and int(seed) != self._seed:
            self._seed = int(seed)
            self.world = build_world(self.spec, self._seed)
        self._reset_state(self._seed)
        return self.observation

    @property
    def seed(self) -> int:
        return self._seed

    def current_at_vehicle(self) -> FloatArray:
        return self._current_for(self.vehicle, self.time_s, self._current_state)

    def _current_for(self, vehicle: VehicleState, time_s: float, current_state: CurrentState) -> FloatArray:
        # The same (vehicle state, time, current state) gives the same water velocity: the value the
        # observation after a physics chunk computed is reused by the next chunk's integration.
        # (VehicleState and CurrentState objects are replaced, never changed, when they advance.)
        c = self._current_cache
        if c is not None and c[0] is vehicle and c[1] == time_s and c[2] is current_state:
            return c[3].copy()
        v = self.world.current.velocity_ned_m_s(vehicle.position_ned_m, time_s, current_state)
        if type(v) is not np.ndarray or v.dtype != np.float64:
            v = np.asarray(v, dtype=float)
        self._current_cache = (vehicle, time_s, current_state, v.copy())
        return v

    def _context_at(self, vehicle: VehicleState, time_s: float, current_state: CurrentState) -> SensorContext:
        """What the sensors see of ``vehicle`` at ``time_s`` (the simulator's state, or one kept from
        earlier in the control period)."""
        return SensorContext(
            time_s=time_s,
            state=vehicle.rigid_body(),
            water_velocity_ned_m_s=self._current_for(vehicle, time_s, current_state),
            raycaster=self.world.raycaster,
            water_type=self.world.water_type,
        )

    def _observe(self) -> Observation:
        return self.sensors.observe(self.step_index, self._context_at(self.vehicle, self.time_s, self._current_state))

    def hull_points_ned_m(self) -> FloatArray:
        # = rb.position_ned_m + self._hull_body @ rb.rotation().T of rb = self.vehicle.rigid_body(),
        # without building the RigidBodyState (the same floats go into the same operations)
        x = self.vehicle.vector
        rot = rotation_body_to_ned(float(x[3]), float(x[4]), float(x[5]))
        return x[:3] + self._hull_body @ rot.T

    def clearance_m(self) -> float:
        """Distance from the hull surface to the nearest solid (negative: contact)."""
        c = self._clearance_cache
        if c is not None and c[0] is self.vehicle and c[1] is self.world:
            return c[2]  # the collision check and the caller's evaluation ask at the same state
        d = self.world.hull_clearance_m(self.hull_points_ned_m())
        out = float(np.min(d)) - self.params.hull_radius_m
        self._clearance_cache = (self.vehicle, self.world, out)
        return out

    def ground_truth(self) -> GroundTruth:
        return GroundTruth(self.time_s, self.vehicle.copy(), self.current_at_vehicle(), self.clearance_m())

    # ------------------------------------------------------------------ stepping
    def _to_actuators(self, command: Command) -> ActuatorCommand:
        if isinstance(command, AutopilotSetpoint):
            # the autopilot holds the heading the compass reads: with a compass bias or deviation the
            # vehicle truly flies the setpoint minus that error
            err = self.sensors.heading_error_rad(float(self.vehicle.yaw_rad)) if self.sensors.has_compass_errors else 0.0
            if err:
                command = dataclasses.replace(command, heading_rad=float(wrap_to_pi(command.heading_rad - err)))
            return self.autopilot.update(self.vehicle, command, 1.0 / self.control_hz)
        if isinstance(command, ActuatorCommand):
            return command.validated(self.params)
        raise ConfigError(
            "command",
            f"expected an AutopilotSetpoint or an ActuatorCommand, got {type(command).__name__}",
        )

    def _check_events(self) -> list[SimEvent]:
        events: list[SimEvent] = []
        pos = self.vehicle.eta[:3]
        if not self.world.bathymetry.contains(float(pos[0]), float(pos[1])):
            events.append(
                SimEvent(
                    self.time_s,
                    SimEventKind.LEFT_MAP,
                    "the vehicle left the mapped area",
                    {"position_ned_m": [float(x) for x in pos]},
                )
            )
            return events
        if pos[2] > self.params.depth_rating_m:
            events.append(
                SimEvent(
                    self.time_s,
                    SimEventKind.DEPTH_RATING_EXCEEDED,
                    f"depth {pos[2]:.1f} m exceeds the depth rating {self.params.depth_rating_m:g} m",
                    {"depth_m": float(pos[2])},
                )
            )
        if pos[2] < -0.5 * self.params.diameter_m:
            events.append(
                SimEvent(
                    self.time_s,
                    SimEventKind.BROACHED,
                    "the hull broke the surface",
                    {"depth_m": float(pos[2])},
                )
            )
        clearance = self.clearance_m()
        if clearance < 0.0:
            if not self._collided:
                events.append(
                    SimEvent(
                        self.time_s,
                        SimEventKind.COLLISION,
                        f"hull contact with terrain or an object (penetration {-clearance:.2f} m)",
                        {"position_ned_m": [float(x) for x in pos], "clearance_m": clearance},
                    )
                )
            self._collided = True
        else:
            self._collided = False
        return events

    def step(self, command: Command) -> StepResult:
        """Advance one control period with ``command`` held constant."""
        if self.terminated:
            raise ConfigError("step", "the episode has ended; call reset() before stepping again")
        actuators = self._to_actuators(command)
        events: list[SimEvent] = []
        remaining = self.steps_per_control
        report_step = self.step_index + remaining
        obs: Observation | None = self.observation
        dynamics = self.dynamics
        current_field = self.world.current
        dt_s = self.dt_s
        try:
            while remaining > 0:
                # Integrate in one call up to the next physics step at which any sensor is due.
                n = min(remaining, self.sensors.steps_until_due(self.step_index + 1))
                current = self._current_for(self.vehicle, self.time_s, self._current_state)
                self.vehicle = dynamics.step(self.vehicle, actuators, current, dt_s, n_steps=n)
                self._current_state = current_field.advance(self._current_state, n * dt_s, self._current_rng)
                self.step_index += n
                self.time_s = self.step_index * dt_s
                remaining -= n
                if remaining > 0:
                    # inside the control period nobody sees the observation: the sensors only advance
                    # (the ones measured again before the period ends skip computing their reading)
                    self.sensors.advance(
                        self.step_index, self.time_s,
                        functools.partial(self._context_at, self.vehicle, self.time_s, self._current_state),
                        report_step,
                    )
                    obs = None
                else:
                    obs = self._observe()
        except PhysicsDivergedError as exc:
            events.append(SimEvent(self.time_s, SimEventKind.PHYSICS_DIVERGED, str(exc)))
        if obs is None:  # diverged inside the period: report the last step that was integrated
            obs = self.sensors.observation_after_advance()
        self.observation = obs
        if not events:
            events.extend(self._check_events())
        terminated = any(
            e.kind in TERMINAL_EVENTS and (e.kind is not SimEventKind.COLLISION or self.end_on_collision)
            for e in events
        )
        truncated = False
        if not terminated and self.max_time_s is not None and self.time_s >= self.max_time_s - 1e-9:
            truncated = True
            events.append(SimEvent(self.time_s, SimEventKind.TIME_LIMIT, "time limit reached"))
        self.terminated = terminated
        return StepResult(obs, tuple(events), terminated, truncated, self.time_s)

    def run_for(self, command: Command, duration_s: float) -> list[StepResult]:
        """Hold ``command`` for ``duration_s`` (rounded to control periods); stop early when the episode ends."""
        out = []
        for _ in range(max(1, math.ceil(duration_s * self.control_hz - 1e-9))):
            r = self.step(command)
            out.append(r)
            if r.terminated or r.truncated:
                break
        return out
