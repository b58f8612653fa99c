"""Vehicle layer: Fossen 6-DOF AUV dynamics, presets, actuators, autopilots and LOS guidance.

Static description :class:`VehicleParams` (from :func:`load_preset`), changing state
:class:`VehicleState`, integrator :class:`VehicleDynamics`; :class:`Autopilot` turns an
:class:`AutopilotSetpoint` into an :class:`ActuatorCommand`; :class:`LOSGuidance` turns waypoints
into heading and depth setpoints.
"""

from oceanchat.vehicle.autopilot import Autopilot, AutopilotGains, AutopilotSetpoint
from oceanchat.vehicle.dynamics import ActuatorCommand, VehicleDynamics, VehicleState
from oceanchat.vehicle.guidance import LOSGuidance
from oceanchat.vehicle.params import VehicleParams
from oceanchat.vehicle.presets import list_presets, load_preset

__all__ = [
    "ActuatorCommand",
    "Autopilot",
    "AutopilotGains",
    "AutopilotSetpoint",
    "LOSGuidance",
    "VehicleDynamics",
    "VehicleParams",
    "VehicleState",
    "list_presets",
    "load_preset",
]
