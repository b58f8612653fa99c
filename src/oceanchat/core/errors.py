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


def format_number(x: float) -> str:
    """A number as a message shows it: integers exactly (``4294967296``, not ``4.29497e+09``), other
    values as the shortest text that reads back as the same float (``0.1``, ``1e-07``)."""
    if isinstance(x, int) and not isinstance(x, bool):
        if abs(x) >= 10**18:  # too long to read (and past 4300 digits, str() refuses)
            return f"{'-' if x < 0 else ''}about 1e{int(abs(x).bit_length() * 0.30103)}"
        return str(x)
    v = float(x)
    if v.is_integer() and abs(v) < 2.0**63:
        return str(int(v))
    return repr(v)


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
            allowed = f"allowed range is [{format_number(low)}, {format_number(high)}]{u}"
        elif low is not None:
            allowed = f"must be at least {format_number(low)}{u}"
        elif high is not None:
            allowed = f"must be at most {format_number(high)}{u}"
        else:
            allowed = "value not allowed"
        super().__init__(field, f"got {format_number(value)}{u}; {allowed}")


def check_range(
    field: str, value: float, low: float | None = None, high: float | None = None, unit: str = ""
) -> float:
    """Return ``value`` as a float if ``low <= value <= high`` (and finite), else raise ParameterRangeError.
    An integer is compared exactly (one too big for a float is out of range, not an OverflowError)."""
    if isinstance(value, int) and not isinstance(value, bool):
        if (low is not None and value < low) or (high is not None and value > high):
            raise ParameterRangeError(field, value, low, high, unit)
        return float(value)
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
