"""The ``llm`` baseline for any goal: the language planner composes the whole open-loop sequence from
the scene summary alone (no task planner, no motion planner, no replanning). Navigation is a turn onto
the bearing and straight legs; an orbit is a polygon of turns and chords; a survey is lanes joined by
quarter turns; a photo is pointed where the plan expects the vehicle to be. Each action carries the
goal task it serves, and a task is claimed done when its actions have been flown."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.executive.pilots.geometry import standoff_point
from oceanchat.executive.pilots.goal_pilot import survey_centre
from oceanchat.executive.pilots.tracks import STANDOFF_M, orbit_radius_m
from oceanchat.executive.pipelines import OpenLoopAction, actions_from_goal_tasks, compose_straight_line
from oceanchat.tasks.missions import default_lanes

ORBIT_CHORDS = 12  # per full orbit


def _turn(delta: float, i: int) -> OpenLoopAction:
    side = "turn_right" if delta > 0 else "turn_left"
    return OpenLoopAction("turn", delta, f"{side}({abs(math.degrees(delta)):.1f} deg)", i)


class _Dead:
    """The pose the plan expects (dead reckoning on paper)."""

    def __init__(self, p: FloatArray, h: float, z: float) -> None:
        self.p, self.h, self.z = np.asarray(p, float)[:2].copy(), float(h), float(z)

    def goto(self, dest: FloatArray, i: int, leg_m: float = 100.0) -> list[OpenLoopAction]:
        acts = [OpenLoopAction(a.kind, a.value, a.label, i) for a in compose_straight_line(self.p, self.h, dest, leg_m)]
        d = np.asarray(dest, float)[:2] - self.p
        if float(np.hypot(*d)) > 1e-6:
            self.h = math.atan2(d[1], d[0])
        self.p = np.asarray(dest, float)[:2].copy()
        return acts

    def turn(self, delta: float, i: int) -> OpenLoopAction:
        self.h = float(wrap_to_pi(self.h + delta))
        return _turn(delta, i)

    def forward(self, d: float, i: int) -> OpenLoopAction:
        self.p = self.p + d * np.array([math.cos(self.h), math.sin(self.h)])
        return OpenLoopAction("forward", d, f"move_forward({d:.1f} m)", i)

    def photo(self, target_id: str | None, target_ned: FloatArray | None, i: int) -> OpenLoopAction:
        pan = tilt = 0.0
        if target_ned is not None:
            t = np.asarray(target_ned, float)
            pan = float(wrap_to_pi(math.atan2(t[1] - self.p[1], t[0] - self.p[0]) - self.h))
            tilt = -math.atan2(float(t[2]) - self.z, max(float(np.hypot(*(t[:2] - self.p))), 1e-6))
        return OpenLoopAction("photo", pan, f"take_photo({target_id or 'ahead'})", i, tilt, target_id)


def compose_open_loop(goal: Any, scene: Any, depth_m: float, min_turn_radius_m: float,
                      areas: dict[int, dict[str, Any]] | None = None) -> list[OpenLoopAction]:
    """The ``llm`` pipeline's whole sequence for ``goal`` (see the module docstring). ``areas``, when
    given, receives the rectangle each survey task's lanes cover (task index -> centre, size, yaw), the
    claim the evaluator checks."""
    tasks = list(goal.tasks)
    if len(tasks) == 1 and tasks[0].action == "transit_canyon":
        region = scene.region(tasks[0].region_id) or scene.canyons()[0]
        return [OpenLoopAction(a.kind, a.value, a.label, 0) for a in
                compose_straight_line(scene.position_ned_m[:2], float(scene.heading_rad), region.exit_ned_m)]
    me = _Dead(scene.position_ned_m, float(scene.heading_rad), depth_m)
    out: list[OpenLoopAction] = []
    for i, t in enumerate(tasks):
        a = t.action
        if a == "transit_canyon":
            region = scene.region(t.region_id) or scene.canyons()[0]
            out += me.goto(region.exit_ned_m, i)
        elif a == "go_to_position":
            out += me.goto(t.position_ned_m, i)
        elif a == "return_home":
            out += me.goto(scene.position_ned_m, i)
        elif a == "go_to_landmark":
            lm = scene.landmark(t.landmark_id)
            out += me.goto(standoff_point(lm.position_ned_m, me.p, float(lm.radius_m) + STANDOFF_M), i)
        elif a == "take_photo":
            lm = scene.landmark(t.landmark_id) if t.landmark_id else None
            out.append(me.photo(t.landmark_id, None if lm is None else lm.position_ned_m, i))
        elif a in ("inspect_object", "circle"):
            lm = scene.landmark(t.landmark_id)
            c = np.asarray(lm.position_ned_m, float)
            r = orbit_radius_m(min_turn_radius_m, lm)
            out += me.goto(standoff_point(c, me.p, r), i)
            out.append(me.turn(math.pi / 2, i))  # onto the tangent, the object to starboard
            turns = int(getattr(t, "turns", 1))
            chord = 2 * r * math.sin(math.pi / ORBIT_CHORDS)
            for k in range(ORBIT_CHORDS * turns):
                out.append(me.forward(chord, i))
                out.append(me.turn(2 * math.pi / ORBIT_CHORDS, i))
                if a == "inspect_object" and k % (ORBIT_CHORDS // 4) == ORBIT_CHORDS // 4 - 1 and k < ORBIT_CHORDS:
                    out.append(me.photo(lm.id, c, i))
        elif a == "survey_area":
            c = survey_centre(t, scene)
            lanes = default_lanes(t)
            yaw = math.atan2(c[1] - me.p[1], c[0] - me.p[0])
            if areas is not None:
                areas[i] = {"centre_ne_m": [float(c[0]), float(c[1])], "width_m": float(t.width_m),
                            "length_m": float(t.length_m), "yaw_rad": round(yaw, 4)}
            u = np.array([math.cos(yaw), math.sin(yaw)])
            v = np.array([-u[1], u[0]])
            first = c - 0.5 * float(t.length_m) * u - 0.5 * float(t.width_m) * v
            out += me.goto(first, i)
            align = float(wrap_to_pi(yaw - me.h))
            if abs(align) > 1e-3:
                out.append(me.turn(align, i))
            spacing = float(t.width_m) / (lanes - 1)
            for k in range(lanes):
                out.append(me.forward(float(t.length_m), i))
                if k + 1 < lanes:
                    side = 1.0 if k % 2 == 0 else -1.0
                    out.append(me.turn(side * math.pi / 2, i))
                    out.append(me.forward(spacing, i))
                    out.append(me.turn(side * math.pi / 2, i))
        elif a == "change_depth":
            me.z = float(t.depth_m)
            out.append(OpenLoopAction("depth", float(t.depth_m), f"change_depth({t.depth_m:g} m)", i))
        elif a == "surface":
            me.z = 0.0
            out.append(OpenLoopAction("depth", 0.0, "surface", i))
        else:
            for x in actions_from_goal_tasks([t]) or []:
                if x.kind == "turn":
                    out.append(me.turn(x.value, i))
                elif x.kind == "forward":
                    out.append(me.forward(x.value, i))
            if a in ("perception", "check"):
                out.append(OpenLoopAction("forward", 0.0, a, i))
    return out
