"""The simulator: world + vehicle + sensors, stepped at a fixed physics rate; a Gymnasium env.

Importing this package registers ``oceanchat/CanyonTransit-v0`` with Gymnasium; the heavy modules
load on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from oceanchat.sim.registration import register_envs

if TYPE_CHECKING:
    from oceanchat.sim.events import SimEvent, SimEventKind
    from oceanchat.sim.simulator import GroundTruth, Simulator, StepResult

__all__ = ["GroundTruth", "SimEvent", "SimEventKind", "Simulator", "StepResult"]

_LAZY = {
    "SimEvent": "oceanchat.sim.events",
    "SimEventKind": "oceanchat.sim.events",
    "GroundTruth": "oceanchat.sim.simulator",
    "Simulator": "oceanchat.sim.simulator",
    "StepResult": "oceanchat.sim.simulator",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'oceanchat.sim' has no attribute {name!r}")


register_envs()
