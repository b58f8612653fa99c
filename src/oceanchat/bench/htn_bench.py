"""HTN planning time for the canyon transit, survey and inspect missions."""

from __future__ import annotations

import statistics
import time
from typing import Any

from oceanchat.tasks import canyon_transit_problem, inspect_problem, plan, survey_problem


def run_htn_bench(repeats: int = 50) -> dict[str, Any]:
    problems = {
        "canyon_transit_5": canyon_transit_problem(5),
        "canyon_transit_20": canyon_transit_problem(20),
        "survey_6_lanes": survey_problem(6),
        "inspect_3_objects": inspect_problem(["wreck1", "reef_a", "glider1"]),
    }
    out: dict[str, Any] = {}
    for name, p in problems.items():
        times = []
        result = plan(p)
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = plan(p)
            times.append(time.perf_counter() - t0)
        times.sort()
        out[name] = {
            "status": str(result.status),
            "actions": len(result.plan),
            "expansions": result.expansions,
            "median_ms": 1e3 * statistics.median(times),
            "p95_ms": 1e3 * times[int(0.95 * (len(times) - 1))],
        }
    return out
