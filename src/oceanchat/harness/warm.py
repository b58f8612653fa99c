"""Compile the simulator's, the mapper's and the planners' numba kernels into their on-disk cache.

    python -m oceanchat.harness.warm

A process that finds no cache compiles every kernel at its first use (about a minute on 2 cores) and
then writes it to ``__pycache__`` beside the source; later processes load it in a second. ``bin/test``
runs this in the background while ruff and mypy run, so that neither the test workers nor the command
lines the tests start compile the kernels themselves. It flies short real missions (nothing is
written) that reach every kernel: a canyon transit on both planned pipelines and a reef survey, and
the route on the known map (the way home) on a small open map.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from oceanchat.harness.mission import MissionConfig, run_mission
from oceanchat.motion.route import plan_route
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

WARM_MISSIONS = (
    ("canyon-short-v0", "navigate through the canyon", "ltm"),
    ("canyon-short-v0", "navigate through the canyon", "lm"),
    ("reef-survey-v0", "survey the northern coral reef, then take a photo of the wreck", "ltm"),
)
WARM_TIME_S = 30.0  # simulated seconds per mission: enough to sense, map, plan and fly


def main() -> int:
    t0 = time.perf_counter()
    for scenario, command, pipeline in WARM_MISSIONS:
        run_mission(MissionConfig(scenario=scenario, command=command, pipeline=pipeline, max_time_s=WARM_TIME_S))
    spec = GridSpec((0.0, 0.0), 1.0, (40, 40))
    grid = OccupancyGrid.from_arrays(spec, np.zeros(spec.shape, bool), np.ones(spec.shape, bool))
    plan_route(grid, np.array([5.0, 5.0]), np.array([35.0, 35.0]), margin_m=1.0)
    print(f"numba kernels compiled or loaded from their cache in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
