"""Tracking skills: follow a planned path (an orbit around an object, a survey's lawnmower lanes),
reaching its start with the navigator first."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.core.requests import PhotoRequest
from oceanchat.executive.context import MissionContext, PathTracker
from oceanchat.executive.pilots.geometry import lawnmower, orbit_path, standoff_point
from oceanchat.executive.pilots.navigate import Navigate
from oceanchat.executive.pilots.photos import INSPECT_PHOTOS, point_camera
from oceanchat.executive.pilots.skills import Skill, bearing_rad
from oceanchat.vehicle import AutopilotSetpoint

if TYPE_CHECKING:
    from oceanchat.executive.pilots.goal_pilot import GoalPilot

#: Distance kept from an object's charted extent when approaching it (m).
STANDOFF_M = 10.0
#: Orbit radius: at least this multiple of the vehicle's minimum turning radius.
ORBIT_RADIUS_FACTOR = 1.5


def orbit_radius_m(min_turn_radius_m: float, landmark: Any) -> float:
    """The radius of an orbit around ``landmark``: clear of its charted extent by the standoff, and wide
    enough for the vehicle to turn."""
    return max(ORBIT_RADIUS_FACTOR * min_turn_radius_m, float(landmark.radius_m) + STANDOFF_M)


class Track(Skill):
    """Fly a fixed path (an orbit, a lawnmower) with LOS tracking, the safety clearance and a look-out
    for mapped obstacles on the path ahead."""

    def __init__(self, owner: GoalPilot, approach: Navigate | None) -> None:
        super().__init__()
        self.owner, self.approach = owner, approach
        self.tracker: PathTracker | None = None
        self.started_s = 0.0
        self.expected_s = 0.0
        self._steps = 0

    def build(self, ctx: MissionContext) -> FloatArray:
        raise NotImplementedError

    def progress(self, ctx: MissionContext) -> bool:
        """Update what was flown; True once the path's purpose is achieved."""
        raise NotImplementedError

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.approach is not None and self.approach.status == "active":
            sp = self.approach.step(ctx)
            if self.approach.status == "active":
                return sp
            if self.approach.status == "failed":
                self.end("failed", f"could not reach the start: {self.approach.reason}")
                return None
        if ctx.done:
            self.end("failed", ctx.reason)
            return None
        if self.tracker is None:
            path = self.build(ctx)
            self.tracker = PathTracker(path, ctx.operating_depth_m, lookahead_m=self.owner.cfg.lookahead_m)
            self.started_s = ctx.time_s
            self.expected_s = self.tracker.length_m / max(ctx.speed_m_s, 0.1)
            ctx.planned_paths.append(np.asarray(path, float).copy())
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        if self.progress(ctx):
            return None
        self._steps += 1
        pos = ctx.position_ne_m
        # the look-out on the monitoring period, as the navigators' (the clearance above every step)
        ahead = self.tracker.remaining(pos, 40.0) if self._steps % self.owner.cfg.check_period_steps == 0 else None
        if ahead is not None and ctx.path_blocked(ahead, self.owner.cfg.margin_m - 1.5):
            ctx.log.event(ctx.time_s, "obstacle_on_path", position_ne_m=pos)
            self.end("failed", "a mapped obstacle lies on the planned track ahead")
            return None
        if ctx.time_s - self.started_s > 2.0 * self.expected_s + 60.0:
            self.end("failed", f"the track took over {ctx.time_s - self.started_s:.0f} s")
            return None
        heading, depth, _ = self.tracker.update(ctx)
        return AutopilotSetpoint(heading_rad=heading, depth_m=depth, speed_m_s=ctx.speed_m_s)


class Orbit(Track):
    """Orbit a landmark ``turns`` times (clockwise, the object to starboard); with ``photos`` one photo
    per quarter, the camera panned at the object."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, turns: int, photos: bool,
                 legs: Sequence[Any], arcs: Sequence[Any]) -> None:
        self.centre = np.asarray(landmark.position_ned_m, float)
        self.radius_m = orbit_radius_m(owner.model.min_turn_radius_m, landmark)
        approach = Navigate(owner, lambda ctx: standoff_point(self.centre, ctx.position_ne_m, self.radius_m),
                             owner.cfg.arrive_m, legs)
        super().__init__(owner, approach)
        self.index, self.landmark_id, self.turns, self.photos = index, landmark.id, int(turns), photos
        self.arcs = list(arcs)
        self.swept = 0.0
        self._last_angle: float | None = None
        self.shots: list[str] = []
        self._asked = -1

    def _angle(self, ctx: MissionContext) -> float:
        d = ctx.position_ne_m - self.centre[:2]
        return math.atan2(float(d[1]), float(d[0]))

    def build(self, ctx: MissionContext) -> FloatArray:
        self._last_angle = self._angle(ctx)
        self.evidence |= {"orbit_started_s": round(ctx.time_s, 2), "radius_m": round(self.radius_m, 1), "centre_ne_m": [float(x) for x in self.centre[:2]]}
        return orbit_path(self.centre, self.radius_m, self._last_angle, 2 * math.pi * self.turns + math.radians(30))

    def progress(self, ctx: MissionContext) -> bool:
        a = self._angle(ctx)
        if self._last_angle is not None:
            self.swept += float(wrap_to_pi(a - self._last_angle))
        self._last_angle = a
        k = int(max(self.swept, 0.0) // (math.pi / 2))
        if self.arcs:
            ctx.task = str(self.arcs[min(k, len(self.arcs) - 1)])
        if self.photos:
            if self._asked >= 0 and len(ctx.photos) > self._asked:
                self.shots.append(ctx.photos[self._asked])
                self._asked = -1
            if self._asked < 0 and len(self.shots) < min(k, INSPECT_PHOTOS):
                pan, tilt = point_camera(ctx.nav.position_ned_m, ctx.nav.yaw_rad, self.centre)
                self._asked = len(ctx.photos)
                ctx.photo_requests.append(PhotoRequest(self.index, self.landmark_id, pan, tilt, ctx.time_s,
                                                       f"{self.landmark_id}-{len(self.shots) + 1}"))
        enough = not self.photos or len(self.shots) >= INSPECT_PHOTOS
        if self.swept >= 2 * math.pi * self.turns and enough:
            self.end("done", None, swept_deg=round(math.degrees(self.swept), 1), photos=list(self.shots))
            return True
        self.evidence["swept_deg"] = round(math.degrees(self.swept), 1)
        return False


#: A survey's progress is read this far (m of path) ahead of what was flown so far, at most.
SURVEY_PROGRESS_AHEAD_M = 25.0


class Survey(Track):
    """A lawnmower over the area, lanes spaced by the survey sensor's swath at the believed altitude."""

    def __init__(self, owner: GoalPilot, task: Any, centre_ne_m: FloatArray, legs: Sequence[Any]) -> None:
        self.task, self.centre = task, np.asarray(centre_ne_m, float)[:2]
        self.ends: FloatArray | None = None
        self.path: FloatArray | None = None
        self.done_m = 0.0  # arc length of the lawnmower flown so far
        approach = Navigate(owner, self._first_end, owner.cfg.arrive_m, legs)
        super().__init__(owner, approach)

    def _layout(self, ctx: MissionContext) -> None:
        # the altitude the lanes will be flown at: the DVL's now, moved to the operating depth
        alt = (ctx.nav.altitude_m + float(ctx.nav.position_ned_m[2]) - ctx.operating_depth_m
               if math.isfinite(ctx.nav.altitude_m) else None)
        lanes, spacing, swath = self.owner.survey_lanes(self.task, alt)
        yaw = bearing_rad(ctx.position_ne_m, self.centre) if float(np.hypot(*(self.centre - ctx.position_ne_m))) > 1.0 \
            else float(ctx.nav.yaw_rad)
        r = self.owner.model.min_turn_radius_m * 1.2
        self.path, self.ends = lawnmower(self.centre, float(self.task.width_m), float(self.task.length_m), yaw,
                                         lanes, r)
        self.evidence |= {"area": {"centre_ne_m": [float(x) for x in self.centre], "width_m": float(self.task.width_m),
                                   "length_m": float(self.task.length_m), "yaw_rad": round(yaw, 4)},
                          "lanes": lanes, "track_spacing_m": round(spacing, 2), "swath_m": round(swath, 2),
                          "altitude_estimate_m": None if alt is None else round(alt, 1)}

    def _first_end(self, ctx: MissionContext) -> FloatArray:
        self._layout(ctx)
        assert self.ends is not None
        return self.ends[0]

    def build(self, ctx: MissionContext) -> FloatArray:
        if self.path is None:
            self._layout(ctx)
        assert self.path is not None
        return self.path

    def progress(self, ctx: MissionContext) -> bool:
        """The lanes are flown in order: progress is read near what was flown so far (``SURVEY_PROGRESS_AHEAD_M``
        on), never off a later lane a bulb turn passes close to (a nearest point anywhere on the path had ended a
        100 x 60 m survey two lanes early, claiming it all flown)."""
        assert self.tracker is not None
        done_m = self.done_m = max(self.done_m, self.tracker.progress_near_m(ctx.position_ne_m, self.done_m,
                                                                            SURVEY_PROGRESS_AHEAD_M))
        self.evidence["flown_fraction"] = round(done_m / max(self.tracker.length_m, 1e-6), 3)
        if done_m >= self.tracker.length_m - 3.0 or self.tracker.los.done:
            self.end("done", None)
            return True
        return False
