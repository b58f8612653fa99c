"""A survey's progress is read near what was flown so far (``PathTracker.progress_near_m``): a lawnmower whose
lanes are closer than two turning radii has bulb turns that reach round to the lanes beyond, and the nearest point
anywhere on the path had ended "survey the area around the glider, 100 by 60 metres" (reef-survey-v0 seed 44) two
lanes early while claiming it all flown (the evaluator found 90 % covered)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.executive.context import PathTracker
from oceanchat.executive.pilots.geometry import lawnmower
from oceanchat.executive.pilots.tracks import SURVEY_PROGRESS_AHEAD_M
from oceanchat.harness.mission import MissionConfig, run_mission


def _tracker(width_m: float = 100.0, length_m: float = 60.0, lanes: int = 11) -> tuple[PathTracker, np.ndarray]:
    """The tracker of a lawnmower and the arc lengths (m) at which its lanes start."""
    path, ends = lawnmower(np.array([20.0, -40.0]), width_m, length_m, -0.25, lanes, 14.4)
    tr = PathTracker(path, 15.0)
    starts = [tr._cum[int(np.argmin(np.linalg.norm(tr.path_ne_m - e, axis=1)))] for e in ends[0::2]]
    return tr, np.asarray(starts)


@settings(max_examples=40, deadline=None)
@given(offset_m=st.floats(-4.0, 4.0), lanes=st.integers(4, 12), length_m=st.floats(40.0, 120.0))
def test_progress_near_what_was_flown_never_jumps_to_a_later_lane(offset_m: float, lanes: int, length_m: float) -> None:
    tr, starts = _tracker(100.0, length_m, lanes)
    pts, cum = tr.path_ne_m, tr._cum
    d = np.diff(pts, axis=0)
    normal = np.c_[-d[:, 1], d[:, 0]] / np.linalg.norm(d, axis=1)[:, None]
    done = 0.0
    for i in range(len(pts) - 1):  # flown in order, a few metres off the line
        done = max(done, tr.progress_near_m(pts[i] + offset_m * normal[i], done, SURVEY_PROGRESS_AHEAD_M))
        later = starts[starts > cum[i] + 1.0]
        if len(later):  # never into a lane the vehicle has not reached
            assert done <= later[0] + 5.0
    assert done >= cum[-2] - 5.0  # and it reaches the end


def test_the_nearest_point_anywhere_does_jump_on_bulb_turns() -> None:
    """The failure the windowed progress prevents: just inside a bulb turn, the nearest path point is lanes ahead."""
    tr, _ = _tracker()
    pts, cum = tr.path_ne_m, tr._cum
    d = np.diff(pts, axis=0)
    normal = np.c_[-d[:, 1], d[:, 0]] / np.linalg.norm(d, axis=1)[:, None]
    jumps = [i for i in range(len(pts) - 1) if tr.progress_m(pts[i] - 4.0 * normal[i]) - cum[i] > 50.0]
    assert jumps
    for i in jumps:
        near = tr.progress_near_m(pts[i] - 4.0 * normal[i], max(0.0, cum[i] - 5.0), SURVEY_PROGRESS_AHEAD_M)
        assert near <= cum[i] + SURVEY_PROGRESS_AHEAD_M


@pytest.mark.slow
def test_a_narrow_lane_survey_flies_every_lane() -> None:
    s = run_mission(MissionConfig(scenario="reef-survey-v0", seed=44, pipeline="ltm",
                                  command="survey the area around the glider, 100 by 60 metres, then surface")).summary
    assert s["success"], s["reason"]
    survey = s["tasks"][0]
    assert survey["verified"] and survey["evidence"]["coverage"] >= 0.99, survey
