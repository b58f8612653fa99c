"""Vehicle layer: Fossen 6-DOF AUV dynamics, presets, actuators, autopilots and LOS guidance.

Static description :class:`VehicleParams` (from :func:`load_preset`), changing state
:class:`VehicleState`, integrator :class:`VehicleDynamics`; :class:`Autopilot` turns an
:class:`AutopilotSetpoint` into an :class:`ActuatorCommand`; :class:`LOSGuidance` turns waypoints
into heading and depth setpoints.
The names load their modules on first use (the dynamics compile numba kernels).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from oceanchat.core.lazy import lazy_exports

if TYPE_CHECKING:
    from oceanchat.vehicle.autopilot import Autopilot, AutopilotGains, AutopilotSetpoint
    from oceanchat.vehicle.dynamics import ActuatorCommand, VehicleDynamics, VehicleState
    from oceanchat.vehicle.guidance import LOSGuidance
    from oceanchat.vehicle.params import VehicleParams
    from oceanchat.vehicle.presets import list_presets, load_preset

_HOMES = {
    "ActuatorCommand": "oceanchat.vehicle.dynamics",
    "Autopilot": "oceanchat.vehicle.autopilot",
    "AutopilotGains": "oceanchat.vehicle.autopilot",
    "AutopilotSetpoint": "oceanchat.vehicle.autopilot",
    "LOSGuidance": "oceanchat.vehicle.guidance",
    "VehicleDynamics": "oceanchat.vehicle.dynamics",
    "VehicleParams": "oceanchat.vehicle.params",
    "VehicleState": "oceanchat.vehicle.dynamics",
    "list_presets": "oceanchat.vehicle.presets",
    "load_preset": "oceanchat.vehicle.presets",
}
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
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)
