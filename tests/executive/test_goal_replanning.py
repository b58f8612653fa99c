"""Replanning on a mission other than the canyon transit: a rock planted on the line the vehicle flies
to the wreck without it is invisible at the start, seen en route, and gone round."""

import itertools

import numpy as np
import pytest

from oceanchat.harness import MissionConfig, run_mission
from oceanchat.world import get_scenario
from oceanchat.world.scenario import LandmarkSpec


@pytest.mark.slow
def test_a_rock_on_the_way_to_the_wreck_forces_a_replan_and_is_avoided(tmp_path):
    base = get_scenario("reef-survey-v0")
    cmd = "go to the wreck"
    free = run_mission(MissionConfig(scenario=base, seed=4, pipeline="ltm", command=cmd))
    assert free.summary["success"], free.summary
    line = free.trajectory_ned_m[:, :2]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    p = line[int(np.searchsorted(s, 250.0))]
    assert np.linalg.norm(p - line[0]) > 80.0  # beyond the lasers' reach at the start
    rock = LandmarkSpec(id="planted_rock", kind="rock", position_ned_m=(float(p[0]), float(p[1]), 15.0),
                        size_m=(12.0, 12.0, 12.0))
    spec = base.model_copy(update={"landmarks": [*base.landmarks, rock], "id": "reef-rock-v0"})
    res = run_mission(MissionConfig(scenario=spec, seed=4, pipeline="ltm", command=cmd, run_dir=tmp_path / "run"))
    summ = res.summary
    assert summ["success"], summ
    assert summ["collisions"] == 0
    assert summ["tasks"][0]["verified"]
    d = np.linalg.norm(res.trajectory_ned_m[:, :2] - p[None, :2], axis=1)
    assert d.min() > 6.0 + 1.0  # half the rock plus some of the margin
    plans = [r.get("primitives") for r in res.events if r["kind"] == "motion"]
    free_plans = [r.get("primitives") for r in free.events if r["kind"] == "motion"]
    first = next(i for i, (a, b) in enumerate(itertools.zip_longest(plans, free_plans)) if a != b)
    assert first > 0, "the rock changed even the first plan, made before it could be seen"
