"""The executive: the act-monitor-replan loop and the three planning pipelines of the paper.

    from oceanchat.executive import run_mission, MissionConfig, PIPELINES
    res = run_mission(MissionConfig(scenario="canyon-v0", seed=0, pipeline="ltm"))
    res.summary["outcome"]
"""

from oceanchat.executive.mission import (
    BACKENDS,
    OUTCOMES,
    Frame,
    Mission,
    MissionConfig,
    MissionResult,
    run_mission,
)
from oceanchat.executive.pipelines import PIPELINES, ExecutiveConfig

__all__ = [
    "BACKENDS",
    "OUTCOMES",
    "PIPELINES",
    "ExecutiveConfig",
    "Frame",
    "Mission",
    "MissionConfig",
    "MissionResult",
    "run_mission",
]
