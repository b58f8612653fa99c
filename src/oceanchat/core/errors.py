"""The OceanChat error tree.

Every error a user can cause is an :class:`OceanChatError` whose message names what was wrong and
what to do. The CLI turns these into one-line messages with exit code 2; nothing else should reach a
user as a traceback.
"""

from __future__ import annotations


class OceanChatError(Exception):
    """Base class of every error OceanChat raises on purpose."""


class ConfigError(OceanChatError, ValueError):
    """A configuration value or input is wrong. ``field`` names it."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(f"{field}: {message}")


class ParameterRangeError(ConfigError):
    """A numeric parameter is outside its allowed range."""

    def __init__(
        self,
        field: str,
        value: float,
        low: float | None = None,
        high: float | None = None,
        unit: str = "",
    ) -> None:
        self.value = value
        self.low = low
        self.high = high
        u = f" {unit}" if unit else ""
        if low is not None and high is not None:
            allowed = f"allowed range is [{low:g}, {high:g}]{u}"
        elif low is not None:
            allowed = f"must be at least {low:g}{u}"
        elif high is not None:
            allowed = f"must be at most {high:g}{u}"
        else:
            allowed = "value not allowed"
        super().__init__(field, f"got {value:g}{u}; {allowed}")


def check_range(
    field: str, value: float, low: float | None = None, high: float | None = None, unit: str = ""
) -> float:
    """Return ``value`` as a float if ``low <= value <= high`` (and finite), else raise ParameterRangeError."""
    v = float(value)
    if v != v or v in (float("inf"), float("-inf")):
        raise ConfigError(field, f"got {value!r}; must be a finite number")
    if (low is not None and v < low) or (high is not None and v > high):
        raise ParameterRangeError(field, v, low, high, unit)
    return v


class ScenarioNotFoundError(OceanChatError, KeyError):
    """No scenario with that id is registered."""

    def __init__(self, scenario_id: str, known: list[str]) -> None:
        self.scenario_id = scenario_id
        self.known = known
        super().__init__(f"unknown scenario id {scenario_id!r}; known ids: {', '.join(known)}")

    def __str__(self) -> str:  # KeyError would otherwise add quotes
        return str(self.args[0])


class ScenarioFileError(ConfigError):
    """A scenario file could not be read or does not follow the schema."""


class DEMError(OceanChatError):
    """A digital elevation model (bathymetry) file or array is unusable."""


class SimulationError(OceanChatError):
    """Base of errors raised while stepping the simulator."""


class PhysicsDivergedError(SimulationError):
    """The vehicle state became non-finite or absurd (integration diverged)."""


class OutOfMapError(SimulationError):
    """A query or the vehicle left the area covered by the bathymetry."""
