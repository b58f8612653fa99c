"""Run-time check of the first rule (DESIGN.md): nothing reachable from a pilot is ground truth.

:func:`find_reachable` walks an object graph from a root (instance attributes: ``__dict__`` and
``__slots__``, so dataclass fields too; lists, tuples, sets, dicts and mapping proxies; bound methods'
``__self__``; functions' closure cells, defaults and attributes; ``functools.partial``'s function,
arguments and keywords) breadth first, with a visited set and bounds on depth and on the number of
objects, and reports the path to every object a check flags. It does not call properties or methods,
and it does not enter modules, classes, or a function's globals (a module reaches everything; module
state is banned by the conventions anyway), nor NumPy arrays of numbers.

:func:`truth_types` lists the classes whose instances are ground truth: the world (terrain, bathymetry,
its landmarks (the scene summary has its own), current fields and their states, the ray caster, the
scenario spec that generates them), the simulator
and its truth record, and the simulated sensors themselves (they read the true state to measure; the
executive gets their readings, never the sensors). :func:`audit_pilot` runs the walk from a pilot and
its mission context, and also flags an observation that carries a reading of a truth sensor (a
``LocationSensor``: the true position).
"""

from __future__ import annotations

import functools
import types
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

# Kinds of simulated sensor whose readings are ground truth (DESIGN.md; sensors/config.py LocationSpec).
TRUTH_SENSOR_KINDS = frozenset({"LocationSensor"})

# Objects of these third-party packages are not entered: they hold no OceanChat objects of their own
# (compiled kernels, arrays, optimisers) and some are very large graphs.
_OPAQUE_MODULES = ("numpy", "numba", "llvmlite", "scipy", "_io", "io", "threading", "logging")
_ATOMS = (type(None), bool, int, float, complex, str, bytes, bytearray, range, slice, np.generic, Enum)


def truth_types() -> tuple[type, ...]:
    """The classes whose instances are ground truth (imported here, on the truth side, on first call)."""
    from oceanchat.sensors.base import Sensor, SensorContext
    from oceanchat.sensors.suite import SensorSuite
    from oceanchat.sim.simulator import GroundTruth, Simulator
    from oceanchat.world import currents
    from oceanchat.world.bathymetry import Bathymetry
    from oceanchat.world.landmarks import Landmark
    from oceanchat.world.raycast import RayCaster
    from oceanchat.world.scenario import ScenarioSpec
    from oceanchat.world.world import World

    current_types = (
        currents.CurrentField, currents.CurrentState, currents.UniformCurrent, currents.StratifiedCurrent,
        currents.LambOseenVortex, currents.DoubleGyre, currents.MeanderingJet, currents.GaussMarkovTurbulence,
    )
    return (World, Bathymetry, Landmark, RayCaster, ScenarioSpec, *current_types, Simulator, GroundTruth, SensorSuite,
            Sensor, SensorContext)


@dataclass(frozen=True)
class Finding:
    """One forbidden object: where it was reached (``pilot.planner.items[2].world``) and what it is."""

    path: str
    what: str

    def __str__(self) -> str:
        return f"{self.path}: {self.what}"


@dataclass(frozen=True)
class AuditReport:
    """What a walk found. ``complete`` is False when a bound (depth or object count) cut it short, so that
    a clean report on a cut walk is not read as proof."""

    findings: tuple[Finding, ...]
    visited: int
    complete: bool

    @property
    def ok(self) -> bool:
        return not self.findings

    def __str__(self) -> str:
        head = f"{len(self.findings)} forbidden object(s) in {self.visited} visited" + (
            "" if self.complete else " (walk cut short by its bounds)")
        return "\n".join([head, *("  " + str(f) for f in self.findings)])


Check = Callable[[Any], str | None]


def type_check(forbidden: tuple[type, ...]) -> Check:
    """A check that flags instances of ``forbidden`` (by class name and module)."""

    def check(obj: Any) -> str | None:
        if isinstance(obj, forbidden):
            t = type(obj)
            return f"a {t.__module__}.{t.__qualname__}"
        return None

    return check


def _slot_names(t: type) -> Iterator[str]:
    for klass in t.__mro__:
        slots = klass.__dict__.get("__slots__", ())
        for s in (slots,) if isinstance(slots, str) else slots:
            if s in ("__dict__", "__weakref__"):
                continue
            if s.startswith("__") and not s.endswith("__"):  # a private slot is stored name-mangled
                s = f"_{klass.__name__.lstrip('_')}{s}"
            yield s


def _cell(cell: Any) -> tuple[bool, Any]:
    try:
        return True, cell.cell_contents
    except ValueError:  # an empty cell (a variable not yet bound)
        return False, None


def _children(obj: Any) -> Iterable[tuple[str, Any]]:
    """(path suffix, child) pairs of one object."""
    if isinstance(obj, dict | types.MappingProxyType):
        for k, v in list(obj.items()):
            yield f"[{k!r}]", v
            if not isinstance(k, _ATOMS):
                yield f".<key {k!r}>", k
    elif isinstance(obj, list | tuple | deque):
        for i, v in enumerate(obj):
            yield f"[{i}]", v
    elif isinstance(obj, set | frozenset):
        for i, v in enumerate(list(obj)):
            yield f".<element {i}>", v
    elif isinstance(obj, np.ndarray):
        if obj.dtype == object:
            for i, v in enumerate(obj.flat):
                yield f".flat[{i}]", v
        return
    if isinstance(obj, types.MethodType):
        yield ".__self__", obj.__self__
        yield ".__func__", obj.__func__
        return
    if isinstance(obj, types.BuiltinMethodType):
        if not isinstance(obj.__self__, types.ModuleType):
            yield ".__self__", obj.__self__
        return
    if isinstance(obj, types.FunctionType):
        for name, cell in zip(obj.__code__.co_freevars, obj.__closure__ or (), strict=False):
            bound, value = _cell(cell)
            if bound:
                yield f".<closure {name}>", value
        if obj.__defaults__:
            yield ".__defaults__", obj.__defaults__
        if obj.__kwdefaults__:
            yield ".__kwdefaults__", obj.__kwdefaults__
    if isinstance(obj, functools.partial):
        yield ".func", obj.func
        yield ".args", obj.args
        yield ".keywords", obj.keywords
    d = getattr(obj, "__dict__", None)
    if isinstance(d, dict):
        for k, v in list(d.items()):
            yield f".{k}", v
    for s in _slot_names(type(obj)):
        try:
            v = object.__getattribute__(obj, s)
        except AttributeError:  # an unset slot
            continue
        yield f".{s}", v


def _opaque(obj: Any) -> bool:
    if isinstance(obj, _ATOMS) or isinstance(obj, type | types.ModuleType | types.CodeType | types.FrameType):
        return True
    if isinstance(obj, np.ndarray):
        return obj.dtype != object
    mod = type(obj).__module__ or ""
    return mod.split(".", 1)[0] in _OPAQUE_MODULES


def find_reachable(
    root: Any,
    check: Check,
    *,
    name: str = "root",
    max_depth: int = 64,
    max_objects: int = 200_000,
) -> AuditReport:
    """Walk from ``root`` (breadth first: each reported path is a shortest one) and report every object
    that ``check`` flags (it returns a description, or None). A flagged object is not entered."""
    seen: set[int] = set()
    keep: list[Any] = []  # hold every visited object, so that no id is reused during the walk
    queue: deque[tuple[Any, str, int]] = deque([(root, name, 0)])
    findings: list[Finding] = []
    complete = True
    while queue:
        obj, path, depth = queue.popleft()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        keep.append(obj)
        what = check(obj)
        if what is not None:
            findings.append(Finding(path, what))
            continue
        if _opaque(obj):
            continue
        if depth >= max_depth or len(seen) >= max_objects:
            complete = False
            continue
        for suffix, child in _children(obj):
            if id(child) not in seen and not isinstance(child, _ATOMS):
                queue.append((child, path + suffix, depth + 1))
    return AuditReport(tuple(findings), len(seen), complete)


def observation_check(truth_sensor_names: Iterable[str]) -> Check:
    """A check that flags a sensor :class:`~oceanchat.sensors.suite.Observation` carrying a reading of
    one of ``truth_sensor_names``."""
    from oceanchat.sensors.suite import Observation

    names = frozenset(truth_sensor_names)

    def check(obj: Any) -> str | None:
        if names and isinstance(obj, Observation):
            bad = sorted(names.intersection(obj.readings))
            if bad:
                return f"an observation with truth-sensor readings {bad}"
        return None

    return check


def truth_sensor_names(sensor_kinds: Mapping[str, str]) -> list[str]:
    """The names, among ``{sensor name: kind}``, of sensors whose readings are ground truth."""
    return sorted(n for n, k in sensor_kinds.items() if k in TRUTH_SENSOR_KINDS)


def audit_pilot(pilot: Any, ctx: Any, sensor_kinds: Mapping[str, str] | None = None, **bounds: int) -> AuditReport:
    """Walk from a pilot and its mission context: no instance of :func:`truth_types` may be reachable,
    nor an observation with a reading of a truth sensor (``sensor_kinds``: ``{name: kind}`` of the
    simulator's suite, e.g. ``{n: s.kind for n, s in sim.sensors.sensors.items()}``)."""
    by_type = type_check(truth_types())
    by_obs = observation_check(truth_sensor_names(sensor_kinds or {}))

    def check(obj: Any) -> str | None:
        return by_type(obj) or by_obs(obj)

    reports = [find_reachable(pilot, check, name="pilot", **bounds), find_reachable(ctx, check, name="ctx", **bounds)]
    return AuditReport(
        tuple(f for r in reports for f in r.findings),
        sum(r.visited for r in reports),
        all(r.complete for r in reports),
    )
