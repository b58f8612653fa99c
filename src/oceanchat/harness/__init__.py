"""The mission harness: the only code besides ``world/`` and ``sim/`` that may touch ground truth.

It owns the simulator, services the payload requests of the executive (photos), records the run and
verifies every task of the goal against truth (:mod:`oceanchat.harness.evaluator`)."""

from oceanchat.harness.mission import (
    BACKENDS,
    OUTCOMES,
    Frame,
    Mission,
    MissionConfig,
    MissionResult,
    run_mission,
)

__all__ = ["BACKENDS", "OUTCOMES", "Frame", "Mission", "MissionConfig", "MissionResult", "run_mission"]
