"""The executive: the act-monitor-replan loop and the three planning pipelines of the paper. It sees
the vehicle's observations, its belief and the scene summary, never ground truth. The harness
(:mod:`oceanchat.harness`) runs it against the simulator:

    from oceanchat.harness import run_mission, MissionConfig
    res = run_mission(MissionConfig(scenario="canyon-v0", seed=0, pipeline="ltm"))
    res.summary["outcome"]
"""

from oceanchat.executive.pipelines import PIPELINES, ExecutiveConfig

__all__ = ["PIPELINES", "ExecutiveConfig"]
