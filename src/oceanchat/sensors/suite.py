"""The sensor suite: build sensors from config, step them at their own rates, fixed-shape observations."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, TypeVar

import numpy as np
from gymnasium import spaces

from oceanchat.core.errors import ConfigError, SimulationError
from oceanchat.sensors.base import Reading, Sensor, SensorContext, SensorState, cast_batched, sensor_rng
from oceanchat.sensors.cameras import DepthCamera, RGBCamera
from oceanchat.sensors.config import parse_suite_config
from oceanchat.sensors.navigation import GPS, IMU, Compass, DepthSensor, Location
from oceanchat.sensors.ranging import DVL, RangeFinder

SENSOR_CLASSES: dict[str, type[Sensor]] = {
    cls.kind: cls for cls in (RangeFinder, DepthCamera, RGBCamera, DVL, IMU, DepthSensor, Compass, GPS, Location)
}

R = TypeVar("R", bound=Reading)

_MAX_PHASES = 10_000  # at most this many phases of the sensors' common period are remembered


@dataclass(frozen=True)
class Observation:
    """Readings of every sensor of the suite at one physics step (all keys always present).

    ``obs[name]`` is that sensor's :class:`~oceanchat.sensors.base.Reading`; ``fresh`` says whether it
    was measured at this step. ``obs.get(name, RangeReading)`` returns it typed.
    """

    step_index: int
    time_s: float
    readings: Mapping[str, Reading]

    def __getitem__(self, name: str) -> Reading:
        try:
            return self.readings[name]
        except KeyError:
            raise ConfigError("sensor", f"no sensor named {name!r}; sensors: {', '.join(self.readings)}") from None

    def __contains__(self, name: object) -> bool:
        return name in self.readings

    def __iter__(self) -> Iterator[str]:
        return iter(self.readings)

    def get(self, name: str, kind: type[R]) -> R:
        reading = self[name]
        if not isinstance(reading, kind):
            raise ConfigError("sensor", f"{name!r} is a {type(reading).__name__}, not a {kind.__name__}")
        return reading

    def fresh_names(self) -> list[str]:
        return [n for n, r in self.readings.items() if r.fresh]

    def as_arrays(self) -> dict[str, dict[str, np.ndarray]]:
        """Nested dict of arrays matching :meth:`SensorSuite.observation_space`."""
        return {name: r.as_arrays() for name, r in self.readings.items()}


@dataclass(frozen=True)
class _Plan:
    """The sensors due at one phase of a suite's cycle: all of them in suite order, split into those
    measured one by one and the ray casters, and for each sensor of the suite whether it is due."""

    due: tuple[Sensor, ...]
    plain: tuple[Sensor, ...]
    rays: tuple[Sensor, ...]
    due_mask: tuple[bool, ...]

    @classmethod
    def of(cls, sensors: Sequence[Sensor], step_index: int) -> _Plan:
        mask = tuple(step_index % s.period_steps == 0 for s in sensors)
        due = tuple(s for s, d in zip(sensors, mask, strict=True) if d)
        return cls(due, tuple(s for s in due if not s.uses_rays), tuple(s for s in due if s.uses_rays), mask)


class SensorSuite:
    """A set of sensors (static definitions) plus their state (generators, last readings, biases).

    Build with :meth:`from_config`; call :meth:`reset` with a generator before :meth:`observe`.
    """

    def __init__(self, sensors: list[Sensor], physics_hz: int) -> None:
        self.physics_hz = int(physics_hz)
        self.sensors: dict[str, Sensor] = {s.name: s for s in sensors}
        self._sensor_list: list[Sensor] = list(self.sensors.values())
        self._states: dict[str, SensorState] | None = None
        # The readings of an observation at which nothing is due (every one the last, marked stale):
        # valid while _stale_ok (no advance since the last observation), made when first asked for.
        self._stale_view: Mapping[str, Reading] | None = None
        self._stale_ok = False
        # which sensors are due depends only on step_index modulo the common period of all sensors:
        # the due list (split into sensors measured alone and ray casters) and the steps to the next
        # due step are looked up per phase, not recomputed
        self._cycle = math.lcm(*(sn.period_steps for sn in self._sensor_list)) if self._sensor_list else 1
        self._plan_by_phase: dict[int, _Plan] = {}
        self._until_due_by_phase: dict[int, int] = {}
        # deferred measurements (see advance): name -> (step index, context factory, Sensor.advance token)
        self._pending: dict[str, tuple[int, Callable[[], SensorContext], Any]] = {}
        self._last_advance: tuple[int, float] | None = None
        # the compass whose error model the autopilot steers through (the first with one), if any
        self._erring_compass: Compass | None = next(
            (s for s in self._sensor_list if isinstance(s, Compass) and s.has_error_model), None)

    @classmethod
    def from_config(cls, config: Mapping[str, Any] | None, physics_hz: int) -> SensorSuite:
        """Validate ``config`` (``None`` -> :func:`default_sensor_config`) and build the suite.

        Raises ConfigError naming the field, e.g. ``sensors.rgb.hz: 7 does not divide physics_hz 50``.
        """
        if isinstance(physics_hz, bool) or not isinstance(physics_hz, int | np.integer) or physics_hz <= 0:
            raise ConfigError("physics_hz", f"got {physics_hz!r}; must be a positive integer (Hz)")
        specs = parse_suite_config(config)
        sensors: list[Sensor] = []
        for name, spec in specs.items():
            ratio = physics_hz / spec.hz
            period = round(ratio)
            if period < 1 or abs(period - ratio) > 1e-9 * max(1.0, ratio):
                raise ConfigError(f"sensors.{name}.hz", f"{spec.hz:g} does not divide physics_hz {physics_hz}")
            sensors.append(SENSOR_CLASSES[spec.type](name, spec, period, physics_hz))
        return cls(sensors, int(physics_hz))

    def names(self) -> list[str]:
        return list(self.sensors)

    @property
    def has_compass_errors(self) -> bool:
        """Whether a compass of the suite has an error model (a bias or a deviation)."""
        return self._erring_compass is not None

    def heading_error_rad(self, true_yaw_rad: float) -> float:
        """The systematic error (bias plus deviation) of the suite's compass at ``true_yaw_rad`` this run,
        0 without a compass error model. The simulator's autopilot steers on the compass through it, as a
        real vehicle's does (ground truth: for the simulator, never for planners)."""
        c = self._erring_compass
        if c is None or self._states is None:
            return 0.0
        return c.error_rad(self._states[c.name], true_yaw_rad)

    def reset(self, rng: np.random.Generator) -> None:
        """Fresh state for every sensor; each gets its own generator derived from ``rng`` and its name,
        so adding or removing a sensor does not change the others' noise."""
        if not isinstance(rng, np.random.Generator):
            raise ConfigError("rng", f"must be a numpy.random.Generator, got {type(rng).__name__}")
        entropy = int(rng.integers(0, 2**63 - 1))
        self._states = {name: s.init_state(sensor_rng(entropy, name)) for name, s in self.sensors.items()}
        self._stale_view = None
        self._stale_ok = False
        self._pending.clear()
        self._last_advance = None

    def _plan(self, step_index: int) -> _Plan:
        phase = int(step_index) % self._cycle
        plan = self._plan_by_phase.get(phase)
        if plan is None:
            plan = _Plan.of(self._sensor_list, step_index)
            if len(self._plan_by_phase) < _MAX_PHASES:
                self._plan_by_phase[phase] = plan
        return plan

    def _measure(self, plain: Sequence[Sensor], rays: Sequence[Sensor], ctx: SensorContext,
                 states: dict[str, SensorState]) -> None:
        """Measure ``plain`` (each alone) and ``rays`` (ray casters: their rays in one batch), all due now,
        in ``ctx``."""
        pending = self._pending
        for sensor in plain:
            st = states[sensor.name]
            if pending:
                pending.pop(sensor.name, None)  # superseded: nobody saw it
            st.last = sensor.measure(ctx, st)
        if rays:
            requests = [s.ray_request(ctx) for s in rays]
            for sensor, req, hits in zip(rays, requests, cast_batched(ctx.raycaster, requests), strict=True):
                st = states[sensor.name]
                st.last = sensor.measure_hits(ctx, st, req, hits)

    def observe(self, step_index: int, ctx: SensorContext) -> Observation:
        """Measure the sensors due at physics step ``step_index`` (``step_index % period == 0``); the
        others keep their last reading with ``fresh=False``."""
        states = self._states
        if states is None:
            raise SimulationError("SensorSuite.observe called before reset(rng)")
        if self._pending:
            self._materialize_pending(states, except_due_at=step_index)
        plan = self._plan(step_index)
        if not plan.due and self._stale_ok:
            # Nothing due: every reading is the last one, marked stale; share one read-only mapping.
            view = self._stale_view
            if view is None:
                view = self._stale_view = MappingProxyType({name: st.last_stale for name, st in states.items()})
            return Observation(int(step_index), float(ctx.time_s), view)
        self._measure(plan.plain, plan.rays, ctx, states)
        readings: dict[str, Reading] = {
            name: (st.last if due else st.last_stale)
            for (name, st), due in zip(states.items(), plan.due_mask, strict=True)
        }
        self._stale_view = None
        self._stale_ok = True
        self._last_advance = None
        return Observation(int(step_index), float(ctx.time_s), readings)

    def advance(self, step_index: int, time_s: float, make_ctx: Callable[[], SensorContext], report_step: int) -> None:
        """What :meth:`observe` does to the sensors' state at physics step ``step_index``, for a step whose
        observation nobody sees (a simulator reports only the one at ``report_step``, the end of its
        control period). A ``deferrable`` sensor that is due again by ``report_step`` would have its
        reading replaced before anyone looked at it: it only makes the same random draws and state
        updates as a measurement (:meth:`Sensor.advance`); the rest is done only if this step's
        observation is asked for after all (:meth:`observation_after_advance`). The others measure as
        in :meth:`observe`. ``make_ctx()`` gives the context of this step; it is called only if needed."""
        states = self._states
        if states is None:
            raise SimulationError("SensorSuite.advance called before reset(rng)")
        measure: list[Sensor] = []
        pending = self._pending
        for sensor in self._plan(step_index).due:
            if sensor.deferrable and step_index + sensor.period_steps <= report_step:
                pending[sensor.name] = (int(step_index), make_ctx, sensor.advance(states[sensor.name]))
            else:
                measure.append(sensor)
        if measure:
            ctx = make_ctx()
            self._measure([s for s in measure if not s.uses_rays], [s for s in measure if s.uses_rays], ctx, states)
        self._stale_view = None
        self._stale_ok = False
        self._last_advance = (int(step_index), float(time_s))

    def _materialize_pending(self, states: dict[str, SensorState], except_due_at: int | None = None) -> None:
        """Turn the deferred measurements into readings (in their own step's context), except those of
        sensors due at ``except_due_at`` (about to be measured again)."""
        ctxs: dict[int, SensorContext] = {}
        for name, (k, make_ctx, token) in list(self._pending.items()):
            sensor = self.sensors[name]
            if except_due_at is not None and except_due_at % sensor.period_steps == 0:
                continue
            ctx = ctxs.get(k)
            if ctx is None:
                ctx = ctxs[k] = make_ctx()
            st = states[name]
            st.last = sensor.materialize(ctx, st, token)
            del self._pending[name]

    def observation_after_advance(self) -> Observation:
        """The observation :meth:`observe` would have returned at the last :meth:`advance` step (the
        deferred measurements completed): for a simulator that must report a step inside its control
        period (the physics diverged in the next one)."""
        states = self._states
        if states is None or self._last_advance is None:
            raise SimulationError("SensorSuite.observation_after_advance called without a preceding advance")
        step_index, time_s = self._last_advance
        self._materialize_pending(states)
        readings = {
            name: (st.last if step_index % self.sensors[name].period_steps == 0 else st.last_stale)
            for name, st in states.items()
        }
        self._stale_view = None
        self._stale_ok = True
        return Observation(step_index, time_s, readings)

    def observation_space(self) -> spaces.Dict:
        """gymnasium Dict space of :meth:`Observation.as_arrays`."""
        return spaces.Dict({name: s.space() for name, s in self.sensors.items()})

    def steps_until_due(self, step_index: int) -> int:
        """The n >= 1 such that ``step_index + n - 1`` is the first physics step at or after ``step_index``
        at which some sensor is due: a simulator whose state is at step ``step_index - 1`` can integrate n
        steps in one go and then observe. Returns a large number for an empty suite."""
        if not self.sensors:
            return 2**31
        k = int(step_index)
        phase = k % self._cycle
        n = self._until_due_by_phase.get(phase)
        if n is None:
            n = min((-k) % s.period_steps for s in self.sensors.values()) + 1
            if len(self._until_due_by_phase) < _MAX_PHASES:
                self._until_due_by_phase[phase] = n
        return n

    def period_steps(self, name: str) -> int:
        return self.sensors[name].period_steps
