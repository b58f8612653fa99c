"""The simulator: world + vehicle + sensors, stepped at a fixed physics rate; a Gymnasium env.

Importing this package registers ``oceanchat/CanyonTransit-v0`` with Gymnasium; the heavy modules
load on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from oceanchat.core.lazy import lazy_exports
from oceanchat.sim.registration import register_envs

if TYPE_CHECKING:
    from oceanchat.sim.events import SimEvent, SimEventKind
    from oceanchat.sim.simulator import GroundTruth, Simulator, StepResult

__all__ = ["GroundTruth", "SimEvent", "SimEventKind", "Simulator", "StepResult"]

_HOMES = {
    "SimEvent": "oceanchat.sim.events",
    "SimEventKind": "oceanchat.sim.events",
    "GroundTruth": "oceanchat.sim.simulator",
    "Simulator": "oceanchat.sim.simulator",
    "StepResult": "oceanchat.sim.simulator",
}
__getattr__ = lazy_exports(__name__, _HOMES)[0]  # dir() stays the module's own

register_envs()
