"""Verify every task of a goal against ground truth, independently of what the executive claims.

:func:`verify_tasks` takes the executive's task records (status judged from its belief), the photos the
harness took, the true trajectory and the world, and returns one JSON-able entry per goal task:
``action``, ``target``, ``status`` (the executive's), ``reason``, ``evidence`` (the executive's and the
evaluator's), ``verified`` (the evaluator's verdict; only a ``done`` task can be verified).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError
from oceanchat.harness.evaluator import (
    SurveyArea,
    distinct_bearings,
    photo_bearings_deg,
    survey_coverage,
    verify_orbits,
    verify_photo,
    verify_survey,
)

#: Horizontal distance (m) within which an arrival at a point is verified.
ARRIVAL_TOLERANCE_M = 25.0
#: An approach to a landmark is verified within its charted radius plus standoff plus this (m).
LANDMARK_TOLERANCE_M = 25.0


def _window(times_s: np.ndarray, rec: Any) -> slice:
    t0 = rec.get("started_s")
    t1 = rec.get("ended_s")
    i0 = int(np.searchsorted(times_s, t0 if t0 is not None else 0.0, side="left"))
    i1 = int(np.searchsorted(times_s, t1 if t1 is not None else times_s[-1], side="right"))
    return slice(i0, max(i1, i0 + 1))


def verify_tasks(world: Any, goal: Any, records: list[dict[str, Any]], photos: list[Any], true_ned_m: np.ndarray,
                 times_s: np.ndarray, *, run_dir: Path | None = None, visibility_m: float | None = None,
                 standoff_m: float = 10.0, arrival_m: float = ARRIVAL_TOLERANCE_M) -> list[dict[str, Any]]:
    """One entry per goal task (see the module docstring). ``arrival_m``: the true distance within which
    an arrival at a point (canyon exit, position, home) is verified."""
    from oceanchat.language.goal import said_depth_m

    out: list[dict[str, Any]] = []
    by_task: dict[int, list[Any]] = {}
    for p in photos:
        by_task.setdefault(int(p.task_index), []).append(p)
    for i, task in enumerate(goal.tasks):
        rec: dict[str, Any] = records[i] if i < len(records) else {"status": "skipped", "reason": "never started",
                                                                   "evidence": {}}
        entry: dict[str, Any] = {"action": task.action, "target": rec.get("target"), "status": rec.get("status", "skipped"),
                 "reason": rec.get("reason"), "evidence": dict(rec.get("evidence") or {}), "verified": False}
        if entry["status"] == "done":
            ok, why, ev = _verify_one(world, task, rec, by_task.get(i, []), true_ned_m, times_s, run_dir,
                                      visibility_m, standoff_m, arrival_m)
            said = said_depth_m(task)
            if said is not None:
                d_ok, d_why, d_ev = _verify_task_depth(said, rec, true_ned_m, times_s)
                ok, why = ok and d_ok, f"{why}; {d_why}"
                ev |= d_ev
            entry["verified"] = bool(ok)
            entry["evidence"].update(ev)
            entry["verification"] = why
        else:
            entry["verification"] = "not verified: the task was not done"
        out.append(entry)
    return out


#: A task said "at D m" is verified when its true depth over its last 10 s stays within this of D (m).
TASK_DEPTH_TOLERANCE_M = 2.0


def _verify_task_depth(depth_m: float, rec: dict[str, Any], true_ned_m: np.ndarray,
                       times_s: np.ndarray) -> tuple[bool, str, dict[str, Any]]:
    """The depth a task was said to be flown at: the true depth over the task's last 10 s."""
    t1 = rec.get("ended_s") or times_s[-1]
    sel = (times_s >= t1 - 10.0) & (times_s <= t1)
    z = true_ned_m[sel, 2] if sel.any() else true_ned_m[-1:, 2]
    err = float(np.max(np.abs(z - depth_m)))
    ok = err <= TASK_DEPTH_TOLERANCE_M
    return ok, (f"true depth within {err:.1f} m of the {depth_m:g} m asked over its last 10 s"
                f"{'' if ok else f' (more than {TASK_DEPTH_TOLERANCE_M:g} m off)'}"), {
        "true_task_depth_m": round(float(z[-1]), 2)}


def _verify_one(world: Any, task: Any, rec: dict[str, Any], photos: list[Any], true_ned_m: np.ndarray,
                times_s: np.ndarray, run_dir: Path | None, visibility_m: float | None,
                standoff_m: float, arrival_m: float) -> tuple[bool, str, dict[str, Any]]:
    a = task.action
    win = _window(times_s, rec)
    end_p = true_ned_m[min(win.stop, len(true_ned_m)) - 1]
    if a in ("transit_canyon", "go_to_position", "return_home"):
        if a == "transit_canyon":
            goal_p = np.asarray(world.exit_ned_m, float)
        elif a == "go_to_position":
            goal_p = np.asarray(task.position_ned_m, float)
        else:
            goal_p = np.asarray(world.start_position_ned_m, float)
        d = float(np.hypot(*(end_p[:2] - goal_p[:2])))
        ok = d <= arrival_m
        return ok, f"truly {d:.1f} m from the goal (tolerance {arrival_m:g} m)", {"distance_m": round(d, 2)}
    if a == "go_to_landmark":
        lm = world.landmark(task.landmark_id)
        d = float(np.hypot(*(end_p[:2] - np.asarray(lm.position_ned_m, float)[:2])))
        r = 0.5 * float(np.hypot(*np.asarray(lm.size_m, float)[:2]))
        lim = r + standoff_m + LANDMARK_TOLERANCE_M
        return d <= lim, f"truly {d:.1f} m from {lm.id}'s centre (at most {lim:.0f} m)", {"distance_m": round(d, 2)}
    if a == "take_photo":
        if not photos:
            return False, "no photo was taken", {}
        v = verify_photo(world, photos[-1], visibility_m=visibility_m, run_dir=run_dir)
        return v.verified, v.reason, {"photo": photos[-1].file, "photo_check": v.evidence}
    if a in ("inspect_object", "circle"):
        lm = world.landmark(task.landmark_id)
        centre = np.asarray(lm.position_ned_m, float)[:2]
        t_orbit = (rec.get("evidence") or {}).get("orbit_started_s")
        seg = true_ned_m[win, :2]
        if t_orbit is not None:
            i0 = int(np.searchsorted(times_s, t_orbit))
            seg = true_ned_m[i0:win.stop, :2]
        turns = int(getattr(task, "turns", 1))
        vo = verify_orbits(seg, centre, turns, tolerance_deg=30.0)
        ev: dict[str, Any] = {"true_swept_deg": round(vo.evidence["swept_deg"], 1)}
        if a == "circle":
            return vo.verified, vo.reason, ev
        bearings = photo_bearings_deg(world, photos, lm.id, visibility_m=visibility_m, run_dir=run_dir)
        n = distinct_bearings(bearings, 45.0)
        ev |= {"verified_photos": len(bearings), "distinct_bearings": n, "photos": [p.file for p in photos]}
        passes = (rec.get("evidence") or {}).get("mode") == "passes"
        ok = (passes or vo.verified) and n >= 4
        why = ("photo passes over it" if passes else vo.reason) + \
            f"; {len(bearings)} photos show {lm.id}, from {n} distinct bearings (4 needed)"
        return ok, why, ev
    if a == "survey_area":
        area_d = (rec.get("evidence") or {}).get("area")
        if not area_d:
            return False, "the executive recorded no survey area", {}
        area = SurveyArea(tuple(area_d["centre_ne_m"]), float(area_d["width_m"]), float(area_d["length_m"]),
                          float(area_d["yaw_rad"]))
        cov = survey_coverage(true_ned_m[win], area, world=world)
        v = verify_survey(cov)
        return v.verified, v.reason, {"coverage": round(cov, 3)}
    if a == "change_depth":
        t1 = rec.get("ended_s") or times_s[-1]
        sel = (times_s >= t1 - 10.0) & (times_s <= t1)
        z = true_ned_m[sel, 2] if sel.any() else true_ned_m[-1:, 2]
        err = float(np.max(np.abs(z - float(task.depth_m))))
        return err <= 1.0, f"true depth within {err:.2f} m of {task.depth_m:g} m over the last 10 s", {
            "true_depth_m": round(float(z[-1]), 2)}
    if a == "surface":
        z = float(end_p[2])
        fixed = "fix_ne_m" in (rec.get("evidence") or {})
        ok = z <= 0.5 and fixed
        return ok, f"true depth {z:.2f} m, GPS fix {'received' if fixed else 'missing'}", {"true_depth_m": round(z, 2)}
    if a in ("turn_left", "turn_right"):
        seg = true_ned_m[win]
        yaw = _true_yaws(seg)
        turned = float(np.sum(np.diff(np.unwrap(yaw)))) if len(yaw) > 1 else 0.0
        want = math.radians(float(task.angle_deg)) * (1 if a == "turn_right" else -1)
        err = abs(math.degrees(turned - want))
        return err <= 20.0, f"the track turned {math.degrees(turned):.0f} deg ({math.degrees(want):.0f} asked)", {
            "true_turn_deg": round(math.degrees(turned), 1)}
    if a == "move_forward":
        # judged on how far it truly got from where it began, not the length flown: circles (a climb in place
        # over a bank) add to the length without taking the vehicle any further
        seg = true_ned_m[win, :2]
        d = float(np.linalg.norm(np.diff(seg, axis=0), axis=1).sum()) if len(seg) > 1 else 0.0
        net = float(np.hypot(*(seg[-1] - seg[0]))) if len(seg) > 1 else 0.0
        want = float(task.distance_m) if task.distance_m is not None else net
        return net >= 0.9 * want, f"truly {net:.1f} m from where it began ({want:g} m asked; {d:.1f} m flown)", {
            "true_distance_flown_m": round(d, 2), "true_displacement_m": round(net, 2)}
    return True, "nothing in the world to verify (sensing)", {}


def _true_yaws(seg: np.ndarray) -> np.ndarray:
    """Course over ground along a true track (rad), from successive points more than 0.5 m apart."""
    pts = [seg[0, :2]]
    for p in seg[1:, :2]:
        if float(np.hypot(*(p - pts[-1]))) > 0.5:
            pts.append(p)
    arr = np.asarray(pts)
    if len(arr) < 2:
        return np.zeros(0)
    d = np.diff(arr, axis=0)
    return np.arctan2(d[:, 1], d[:, 0])


#: A depth, altitude or keep-out limit of the goal's constraints is verified within this of the limit (m):
#: the depth controller's overshoot.
CONSTRAINT_TOLERANCE_M = 1.5
#: A landmark the operator said to keep away from: the true track must stay this far outside its charted
#: horizontal footprint (m).
NO_GO_MARGIN_M = 5.0


def _worst_after_entry(values: np.ndarray, limit: float, upper: bool) -> tuple[float, float]:
    """The worst value (the largest if ``limit`` is an ``upper`` bound, else the smallest) from the first sample
    inside the limit on, and the limit it is held to. A vehicle deployed outside a limit must first get in;
    one that never got in (a short task flown on its way in) is held to where it started instead: it may not
    have gone further out."""
    inside = values <= limit if upper else values >= limit
    if inside.any():
        tail = values[int(np.argmax(inside)):]
        held_to = limit
    else:
        tail = values
        held_to = float(values[0])
    return float(tail.max() if upper else tail.min()), held_to


#: A speed the operator said is kept when the true speed through the water stays within this of it (m/s), at its
#: 98th percentile (the speed controller's overshoot after a turn is brief) ...
SPEED_TOLERANCE_M_S = 0.15
#: ... and, while the vehicle is under way (faster than this, m/s), its median speed through the water is no
#: more than ``SPEED_SHORTFALL_M_S`` under it (slowing for a replan or a turn is allowed; ignoring the speed is not)
UNDER_WAY_M_S = 0.2
SPEED_SHORTFALL_M_S = 0.25


def verify_constraints(world: Any, goal: Any, true_ned_m: np.ndarray,
                       true_speed_m_s: np.ndarray | None = None) -> list[dict[str, Any]]:
    """The goal's constraints (``goal.constraints``) checked on the true trajectory, one entry per limit the
    operator set: ``constraint``, ``limit``, ``verified``, ``verification`` (why) and the true value.

    * ``max_depth_m`` / ``min_depth_m``: the true depth stays within ``CONSTRAINT_TOLERANCE_M`` of the limit
      from the first moment it is inside (a vehicle deployed outside the limit gets in first; one that never
      got in may not have gone further out than it started: :func:`_worst_after_entry`);
    * ``min_altitude_m``: the true height above the true seabed, likewise;
    * ``no_go_ids``: the true track stays ``NO_GO_MARGIN_M`` outside the landmark's horizontal footprint
      (its bounding radius in the horizontal plane); ``no_go_areas``: outside each disc; both from the first
      moment outside (a vehicle deployed inside a zone must first leave it).

    * ``speed_m_s``: the true speed through the water (``true_speed_m_s``, one per sample; not over ground, which
      includes the current) stays within ``SPEED_TOLERANCE_M_S`` of the speed said at its 98th percentile, and
      its median while under way is at most ``SPEED_SHORTFALL_M_S`` under it; without the speeds it is unverified."""
    c = getattr(goal, "constraints", None)
    if c is None or len(true_ned_m) == 0:
        return []
    tol = CONSTRAINT_TOLERANCE_M
    z = true_ned_m[:, 2]
    out: list[dict[str, Any]] = []

    def add(name: str, limit: Any, ok: bool, why: str, **ev: Any) -> None:
        out.append({"constraint": name, "limit": limit, "verified": bool(ok), "verification": why, **ev})

    def judge(name: str, values: np.ndarray, lim: float, upper: bool, what: str, beyond: str, key: str) -> None:
        """A depth or altitude limit: the worst true value from the first moment inside, within ``tol``."""
        worst, held = _worst_after_entry(values, lim, upper=upper)
        ok = worst <= held + tol if upper else worst >= held - tol
        add(name, lim, ok, f"{what} {worst:.1f} m against the limit {lim:g} m"
            + ("" if ok else f" (more than {tol:g} m {beyond})"), **{key: round(worst, 2)})

    if c.max_depth_m is not None:
        judge("max_depth_m", z, float(c.max_depth_m), True, "deepest true depth", "past it", "true_max_depth_m")
    if c.min_depth_m is not None:
        judge("min_depth_m", z, float(c.min_depth_m), False, "shallowest true depth", "above it", "true_min_depth_m")
    if c.min_altitude_m is not None:
        seabed = np.asarray(world.bathymetry.seabed_depth_at(true_ned_m[:, 0], true_ned_m[:, 1], outside="nan"),
                            dtype=float)
        alt = np.where(np.isfinite(seabed), seabed - z, np.inf)  # off the map: no seabed below
        judge("min_altitude_m", alt, float(c.min_altitude_m), False, "lowest true altitude", "below it",
              "true_min_altitude_m")
    if c.speed_m_s is not None:
        lim = float(c.speed_m_s)
        v = np.asarray(true_speed_m_s if true_speed_m_s is not None else [], dtype=float)
        moving = v[v > UNDER_WAY_M_S]
        if not len(moving):
            add("speed_m_s", lim, False, "no true speed through the water was recorded while under way")
        else:
            high, typical = float(np.percentile(v, 98)), float(np.median(moving))
            fast, slow = high > lim + SPEED_TOLERANCE_M_S, typical < lim - SPEED_SHORTFALL_M_S
            why = f"true speed through the water: median {typical:.2f} m/s under way, 98th percentile {high:.2f} m/s, " \
                  f"against {lim:g} m/s"
            if fast:
                why += f" (more than {SPEED_TOLERANCE_M_S:g} m/s over it)"
            elif slow:
                why += f" (more than {SPEED_SHORTFALL_M_S:g} m/s under it)"
            add("speed_m_s", lim, not (fast or slow), why, true_median_speed_m_s=round(typical, 3),
                true_p98_speed_m_s=round(high, 3))
    ne = true_ned_m[:, :2]
    for lid in c.no_go_ids:
        try:
            lm = world.landmark(lid)
        except ConfigError:  # an id the world does not have: nothing there to keep away from
            add("no_go", lid, True, f"no object {lid!r} in the world")
            continue
        foot = 0.5 * float(np.hypot(lm.size_m[0], lm.size_m[1]))
        gaps = np.hypot(*(ne - np.asarray(lm.position_ned_m, float)[:2]).T) - foot
        gap, held = _worst_after_entry(gaps, NO_GO_MARGIN_M, upper=False)
        ok = gap >= held
        add("no_go", lid, ok, f"closest true pass {gap:.1f} m outside its footprint"
            + ("" if ok else f" (keep-out {NO_GO_MARGIN_M:g} m)"), true_min_gap_m=round(gap, 2))
    for area in c.no_go_areas:
        centre = np.asarray(area.center_ned_m, float)[:2]
        gaps = np.hypot(*(ne - centre).T) - float(area.radius_m)
        gap, held = _worst_after_entry(gaps, 0.0, upper=False)
        ok = gap >= held
        add("no_go_area", [round(float(x), 1) for x in centre] + [float(area.radius_m)], ok,
            f"closest true pass {gap:.1f} m outside the area", true_min_gap_m=round(gap, 2))
    return out
