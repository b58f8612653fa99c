"""The simulator: world + vehicle + sensors, stepped at a fixed physics rate; a Gymnasium env."""

from oceanchat.sim.events import SimEvent, SimEventKind
from oceanchat.sim.simulator import GroundTruth, Simulator, StepResult

__all__ = ["GroundTruth", "SimEvent", "SimEventKind", "Simulator", "StepResult"]


def _register() -> None:
    from oceanchat.sim.gym_env import register_envs

    register_envs()


_register()
