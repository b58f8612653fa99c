"""Vehicle layer: Fossen 6-DOF AUV dynamics, presets, actuators, autopilots and LOS guidance."""

from oceanchat.vehicle.dynamics import ActuatorCommand, VehicleDynamics, VehicleState
from oceanchat.vehicle.params import VehicleParams
from oceanchat.vehicle.presets import list_presets, load_preset

__all__ = [
    "ActuatorCommand",
    "VehicleDynamics",
    "VehicleParams",
    "VehicleState",
    "list_presets",
    "load_preset",
]
