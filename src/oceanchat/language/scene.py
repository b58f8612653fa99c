"""The scene summary: everything the high-level planner is told about the world.

It holds the vehicle's envelope (capabilities and limits), its pose, the named landmarks and
regions (id, kind, NED position, short description) and the canyon's entry and exit. It never holds
ground truth beyond what an operator would know (no bathymetry): the planners never read ground truth.

Build it with the plain constructors, from a JSON file (:func:`load_scene_json`, shape below) or from
a simulated world (:func:`scene_from_world`)::

    {"vehicle": {"position_m": [n, e, d], "heading_deg": h},
     "objects": [{"id": "reef_1", "kind": "coral_reef", "position_m": [n, e, d], "description": "..."}],
     "regions": [{"id": "canyon", "kind": "canyon", "entry_m": [n, e, d], "exit_m": [n, e, d]}]}

Positions are NED metres; headings are degrees clockwise from north in files, radians in objects.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError, ScenarioFileError, check_range
from oceanchat.core.frames import FloatArray, wrap_to_pi

_ID_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_\-.]{0,63}$")


@dataclass(frozen=True)
class VehicleEnvelope:
    """What the vehicle can do. Defaults: YSI EcoMapper (Iver2 hull) from the manufacturer's data
    as summarised in DESIGN.md: 100 m depth rating, up to ~2 m/s, cruise ~1.3 m/s (2.5 kn), ~8 h
    endurance. The minimum turning radius (~20 m) is of the order of Fossen's REMUS 100 (41 m turning
    diameter with 15° rudder at 1000 rpm), a vehicle of the same class; it cannot turn on the spot."""

    name: str = "ecomapper"
    depth_rating_m: float = 100.0
    max_speed_m_s: float = 2.0
    cruise_speed_m_s: float = 1.3
    min_turning_radius_m: float = 20.0
    endurance_h: float = 8.0
    can_reverse: bool = False
    has_camera: bool = True

    def __post_init__(self) -> None:
        check_range("vehicle.depth_rating_m", self.depth_rating_m, 0.0, 11000.0, "m")
        check_range("vehicle.max_speed_m_s", self.max_speed_m_s, 0.01, 50.0, "m/s")
        check_range("vehicle.cruise_speed_m_s", self.cruise_speed_m_s, 0.01, self.max_speed_m_s, "m/s")
        check_range("vehicle.min_turning_radius_m", self.min_turning_radius_m, 0.0, 1000.0, "m")
        check_range("vehicle.endurance_h", self.endurance_h, 0.0, 1000.0, "h")

    @property
    def max_range_m(self) -> float:
        """Distance covered at cruise speed over the whole endurance (metres)."""
        return self.cruise_speed_m_s * self.endurance_h * 3600.0


@dataclass(frozen=True)
class Landmark:
    """A named object the operator can refer to. ``position_ned_m`` is (north, east, down) in metres;
    ``radius_m`` its horizontal extent from that point (half its charted length; 0 when unknown), which
    sets the standoff distance of an approach or an orbit."""

    id: str
    kind: str
    position_ned_m: FloatArray
    description: str = ""
    radius_m: float = 0.0
    height_m: float = 0.0

    def __post_init__(self) -> None:
        _check_id(f"objects[{self.id!r}].id", self.id)
        check_range(f"objects[{self.id!r}].height_m", float(self.height_m), 0.0, 10_000.0, "m")
        check_range(f"objects[{self.id!r}].radius_m", float(self.radius_m), 0.0, 10_000.0, "m")
        object.__setattr__(self, "position_ned_m", _vec3(f"objects[{self.id!r}].position_m", self.position_ned_m))


@dataclass(frozen=True)
class Region:
    """A named region (e.g. the canyon) with optional entry and exit points (NED metres). ``names``: what the
    region is also called, e.g. the route a scenario's description names ("the Laccadive plateau", "the
    Strait of Juan de Fuca"), so that an operator may say "cross the plateau"."""

    id: str
    kind: str
    entry_ned_m: FloatArray | None = None
    exit_ned_m: FloatArray | None = None
    description: str = ""
    names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        _check_id(f"regions[{self.id!r}].id", self.id)
        if self.entry_ned_m is not None:
            object.__setattr__(self, "entry_ned_m", _vec3(f"regions[{self.id!r}].entry_m", self.entry_ned_m))
        if self.exit_ned_m is not None:
            object.__setattr__(self, "exit_ned_m", _vec3(f"regions[{self.id!r}].exit_m", self.exit_ned_m))
        if not isinstance(self.names, tuple | list) or not all(isinstance(n, str) for n in self.names):
            raise ConfigError(f"regions[{self.id!r}].names", f"got {self.names!r}; must be a list of strings")
        object.__setattr__(self, "names", tuple(self.names))

    @property
    def center_ned_m(self) -> FloatArray | None:
        pts = [p for p in (self.entry_ned_m, self.exit_ned_m) if p is not None]
        return np.mean(pts, axis=0) if pts else None


@dataclass(frozen=True)
class SceneSummary:
    """What the planner knows: vehicle envelope and pose, landmarks, regions (static for one command).

    ``position_ned_m`` is the vehicle's position (NED metres), ``heading_rad`` its yaw (clockwise from
    north, radians).
    """

    position_ned_m: FloatArray
    heading_rad: float
    landmarks: tuple[Landmark, ...] = ()
    regions: tuple[Region, ...] = ()
    envelope: VehicleEnvelope = field(default_factory=VehicleEnvelope)
    scenario_id: str | None = None
    #: How far the camera sees in this water (m), from the site's declared water type; None: unknown.
    visibility_m: float | None = None
    #: The depth the operator plans the vehicle to work at (m), from the mission brief; None: not given.
    operating_depth_m: float | None = None
    #: The operating area (n_min, n_max, e_min, e_max) in metres: where the vehicle may go; None: unbounded.
    operating_area_ne_m: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "position_ned_m", _vec3("vehicle.position_m", self.position_ned_m))
        h = float(self.heading_rad)
        if not math.isfinite(h):
            raise ConfigError("vehicle.heading_deg", f"got {self.heading_rad!r}; must be a finite number")
        object.__setattr__(self, "heading_rad", float(wrap_to_pi(h)))
        object.__setattr__(self, "landmarks", tuple(self.landmarks))
        object.__setattr__(self, "regions", tuple(self.regions))
        ids = [lm.id for lm in self.landmarks] + [r.id for r in self.regions]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ConfigError("objects", f"duplicate ids {dup}; every object and region needs its own id")
        check_range("vehicle.position_m[2] (depth)", float(self.position_ned_m[2]), -1.0,
                    self.envelope.depth_rating_m, "m")

    # -- look-ups --
    @property
    def heading_deg(self) -> float:
        """Heading in degrees in [0, 360)."""
        return math.degrees(self.heading_rad) % 360.0

    def landmark(self, landmark_id: str) -> Landmark | None:
        return next((lm for lm in self.landmarks if lm.id == landmark_id), None)

    def region(self, region_id: str) -> Region | None:
        return next((r for r in self.regions if r.id == region_id), None)

    def canyons(self) -> tuple[Region, ...]:
        return tuple(r for r in self.regions if r.kind == "canyon")

    def ids(self) -> set[str]:
        return {lm.id for lm in self.landmarks} | {r.id for r in self.regions}

    def at_label(self, tolerance_m: float = 30.0) -> str | None:
        """'canyon_entry' when the vehicle is within ``tolerance_m`` (horizontally) of a canyon entry."""
        for r in self.canyons():
            if r.entry_ned_m is not None and _hdist(r.entry_ned_m, self.position_ned_m) <= tolerance_m:
                return "canyon_entry"
        return None

    def digest(self) -> str:
        """A short stable hash of the scene (used to key recorded LLM answers)."""
        blob = json.dumps(scene_to_dict(self), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


def _hdist(a: FloatArray, b: FloatArray) -> float:
    return float(math.hypot(a[0] - b[0], a[1] - b[1]))


def _check_id(field_name: str, value: Any) -> None:
    if not isinstance(value, str) or not _ID_RE.match(value):
        raise ConfigError(field_name, f"got {value!r}; an id is a letter then up to 63 letters, digits, _ - .")


def _vec3(field_name: str, value: Any) -> FloatArray:
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ConfigError(field_name, f"got {value!r}; must be three numbers [north_m, east_m, down_m]") from exc
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ConfigError(field_name, f"got {value!r}; must be three finite numbers [north_m, east_m, down_m]")
    return arr


# --- JSON ------------------------------------------------------------------------------------------


def scene_from_dict(data: Any, envelope: VehicleEnvelope | None = None) -> SceneSummary:
    """Build a scene from the JSON shape in the module docstring. Raises ScenarioFileError."""
    if not isinstance(data, dict):
        raise ScenarioFileError("scene", f"must be a JSON object, got {type(data).__name__}")
    try:
        vehicle = data.get("vehicle")
        if not isinstance(vehicle, dict):
            raise ScenarioFileError("vehicle", "missing or not an object; needs position_m and heading_deg")
        if "position_m" not in vehicle:
            raise ScenarioFileError("vehicle.position_m", "missing; give [north_m, east_m, down_m]")
        heading = vehicle.get("heading_deg", 0.0)
        if isinstance(heading, bool) or not isinstance(heading, int | float):
            raise ScenarioFileError("vehicle.heading_deg", f"got {heading!r}; must be a number of degrees")
        env = envelope or VehicleEnvelope()
        if "envelope" in data:
            env_d = data["envelope"]
            if not isinstance(env_d, dict):
                raise ScenarioFileError("envelope", "must be an object")
            allowed = set(VehicleEnvelope.__dataclass_fields__)
            unknown = set(env_d) - allowed
            if unknown:
                raise ScenarioFileError("envelope", f"unknown fields {sorted(unknown)}; allowed {sorted(allowed)}")
            env = VehicleEnvelope(**env_d)
        landmarks = []
        for i, obj in enumerate(_list(data, "objects")):
            if not isinstance(obj, dict) or "id" not in obj or "position_m" not in obj:
                raise ScenarioFileError(f"objects[{i}]", "needs at least id and position_m")
            landmarks.append(
                Landmark(
                    id=obj["id"],
                    kind=str(obj.get("kind", "object")),
                    position_ned_m=obj["position_m"],
                    description=str(obj.get("description", "")),
                    radius_m=float(obj.get("radius_m", 0.0)),
                    height_m=float(obj.get("height_m", 0.0)),
                )
            )
        regions = []
        for i, reg in enumerate(_list(data, "regions")):
            if not isinstance(reg, dict) or "id" not in reg:
                raise ScenarioFileError(f"regions[{i}]", "needs at least id")
            regions.append(
                Region(
                    id=reg["id"],
                    kind=str(reg.get("kind", "area")),
                    entry_ned_m=reg.get("entry_m"),
                    exit_ned_m=reg.get("exit_m"),
                    description=str(reg.get("description", "")),
                    names=reg.get("names", ()),
                )
            )
        return SceneSummary(
            position_ned_m=vehicle["position_m"],
            heading_rad=math.radians(float(heading)),
            landmarks=tuple(landmarks),
            regions=tuple(regions),
            envelope=env,
            scenario_id=data.get("scenario_id"),
        )
    except ScenarioFileError:
        raise
    except ConfigError as exc:
        raise ScenarioFileError(exc.field, str(exc).split(": ", 1)[-1]) from exc


def _list(data: dict[str, Any], key: str) -> list[Any]:
    value = data.get(key, [])
    if not isinstance(value, list):
        raise ScenarioFileError(key, f"must be a list, got {type(value).__name__}")
    return value


def load_scene_json(path: str | Path, envelope: VehicleEnvelope | None = None) -> SceneSummary:
    """Read a scene summary JSON file. Raises ScenarioFileError naming the file and field."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioFileError(str(p), f"cannot read the scene file ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise ScenarioFileError(str(p), "the scene file is not UTF-8 text") from exc
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScenarioFileError(str(p), f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from exc
    return scene_from_dict(data, envelope)


def scene_to_dict(scene: SceneSummary) -> dict[str, Any]:
    """The JSON shape of :func:`scene_from_dict` (plus the envelope), for prompts and files."""

    def v(a: FloatArray | None) -> list[float] | None:
        return None if a is None else [round(float(x), 3) for x in a]

    env = scene.envelope
    return {
        "scenario_id": scene.scenario_id,
        "vehicle": {"position_m": v(scene.position_ned_m), "heading_deg": round(scene.heading_deg, 3)},
        "envelope": {k: getattr(env, k) for k in VehicleEnvelope.__dataclass_fields__},
        "objects": [
            {"id": lm.id, "kind": lm.kind, "position_m": v(lm.position_ned_m), "description": lm.description}
            | ({"radius_m": round(float(lm.radius_m), 3)} if lm.radius_m > 0.0 else {})
            | ({"height_m": round(float(lm.height_m), 3)} if lm.height_m > 0.0 else {})
            for lm in scene.landmarks
        ],
        "regions": [
            {k: val for k, val in (("id", r.id), ("kind", r.kind), ("entry_m", v(r.entry_ned_m)),
                                   ("exit_m", v(r.exit_ned_m)), ("description", r.description),
                                   ("names", list(r.names) or None)) if val is not None}
            for r in scene.regions
        ],
    }


# --- from the simulated world ------------------------------------------------------------------------


def envelope_from_vehicle_params(vehicle_params: Any, base: VehicleEnvelope | None = None) -> VehicleEnvelope:
    """Take ``depth_rating_m``, ``max_speed_m_s``, ``cruise_speed_m_s`` (and ``min_turning_radius_m``,
    ``endurance_h`` if present) from a vehicle preset; the rest from ``base`` (EcoMapper defaults)."""
    base = base or VehicleEnvelope()
    if vehicle_params is None:
        return base
    kw: dict[str, Any] = {}
    for name in ("name", "depth_rating_m", "max_speed_m_s", "cruise_speed_m_s", "min_turning_radius_m",
                 "endurance_h"):
        val = getattr(vehicle_params, name, None)
        if val is not None:
            kw[name] = val if name == "name" else float(val)
    fields = {k: getattr(base, k) for k in VehicleEnvelope.__dataclass_fields__}
    fields.update(kw)
    return VehicleEnvelope(**fields)


def scene_from_world(world: Any, vehicle_params: Any = None) -> SceneSummary:
    """Summarise a ``oceanchat.world.World`` for the planner: its landmarks (id, kind, position,
    description), the canyon's entry and exit (``entry_ned_m`` / ``exit_ned_m``; no region when the
    world has no exit, i.e. open water), and the start pose. Bathymetry is deliberately left out."""
    landmarks = tuple(
        Landmark(id=str(lm.id), kind=str(lm.kind), position_ned_m=lm.position_ned_m,
                 description=str(getattr(lm, "description", "") or ""),
                 radius_m=0.5 * float(np.hypot(*np.asarray(getattr(lm, "size_m", (0.0, 0.0, 0.0)), float)[:2])),
                 height_m=float(np.asarray(getattr(lm, "size_m", (0.0, 0.0, 0.0)), float)[2]))
        for lm in getattr(world, "landmarks", ())
    )
    regions: tuple[Region, ...] = ()
    entry = getattr(world, "entry_ned_m", None)
    exit_ = getattr(world, "exit_ned_m", None)
    if exit_ is not None:
        spec = getattr(world, "spec", None)
        regions = (Region(id="canyon", kind="canyon", entry_ned_m=entry, exit_ned_m=exit_,
                          description="canyon of unknown shape; only its entry and exit are known",
                          names=route_names(str(getattr(spec, "description", "") or ""))),)
    return SceneSummary(
        position_ned_m=world.start_position_ned_m,
        heading_rad=float(world.start_yaw_rad),
        landmarks=landmarks,
        regions=regions,
        envelope=envelope_from_vehicle_params(vehicle_params),
        scenario_id=getattr(world, "scenario_id", None),
        visibility_m=_visibility(getattr(world, "water_type", None)),
        operating_depth_m=(float(world.operating_depth_m) if getattr(world, "operating_depth_m", None) is not None
                           else None),
        operating_area_ne_m=_area(world),
    )


_ROUTE_RE = re.compile(r"^\s*(?:transit|cross|traverse|navigate|run|fly|explore)\s+(?:through\s+|across\s+|along\s+)?"
                       r"(?:the\s+|an?\s+)?(?P<phrase>[^(;:]+)", re.IGNORECASE)
_ROUTE_END_RE = re.compile(r"\s*(?:,\s*(?:still|with|against|from)\b|\b(?:between|against|with|from|in|at|under|"
                           r"towards|to|via|past|and)\b).*$", re.IGNORECASE)


def route_names(description: str) -> tuple[str, ...]:
    """The route a scenario's description names by a proper name, lower case: 'Cross the Laccadive plateau
    between ...' -> ('laccadive plateau',), 'Transit the Strait of Juan de Fuca (...)' -> ('strait of juan de
    fuca',); none for a common noun alone ('Transit a 2 km canyon ...': the region's kind says it)."""
    m = _ROUTE_RE.match(description)
    if m is None:
        return ()
    phrase = _ROUTE_END_RE.sub("", m.group("phrase")).strip(" ,.")
    words = phrase.split()
    if not words or not any(w[:1].isupper() for w in words):
        return ()
    return (" ".join(words).lower(),)


def _area(world: Any) -> tuple[float, float, float, float] | None:
    """The operating area of a site: the extent of its chart (the bathymetry's bounds)."""
    b = getattr(world, "bathymetry", None)
    if b is None or not hasattr(b, "bounds"):
        return None
    n0, n1, e0, e1 = b.bounds
    return (float(n0), float(n1), float(e0), float(e1))


def _visibility(water_type: str | None) -> float | None:
    """The camera's visibility range in the declared water type (None when unknown)."""
    if not water_type:
        return None
    from oceanchat.sensors.optics import visibility_range_m

    return float(visibility_range_m(str(water_type)))


def scene_from_scenario(scenario_id: str, preset: str = "ecomapper") -> SceneSummary:
    """Build the scene of a registered scenario (needs the world layer; the vehicle preset is
    optional: without the vehicle layer the EcoMapper defaults are used)."""
    import importlib

    try:
        world_mod = importlib.import_module("oceanchat.world")
        build_world, get_scenario = world_mod.build_world, world_mod.get_scenario
    except (ImportError, AttributeError) as exc:
        raise ConfigError("--scenario", "the world layer (oceanchat.world) is not available; use --scene FILE") from exc
    world = build_world(get_scenario(scenario_id), seed=0)
    params = None
    try:
        params = importlib.import_module("oceanchat.vehicle").load_preset(preset)
    except (ImportError, AttributeError):
        params = None
    return scene_from_world(world, params)
