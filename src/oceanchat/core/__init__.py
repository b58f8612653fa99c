"""Core types imported by every layer; imports nothing else from OceanChat."""

from oceanchat.core.errors import (
    ConfigError,
    DEMError,
    OceanChatError,
    OutOfMapError,
    ParameterRangeError,
    PhysicsDivergedError,
    ScenarioFileError,
    ScenarioNotFoundError,
    SimulationError,
)
from oceanchat.core.state import RigidBodyState

__all__ = [
    "ConfigError",
    "DEMError",
    "OceanChatError",
    "OutOfMapError",
    "ParameterRangeError",
    "PhysicsDivergedError",
    "RigidBodyState",
    "ScenarioFileError",
    "ScenarioNotFoundError",
    "SimulationError",
]
