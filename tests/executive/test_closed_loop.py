"""End-to-end missions of the three pipelines on short and full canyons."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.executive import PIPELINES
from oceanchat.harness import MissionConfig, run_mission
from oceanchat.world import build_world, get_scenario
from oceanchat.world.scenario import LandmarkSpec

from .conftest import short_canyon

SUMMARY_KEYS = {"outcome", "success", "pipeline", "scenario", "seed", "command", "planning_time_s", "sim_time_s",
                "mission_time_s", "wall_time_s", "path_length_m", "replans", "collisions", "reason"}


def test_pipelines_names() -> None:
    assert PIPELINES == ("ltm", "lm", "llm")


@pytest.mark.parametrize("field,kw", [("pipeline", {"pipeline": "rrt"}), ("backend", {"backend": "magic"}),
                                       ("max_time_s", {"max_time_s": -1.0}), ("seed", {"seed": -3})])
def test_bad_config_is_a_typed_error(field: str, kw: dict) -> None:
    with pytest.raises(ConfigError) as e:
        MissionConfig(**kw)
    assert e.value.field == field
    if field in ("max_time_s", "seed"):
        assert isinstance(e.value, ParameterRangeError)


def test_ltm_short_canyon_success_and_log(tmp_path) -> None:
    res = run_mission(MissionConfig(scenario=short_canyon(), seed=0, pipeline="ltm", run_dir=tmp_path))
    s = res.summary
    assert SUMMARY_KEYS <= set(s)
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0 and s["min_clearance_m"] > 0.0
    assert s["final_distance_to_exit_m"] <= 25.0
    assert 0.0 < s["planning_time_s"] < s["wall_time_s"]
    # the log has the goal, a task plan, motion plans and checks, with times that never go back
    kinds = [r["kind"] for r in res.events]
    for k in ("goal", "task", "motion", "check", "success"):
        assert k in kinds
    t = [r["time_s"] for r in res.events]
    assert all(b >= a for a, b in itertools.pairwise(t))
    lines = (tmp_path / "events.jsonl").read_text().splitlines()
    assert len(lines) == len(res.events)
    assert (tmp_path / "summary.json").exists() and (tmp_path / "trajectory.jsonl").exists()
    # dead reckoning drifts only a little
    assert s["navigation_error_m"] < 5.0
    # the belief is built from sensors only: it knows walls where the true world has them
    assert res.grid is not None and res.grid.known_fraction() > 0.01


def test_deterministic() -> None:
    a = run_mission(MissionConfig(scenario=short_canyon(length_m=500.0), seed=3, pipeline="ltm", max_time_s=120.0)).summary
    b = run_mission(MissionConfig(scenario=short_canyon(length_m=500.0), seed=3, pipeline="ltm", max_time_s=120.0)).summary
    for k in ("outcome", "path_length_m", "sim_time_s", "replans"):
        assert a[k] == b[k]


def test_planted_obstacle_forces_replan_and_is_avoided() -> None:
    """A rock planted on the very line the vehicle flies without it, 300 m in: invisible at the start
    (beyond the 50 m lasers), seen mid-run; the plans made once it is seen must go round it, and the
    vehicle must not hit it. (The rock sits on the flown line, not on the canyon axis, which a plan
    keeping clear of the walls need not follow.)"""
    base = short_canyon(length_m=600.0)
    world = build_world(base, 0)
    free = run_mission(MissionConfig(scenario=base, seed=0, pipeline="ltm"))
    assert free.summary["outcome"] == "success", free.summary
    line = free.trajectory_ned_m[:, :2]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    p = line[int(np.searchsorted(s, 300.0))]
    assert np.linalg.norm(p - line[0]) > 60.0  # beyond the lasers' reach at the start
    rock = LandmarkSpec(id="planted_rock", kind="rock", position_ned_m=(float(p[0]), float(p[1]),
                        float(world.operating_depth_m)), size_m=(14.0, 14.0, 14.0))
    spec = base.model_copy(update={"landmarks": [rock], "id": "canyon-rock-v0"})
    res = run_mission(MissionConfig(scenario=spec, seed=0, pipeline="ltm"))
    summ = res.summary
    assert summ["outcome"] == "success", summ
    assert summ["collisions"] == 0
    d = np.linalg.norm(res.trajectory_ned_m[:, :2] - p[None, :2], axis=1)
    assert d.min() > 7.0 + 1.0  # half the rock plus some of the margin
    # the rock changed the plans: some plan after the start differs from the rock-free mission's
    plans = [r.get("primitives") for r in res.events if r["kind"] == "motion"]
    free_plans = [r.get("primitives") for r in free.events if r["kind"] == "motion"]
    first = next(i for i, (a, b) in enumerate(itertools.zip_longest(plans, free_plans)) if a != b)
    assert first > 0, "the rock changed even the first plan, made before it could be seen"


def test_strong_cross_current_is_compensated() -> None:
    cur = [{"kind": "uniform", "velocity_ned_m_s": [0.0, 0.4, 0.0]}]
    base = short_canyon(length_m=500.0)
    spec = type(base).model_validate(base.model_dump() | {"current": cur, "id": "canyon-cross-v0"})
    res = run_mission(MissionConfig(scenario=spec, seed=1, pipeline="ltm"))
    s = res.summary
    assert s["outcome"] == "success", s
    # the vehicle crabbed: its heading differs from its course by about asin(0.4 / 1.3) = 18 deg
    crab = [r for r in res.events if r["kind"] == "check"]
    assert crab and max(abs(r["cross_track_m"]) for r in crab) < 8.0


def test_llm_baseline_fails_in_a_sinuous_canyon() -> None:
    """The straight line from entry to exit leaves a winding canyon: the open-loop plan hits a wall."""
    res = run_mission(MissionConfig(scenario="canyon-hard-v0", seed=0, pipeline="llm"))
    s = res.summary
    assert s["outcome"] == "collision", s
    assert s["replans"] == 0
    seq = next(r for r in res.events if r["kind"] == "open_loop_sequence")["actions"]
    assert all(a["kind"] in ("turn", "forward") for a in seq)
    assert sum(a["value"] for a in seq if a["kind"] == "forward") == pytest.approx(
        float(np.hypot(*build_world(get_scenario("canyon-hard-v0"), 0).exit_ned_m[:2])), rel=1e-6)


def test_clarification_ends_without_flying() -> None:
    # a canyon holds no reef: the operator is asked which object was meant, and nothing flies
    res = run_mission(MissionConfig(scenario=short_canyon(length_m=500.0), command="go to the reef"))
    s = res.summary
    assert s["outcome"] == "aborted" and s["goal_kind"] == "clarification"
    assert s["sim_time_s"] == 0.0 and s["question"]


def test_a_refusal_ends_without_flying() -> None:
    # damaging an object is refused as unsafe (it had been asked about), and nothing flies
    res = run_mission(MissionConfig(scenario=short_canyon(length_m=500.0), command="blow up the reef"))
    s = res.summary
    assert s["outcome"] == "aborted" and s["goal_kind"] == "refusal"
    assert s["sim_time_s"] == 0.0 and "unsafe" in s["reason"]


def test_explicit_manoeuvres_are_flown() -> None:
    res = run_mission(MissionConfig(scenario=short_canyon(length_m=500.0), command="move forward 30 m",
                                    pipeline="ltm"))
    s = res.summary
    assert s["outcome"] == "success", s
    assert 25.0 < s["path_length_m"] < 45.0


@pytest.mark.slow
@pytest.mark.parametrize("scenario,seed", [("canyon-easy-v0", 0), ("canyon-v0", 1), ("canyon-hard-v0", 2)])
def test_ltm_full_canyons(scenario: str, seed: int) -> None:
    s = run_mission(MissionConfig(scenario=scenario, seed=seed, pipeline="ltm")).summary
    assert s["outcome"] == "success", s
    assert s["collisions"] == 0
    assert s["planning_time_s"] < 0.2 * s["wall_time_s"]
    assert not math.isnan(s["path_length_m"])


def test_pilot_cli_json_and_clarification(tmp_path) -> None:
    """The real entry point in a subprocess: the JSON summary with its tasks, the run folder, exit 3."""
    import json
    import subprocess
    import sys

    def pilot(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-m", "oceanchat", "pilot", *args, "--out", str(tmp_path), "--json"],
                              capture_output=True, text=True, timeout=600)

    r = pilot("--scenario", "canyon-hard-v0", "--pipeline", "llm", "--no-animation")
    assert r.returncode == 1, r.stderr  # flown, not a success: a script can tell from the exit code
    s = json.loads(r.stdout.strip().splitlines()[-1])
    for k in ("outcome", "success", "pipeline", "planning_time_s", "sim_time_s", "path_length_m", "replans",
              "collisions", "tasks", "photos", "final_distance_to_start_m"):
        assert k in s
    assert s["outcome"] == "collision" and s["pipeline"] == "llm" and not s["success"]
    assert s["backend"] == "offline" and s["backend_used"] == "offline" and s["fallback_reason"] is None
    assert s["tasks"][0]["action"] == "transit_canyon" and not s["tasks"][0]["verified"]
    run = next(tmp_path.iterdir())
    for f in ("events.jsonl", "trajectory.jsonl", "summary.json", "map.png"):
        assert (run / f).exists(), f
    r = pilot("blow up the reef")
    assert r.returncode == 3
    assert "Traceback" not in r.stderr


def test_animation_frames(tmp_path) -> None:
    from oceanchat.viz.animation import write_animation

    res = run_mission(MissionConfig(scenario="canyon-hard-v0", pipeline="llm", record_frames=True,
                                    frame_period_s=10.0))
    assert 5 <= len(res.frames) <= 200
    from oceanchat.sim import Simulator

    w = Simulator("canyon-hard-v0", 0).world
    out = write_animation(res.frames[:6], tmp_path / "a.gif", raycaster=w.raycaster, water_type=w.water_type)
    import imageio.v2 as imageio

    imgs = imageio.mimread(out)
    assert len(imgs) == 6 and imgs[0].shape[1] == 600
