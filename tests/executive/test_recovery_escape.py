"""The ``ltm`` executive keeps room to turn: it does not fly a leg that ends where neither a turn to port
nor to starboard fits between the walls already seen, and the recovery manoeuvre is held to the safety
envelope like every other manoeuvre.

canyon-v0 seeds 39 and 33 used to fail this way: the vehicle flew along one wall into a corner that
juts out of it, on legs of 10 m and then 5 m that ended at the edge of the known region; when the run
of short plans finally triggered the recovery turn, the turn (radius ~23 m at 0.8 m/s) no longer fitted.
Seed 39 hit the corner during the turn (the recovery skipped the clearance check), seed 33 aborted at
the safety clearance as the turn ended."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.executive.context import MissionContext, SafetyEnvelope
from oceanchat.executive.log import EventLog
from oceanchat.executive.navigation import DeadReckoning
from oceanchat.executive.pipelines import LTMPilot
from oceanchat.harness import MissionConfig, run_mission
from oceanchat.motion import UnicycleModel
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import BeliefMapper
from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

MODEL = UnicycleModel(1.3, 20.0)


def _context(occupied: np.ndarray, spec: GridSpec) -> MissionContext:
    mapper = BeliefMapper(spec, 45.0)
    mapper.grid = OccupancyGrid.from_arrays(spec, occupied, np.ones(spec.shape, bool))
    return MissionContext(nav=DeadReckoning(np.array([0.0, 0.0, 45.0]), 0.0), mapper=mapper,
                          current=CurrentEstimate(), log=EventLog(None), goal_ne_m=np.array([190.0, 40.0]),
                          operating_depth_m=45.0, speed_m_s=1.3, safety=SafetyEnvelope())


def test_escape_arc_is_a_quarter_turn_at_the_escape_radius() -> None:
    pilot = LTMPilot(MODEL)
    r = MODEL.min_turn_radius_m * pilot.cfg.escape_radius_factor
    pose = np.array([10.0, 5.0, 0.0])  # heading north
    stbd = pilot._escape_arc(pose, 1.0)
    port = pilot._escape_arc(pose, -1.0)
    for arc, centre in ((stbd, (10.0, 5.0 + r)), (port, (10.0, 5.0 - r))):
        assert np.allclose(arc[0], pose[:2])
        assert np.allclose(np.hypot(arc[:, 0] - centre[0], arc[:, 1] - centre[1]), r)
        assert np.max(np.linalg.norm(np.diff(arc, axis=0), axis=1)) <= 2.0 + 1e-9
    assert np.allclose(stbd[-1], (10.0 + r, 5.0 + r))  # a quarter turn to starboard ends heading east
    assert np.allclose(port[-1], (10.0 + r, 5.0 - r))


def test_escape_needs_room_for_a_turn_to_one_side() -> None:
    """A 80 m wide corridor heading north, closed at north 100 m: in the middle, far from the end, both
    turns fit; close to the end wall, heading into it, neither does; close to a side wall only the turn
    away from it fits, and that is enough."""
    spec = GridSpec((0.0, 0.0), 2.0, (60, 50))  # 120 m north x 100 m east
    occ = np.zeros(spec.shape, bool)
    occ[:, :5] = True  # west wall, east < 10 m
    occ[:, 45:] = True  # east wall, east >= 90 m
    occ[50:, :] = True  # end wall, north >= 100 m
    ctx = _context(occ, spec)
    pilot = LTMPilot(MODEL)
    assert pilot._has_escape(ctx, np.array([40.0, 50.0, 0.0]))
    assert not pilot._has_escape(ctx, np.array([85.0, 50.0, 0.0]))
    near_west = np.array([40.0, 16.0, 0.0])
    assert pilot._has_escape(ctx, near_west)
    assert ctx.path_blocked(pilot._escape_arc(near_west, -1.0), pilot.cfg.escape_margin_m)
    # heading east across the corridor: 30 m from the east wall a turn (radius 24 m) fits, 20 m it does not
    assert pilot._has_escape(ctx, np.array([40.0, 60.0, math.pi / 2]))
    assert not pilot._has_escape(ctx, np.array([40.0, 70.0, math.pi / 2]))


def test_a_leg_that_would_lose_the_room_to_turn_is_refused() -> None:
    """The decision before a leg, in the corridor above: from 45 m north, a 40 m leg straight on ends
    15 m short of the end wall, where neither turn fits any more (refused: recover now); from 20 m north
    the same leg ends where a turn still fits (flown)."""
    from oceanchat.motion import MotionPlanResult, MotionStatus

    spec = GridSpec((0.0, 0.0), 2.0, (60, 50))
    occ = np.zeros(spec.shape, bool)
    occ[:, :5] = True
    occ[:, 45:] = True
    occ[50:, :] = True
    pilot = LTMPilot(MODEL)

    def decide(north_m: float) -> bool:
        ctx = _context(occ, spec)
        ctx.nav = DeadReckoning(np.array([north_m, 50.0, 45.0]), 0.0)
        path = np.column_stack([north_m + np.arange(0.0, 41.0, 1.0), np.full(41, 50.0)])
        res = MotionPlanResult(MotionStatus.FOUND, (), (), path, np.array([[north_m, 50.0, 0.0]]), 40.0, 40.0,
                               40.0, 0, 0, 0.0, 0.0, False, "known_edge", "euclidean")
        return pilot._gives_up_escape(ctx, res)

    assert decide(45.0)
    assert not decide(20.0)


def test_escape_check_can_be_turned_off() -> None:
    from oceanchat.executive import ExecutiveConfig

    pilot = LTMPilot(MODEL, ExecutiveConfig(escape_turn_deg=0.0))
    assert pilot.cfg.escape_turn_deg == 0.0
    with pytest.raises(Exception, match="escape_margin_m"):
        ExecutiveConfig(escape_margin_m=-1.0)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [39, 33])
def test_ltm_keeps_room_to_turn_in_a_corner(seed: int) -> None:
    res = run_mission(MissionConfig(scenario="canyon-v0", seed=seed, pipeline="ltm"))
    s = res.summary
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0
    assert s["min_clearance_m"] > 2.0
    assert not any(e["kind"] == "safety_clearance" for e in res.events)
    # Since the clearance preference also applies under a current estimate (it used to be dropped then,
    # that is in every mission), the plans keep off the wall and these seeds no longer lead into the
    # corner; when the rule does fire, it is before the leg that would have lost the room to turn.
    kinds = [e["kind"] for e in res.events]
    for i, k in enumerate(kinds):
        if k == "no_escape_after_leg":
            assert "perception_manoeuvre" in kinds[i : i + 6]


def test_a_photo_pass_run_in_starts_from_a_fix_when_the_bound_has_grown() -> None:
    """Aided navigation: a photo pass's run-in is judged on the chart, so at its run-in point the pilot
    surfaces for a fix first when the bound has passed half the fix limit (reef-nav-v0 seed 0 had shot the
    first pass of an inspection 12.7 m off, its bound at 11 m); within half the limit, or unaided, it does not."""
    from oceanchat.executive.pilots.goal_pilot import GoalPilot

    spec = GridSpec((-100.0, -100.0), 2.0, (100, 100))  # open water, all of it seen free
    pilot = GoalPilot("ltm", MODEL, None, None, None, [])
    ctx = _context(np.zeros(spec.shape, bool), spec)
    ctx.nav.distance_m = 100.0  # 0.5 m + 0.5 % x 100 m: within half the 10 m limit
    assert not pilot.fix_if_loose(ctx, before="photo pass")
    ctx.nav.distance_m = 2000.0  # 10.5 m
    assert not pilot.fix_if_loose(ctx, before="photo pass")  # unaided: never
    ctx.aided_navigation = True
    assert pilot.fix_if_loose(ctx, before="photo pass")
    assert pilot._fix is not None
    assert not pilot.fix_if_loose(ctx, before="photo pass")  # one at a time
