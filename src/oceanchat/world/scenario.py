"""Declarative scenarios: TOML files with versioned ids (``canyon-v0``) validated by a pydantic schema.

The registry is the set of ``*.toml`` files in ``oceanchat/world/scenarios/`` (a file's stem must be
its id). :func:`load_scenario_file` reads a user's file. Every problem (malformed TOML, unknown key,
wrong type, out-of-range number) raises :class:`~oceanchat.core.errors.ScenarioFileError` with a
one-line message naming the file and the field, e.g.
``canyon-v0.toml: world.min_width_m: must be >= 60 (got 20)``.

Angles are degrees in the files (``yaw_deg``, ``heading``, ``heading_deg``) and radians in code.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from oceanchat.core.errors import ConfigError, ParameterRangeError, ScenarioFileError, ScenarioNotFoundError
from oceanchat.world.canyon import CanyonParams, canyon_preset
from oceanchat.world.landmarks import LandmarkKind, ShapeName

if TYPE_CHECKING:
    from oceanchat.world.dem import AuvScale

ID_PATTERN = r"^[a-z0-9][a-z0-9-]*-v[0-9]+$"
Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]


def jerlov_water_types() -> tuple[str, ...]:
    """Jerlov water types that the ``jerlov`` package has data for (any source), in its order."""
    import jerlov

    seen: list[str] = []
    for src in jerlov.SOURCES.values():
        for t in src.water_types:
            if t not in seen:
                seen.append(t)
    return tuple(seen)


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# ----------------------------------------------------------------------------------------- worlds
class ProceduralCanyonWorld(_Model):
    """A procedural canyon: a preset plus overrides of any :class:`CanyonParams` field."""

    kind: Literal["procedural_canyon"]
    preset: Literal["easy", "medium", "hard"] = "medium"
    length_m: float | None = None
    min_width_m: float | None = None
    max_width_m: float | None = None
    max_heading_deviation_deg: float | None = None
    min_bend_radius_m: float | None = None
    wall_slope_deg: float | None = None
    roughness_amplitude_m: float | None = None
    roughness_octaves: int | None = None
    roughness_wavelength_m: float | None = None
    floor_depth_m: float | None = None
    rim_depth_m: float | None = None
    operating_depth_m: float | None = None
    n_boulders: int | None = None
    boulder_size_m: float | None = None
    n_outcrops: int | None = None
    outcrop_size_m: float | None = None
    resolution_m: float | None = None
    lead_m: float | None = None

    def canyon_params(self) -> CanyonParams:
        """The preset with the overrides applied (ConfigError names the bad field)."""
        overrides = {k: v for k, v in self.model_dump(exclude={"kind", "preset"}).items() if v is not None}
        return canyon_preset(self.preset).with_overrides(**overrides)


class RealBathymetryWorld(_Model):
    """Real bathymetry at AUV scale: ``source`` names a region of :data:`oceanchat.world.bathymetry_sources.SOURCES`
    (see :func:`oceanchat.world.dem.juan_de_fuca` and :func:`~oceanchat.world.bathymetry_sources.lakshadweep`)."""

    kind: Literal["real_bathymetry"]
    source: Literal["juan_de_fuca", "lakshadweep"] = "juan_de_fuca"
    extent_east_m: float = Field(3000.0, ge=1000.0, le=6000.0)
    resolution_m: float = Field(4.0, ge=2.0, le=10.0)
    max_depth_m: float = Field(90.0, ge=20.0, le=100.0)
    detail_amplitude_m: float = Field(1.0, ge=0.0, le=5.0)
    min_width_m: float = Field(60.0, ge=60.0, le=300.0)
    #: The depth the transit is flown at, declared as an operator picks it from the chart (the planners
    #: read it from the scene summary); the world checks it against the seabed when it is built.
    operating_depth_m: float = Field(..., ge=1.0, le=100.0)

    def auv_scale(self) -> AuvScale:
        """How the region is shrunk to AUV scale (:class:`oceanchat.world.dem.AuvScale`)."""
        from oceanchat.world.dem import AuvScale

        return AuvScale(self.extent_east_m, self.resolution_m, self.max_depth_m, self.detail_amplitude_m,
                        self.min_width_m, self.operating_depth_m)


class OpenWaterWorld(_Model):
    """A flat, slightly rough seabed centred on the origin; no entry or exit."""

    kind: Literal["open_water"]
    seabed_depth_m: float = Field(40.0, ge=5.0, le=100.0)
    extent_north_m: float = Field(600.0, ge=50.0, le=3000.0)
    extent_east_m: float = Field(600.0, ge=50.0, le=3000.0)
    resolution_m: float = Field(4.0, ge=1.0, le=10.0)
    roughness_amplitude_m: float = Field(0.5, ge=0.0, le=5.0)
    operating_depth_m: float = Field(20.0, ge=1.0, le=100.0)

    @model_validator(mode="after")
    def _depths(self) -> OpenWaterWorld:
        if self.operating_depth_m > self.seabed_depth_m - 2.0:
            raise ValueError(
                f"operating_depth_m ({self.operating_depth_m:g}) must be at least 2 m above the seabed "
                f"({self.seabed_depth_m:g} m)"
            )
        return self


class DemFileWorld(_Model):
    """Bathymetry from a user's DEM file (see :func:`oceanchat.world.dem.load_dem`); the route is the
    straight line from ``entry_ne_m`` to ``exit_ne_m`` when both are given. A relative ``path`` is
    resolved against the scenario file's folder."""

    kind: Literal["dem_file"]
    path: str
    spacing_m: float | None = Field(None, gt=0.0)
    resolution_m: float | None = Field(None, gt=0.0)
    positive: Literal["up", "down"] | None = None
    variable: str | None = None
    operating_depth_m: float = Field(..., ge=1.0, le=100.0)
    entry_ne_m: Vec2 | None = None
    exit_ne_m: Vec2 | None = None


WorldSpec = Annotated[
    ProceduralCanyonWorld | RealBathymetryWorld | OpenWaterWorld | DemFileWorld, Field(discriminator="kind")
]


# ---------------------------------------------------------------------------------- landmarks
class LandmarkSpec(_Model):
    """A landmark: ``position_ned_m``, or ``position_ne_m`` to rest it on the seabed (its lowest point
    ``altitude_m`` above the seabed). Kind defaults fill size, shape, albedo and description."""

    id: str = Field(..., min_length=1)
    kind: LandmarkKind
    position_ned_m: Vec3 | None = None
    position_ne_m: Vec2 | None = None
    altitude_m: float = Field(0.0, ge=-50.0, le=100.0)
    yaw_deg: float = Field(0.0, ge=-360.0, le=360.0)
    size_m: Vec3 | None = None
    shape: ShapeName | None = None
    albedo_rgb: Vec3 | None = None
    description: str | None = None

    @model_validator(mode="after")
    def _one_position(self) -> LandmarkSpec:
        if (self.position_ned_m is None) == (self.position_ne_m is None):
            raise ValueError("give exactly one of position_ned_m or position_ne_m")
        return self


# ------------------------------------------------------------------------------------ currents
class UniformSpec(_Model):
    kind: Literal["uniform"]
    velocity_ned_m_s: Vec3

    @field_validator("velocity_ned_m_s")
    @classmethod
    def _speed(cls, v: Vec3) -> Vec3:
        if max(abs(x) for x in v) > 3.0:
            raise ValueError(f"each component must be within ±3 m/s (got {list(v)})")
        return v


class StratifiedSpec(_Model):
    kind: Literal["stratified"]
    depths_m: list[float] = Field(..., min_length=1)
    velocities_ne_m_s: list[Vec2] = Field(..., min_length=1)


class VortexSpec(_Model):
    """Lamb–Oseen vortex; the centre is ``centre_ne_m`` or a fraction (0–1) of the way along the route."""

    kind: Literal["vortex"]
    centre_ne_m: Vec2 | None = None
    centre_route_fraction: float | None = Field(None, ge=0.0, le=1.0)
    core_radius_m: float = Field(..., ge=1.0, le=1e5)
    peak_speed_m_s: float = Field(..., ge=0.0, le=3.0)
    clockwise: bool = True

    @model_validator(mode="after")
    def _one_centre(self) -> VortexSpec:
        if (self.centre_ne_m is None) == (self.centre_route_fraction is None):
            raise ValueError("give exactly one of centre_ne_m or centre_route_fraction")
        return self


class DoubleGyreSpec(_Model):
    kind: Literal["double_gyre"]
    origin_ne_m: Vec2 = (0.0, 0.0)
    length_scale_m: float = Field(..., ge=1.0, le=1e6)
    peak_speed_m_s: float = Field(..., ge=0.0, le=3.0)
    epsilon: float = Field(0.25, ge=0.0, le=0.5)
    period_s: float = Field(600.0, ge=1.0, le=1e7)


class MeanderingJetSpec(_Model):
    kind: Literal["meandering_jet"]
    origin_ne_m: Vec2 = (0.0, 0.0)
    heading_deg: float = Field(90.0, ge=-360.0, le=360.0)
    peak_speed_m_s: float = Field(..., ge=0.0, le=3.0)
    half_width_m: float = Field(..., ge=1.0, le=1e6)
    meander_amplitude_m: float = Field(0.0, ge=0.0, le=1e6)
    wavelength_m: float = Field(1000.0, ge=1.0, le=1e7)
    phase_speed_m_s: float = Field(0.0, ge=-3.0, le=3.0)


class TurbulenceSpec(_Model):
    kind: Literal["turbulence"]
    sigma_ned_m_s: Vec3
    correlation_time_s: float = Field(30.0, ge=0.01, le=1e6)

    @field_validator("sigma_ned_m_s")
    @classmethod
    def _sigma(cls, v: Vec3) -> Vec3:
        if min(v) < 0.0 or max(v) > 1.0:
            raise ValueError(f"each component must be within [0, 1] m/s (got {list(v)})")
        return v


CurrentSpec = Annotated[
    UniformSpec | StratifiedSpec | VortexSpec | DoubleGyreSpec | MeanderingJetSpec | TurbulenceSpec,
    Field(discriminator="kind"),
]


# ------------------------------------------------------------------------------- the rest
class WaterSpec(_Model):
    jerlov_type: str = "II"

    @field_validator("jerlov_type")
    @classmethod
    def _known(cls, v: str) -> str:
        known = jerlov_water_types()
        if v not in known:
            raise ValueError(f"unknown Jerlov water type {v!r}; known: {', '.join(known)}")
        return v


class VehicleSpec(_Model):
    """``start``: "entry" or an NED position [m]; ``heading``: "toward_exit" or degrees from north."""

    preset: str = Field("ecomapper", min_length=1)
    start: Literal["entry"] | Vec3 = "entry"
    heading: Literal["toward_exit"] | float = "toward_exit"


class SimSpec(_Model):
    physics_hz: int = Field(50, ge=1, le=1000)
    control_hz: int = Field(10, ge=1, le=1000)

    @model_validator(mode="after")
    def _divides(self) -> SimSpec:
        if self.physics_hz % self.control_hz:
            raise ValueError(f"control_hz ({self.control_hz}) must divide physics_hz ({self.physics_hz})")
        return self


class ScenarioSpec(_Model):
    """A scenario: world, landmarks, currents, water, vehicle, sensors (passed through), rates, mission."""

    id: str = Field(..., pattern=ID_PATTERN)
    description: str = ""
    world: WorldSpec
    landmarks: list[LandmarkSpec] = Field(default_factory=list)
    current: list[CurrentSpec] = Field(default_factory=list)
    water: WaterSpec = Field(default_factory=lambda: WaterSpec.model_validate({}))
    vehicle: VehicleSpec = Field(default_factory=lambda: VehicleSpec.model_validate({}))
    sensors: dict[str, Any] | None = None
    sim: SimSpec = Field(default_factory=lambda: SimSpec.model_validate({}))
    mission: str = ""

    @model_validator(mode="after")
    def _consistent(self) -> ScenarioSpec:
        has_exit = self.world.kind in ("procedural_canyon", "real_bathymetry") or (
            isinstance(self.world, DemFileWorld) and self.world.entry_ne_m is not None
        )
        if not has_exit and self.vehicle.start == "entry":
            raise ValueError("vehicle.start: this world has no entry; give a position [north, east, depth]")
        if not has_exit and self.vehicle.heading == "toward_exit":
            raise ValueError("vehicle.heading: this world has no exit; give a heading in degrees")
        if isinstance(self.world, DemFileWorld) and (self.world.entry_ne_m is None) != (
            self.world.exit_ne_m is None
        ):
            raise ValueError("world: give both entry_ne_m and exit_ne_m, or neither")
        ids = [lm.id for lm in self.landmarks]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ValueError(f"landmarks: duplicate ids {', '.join(dup)}")
        needs_route = any(
            isinstance(c, VortexSpec) and c.centre_route_fraction is not None for c in self.current
        )
        if needs_route and not has_exit:
            raise ValueError("current: centre_route_fraction needs a world with a route")
        return self

    @property
    def world_kind(self) -> str:
        return self.world.kind


# ----------------------------------------------------------------------------- errors, loading
_UNION_TAGS = {
    "procedural_canyon", "real_bathymetry", "open_water", "dem_file",
    "uniform", "stratified", "vortex", "double_gyre", "meandering_jet", "turbulence",
}  # fmt: skip


def _loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in _UNION_TAGS or str(part).startswith(("function-", "literal[", "tuple[")):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out


def _one_line(err: dict[str, Any]) -> str:
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    got = err.get("input")
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required field is missing"
    bounds = {"greater_than_equal": ">=", "greater_than": ">", "less_than_equal": "<=", "less_than": "<"}
    if kind in bounds:
        bound = next(iter(ctx.values()))
        return f"must be {bounds[kind]} {bound} (got {got!r})"
    if kind == "value_error":
        return str(ctx.get("error", err.get("msg", "")))
    msg = str(err.get("msg", "invalid value"))
    return (
        f"{msg[0].lower()}{msg[1:]} (got {got!r})" if got is not None and not isinstance(got, dict) else msg
    )


def _range_message(exc: ConfigError) -> str:
    if isinstance(exc, ParameterRangeError):
        if exc.low is not None and exc.high is not None:
            return f"must be in [{exc.low:g}, {exc.high:g}] (got {exc.value:g})"
        if exc.low is not None:
            return f"must be >= {exc.low:g} (got {exc.value:g})"
        if exc.high is not None:
            return f"must be <= {exc.high:g} (got {exc.value:g})"
    return str(exc).split(": ", 1)[-1]


def parse_scenario(data: dict[str, Any], source_name: str) -> ScenarioSpec:
    """Validate a scenario mapping (as read from TOML); ScenarioFileError names ``source_name`` and the field."""
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        first = errors[0]
        where = _loc(tuple(first.get("loc", ())))
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        msg = _one_line(dict(first))
        if first.get("type") == "value_error" and msg.split(":", 1)[0] in (
            "vehicle.start",
            "vehicle.heading",
        ):
            where, msg = msg.split(": ", 1)
        raise ScenarioFileError(f"{source_name}: {where or 'scenario'}", msg + more) from None
    if isinstance(spec.world, ProceduralCanyonWorld):
        try:
            spec.world.canyon_params()
        except ConfigError as exc:
            raise ScenarioFileError(f"{source_name}: world.{exc.field}", _range_message(exc)) from None
    return spec


def load_scenario_file(path: str | Path) -> ScenarioSpec:
    """Read and validate a scenario TOML file (a relative DEM path is resolved against its folder)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioFileError(str(p), "no such file: give a registered scenario id (see `oceanchat scenarios`) "
                                        "or the path of a scenario TOML file") from None
    except OSError as exc:
        raise ScenarioFileError(str(p), f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioFileError(
            str(p), f"not UTF-8 text (byte {exc.start} is {exc.object[exc.start:exc.start + 1]!r}): "
            "save the scenario as UTF-8 TOML"
        ) from None
    return _parse_text(text, p.name, p.parent)


def _parse_text(text: str, name: str, folder: Path | None) -> ScenarioSpec:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioFileError(name, f"not valid TOML: {exc}") from None
    spec = parse_scenario(data, name)
    if (
        isinstance(spec.world, DemFileWorld)
        and folder is not None
        and not Path(spec.world.path).is_absolute()
    ):
        world = spec.world.model_copy(update={"path": str((folder / spec.world.path).resolve())})
        spec = spec.model_copy(update={"world": world})
    return spec


def _registry_files() -> list[tuple[str, str]]:
    folder = resources.files("oceanchat.world").joinpath("scenarios")
    out = []
    for entry in folder.iterdir():
        if entry.name.endswith(".toml") and entry.is_file():
            out.append((entry.name, entry.read_text(encoding="utf-8")))
    return sorted(out)


def list_scenarios() -> list[ScenarioSpec]:
    """All registered scenarios, sorted by id (read fresh from the package's ``scenarios`` folder)."""
    specs: dict[str, ScenarioSpec] = {}
    for name, text in _registry_files():
        spec = _parse_text(text, name, None)
        stem = name.removesuffix(".toml")
        if spec.id != stem:
            raise ScenarioFileError(f"{name}: id", f"must match the file name {stem!r} (got {spec.id!r})")
        specs[spec.id] = spec
    return [specs[k] for k in sorted(specs)]


def scenario_ids() -> list[str]:
    return [s.id for s in list_scenarios()]


def get_scenario(scenario_id: str) -> ScenarioSpec:
    """The registered scenario with this id, or ScenarioNotFoundError listing the known ids."""
    specs = {s.id: s for s in list_scenarios()}
    if scenario_id not in specs:
        raise ScenarioNotFoundError(scenario_id, sorted(specs))
    return specs[scenario_id]


def resolve_scenario(ref: str | Path) -> ScenarioSpec:
    """A registered id (``canyon-v0``) or the path of a scenario TOML file (``my-site.toml``)."""
    text = str(ref)
    if text.endswith(".toml") or "/" in text or Path(text).is_file():
        return load_scenario_file(text)
    return get_scenario(text)
