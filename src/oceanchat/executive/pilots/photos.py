"""Photo skills: a photo of a target (the camera pointed from the believed pose), a photo pass that
runs in over an object within the camera's visibility, and an inspection's cloverleaf of passes."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.core.requests import PhotoRequest
from oceanchat.executive.context import MissionContext
from oceanchat.executive.pilots.geometry import run_in_course, standoff_point
from oceanchat.executive.pilots.manoeuvres import DepthChange, Realign
from oceanchat.executive.pilots.navigate import Navigate
from oceanchat.executive.pilots.skills import Skill, bearing_rad
from oceanchat.vehicle import AutopilotSetpoint

if TYPE_CHECKING:
    from oceanchat.executive.pilots.goal_pilot import GoalPilot

#: Photos of an inspection, one per quarter of the orbit.
INSPECT_PHOTOS = 4
#: A photo pass shoots within this horizontal distance of the object's centre (m), or on the way out
#: when it came this close; a pass that came no closer is flown again, at most PASS_TRIES times.
PASS_HIT_M = 4.0
PASS_CLOSE_M = 6.0
PASS_TRIES = 3
#: A photo pass runs in at its photo depth: the run-in may change depth by at most this much per metre
#: flown before ``PASS_HOLD_OFF_M`` from the object's extent (conservative: the depth autopilot's pitch
#: limit gives about 0.15 m per m at 1 m/s); a larger change is made first, circling at the run-in
#: point, well clear of the object, rather than close to it, where a turn to hold off could sweep into it.
PASS_DEPTH_PER_M = 0.1
PASS_HOLD_OFF_M = 25.0
#: Depth within this (m) of the photo depth counts as at it, for running in.
PASS_DEPTH_TOLERANCE_M = 1.5
#: A pass from a set bearing (an inspection's cloverleaf) steers onto the line in from that bearing,
#: aiming this far (m) along it.
PASS_LOS_LOOKAHEAD_M = 15.0
#: ... and, at its run-in point, circles round first when heading more than this off the line's course.
PASS_ALIGN_RAD = math.radians(45.0)


def point_camera(nav_position_ned_m: FloatArray, nav_yaw_rad: float, target_ned_m: FloatArray) -> tuple[float, float]:
    """(pan_rad, tilt_rad) that point the camera from the believed pose at ``target_ned_m``."""
    p, t = np.asarray(nav_position_ned_m, float), np.asarray(target_ned_m, float)
    pan = float(wrap_to_pi(bearing_rad(p, t) - nav_yaw_rad))
    h = float(np.hypot(*(t[:2] - p[:2])))
    tilt = -math.atan2(float(t[2] - p[2]), max(h, 1e-6))
    return pan, tilt


class Photo(Skill):
    def __init__(self, index: int, target_id: str | None, target_ned_m: FloatArray | None,
                 label: str | None = None) -> None:
        super().__init__()
        self.index, self.target_id, self.target_ned_m = index, target_id, target_ned_m
        self.label = label or target_id or "ahead"
        self.asked = -1

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.asked < 0:
            pan, tilt = (0.0, 0.0) if self.target_ned_m is None else point_camera(
                ctx.nav.position_ned_m, ctx.nav.yaw_rad, self.target_ned_m)
            self.asked = len(ctx.photos)
            ctx.photo_requests.append(PhotoRequest(self.index, self.target_id, pan, tilt, ctx.time_s, self.label))
            self.evidence |= {"pan_deg": round(math.degrees(pan), 1), "tilt_deg": round(math.degrees(tilt), 1)}
            return self.hold(ctx)
        if len(ctx.photos) > self.asked:
            self.end("done", None, photo=ctx.photos[self.asked])
            return None
        return self.hold(ctx)


class PhotoPass(Skill):
    """Photograph a landmark from within the camera's visibility range: approach a run-in point, then
    fly over the object's centre a few metres above its top (the depth autopilot brings the vehicle
    down on the run-in) and take the photo, the camera pointed at the centre, where the vehicle
    believes it passes closest. With no visibility figure, or already close enough, it shoots at once."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, visibility_m: float | None,
                 legs: Sequence[Any], from_bearing_rad: float | None = None, label: str | None = None) -> None:
        super().__init__()
        self.owner, self.index, self.lm, self.vis = owner, index, landmark, visibility_m
        self.from_bearing, self.label = from_bearing_rad, label or landmark.id
        self.centre = np.asarray(landmark.position_ned_m, float)
        self.top_m = float(self.centre[2]) - 0.5 * float(landmark.height_m)
        above = 4.0 if visibility_m is None else min(4.0, 0.5 * visibility_m)
        self.photo_depth_m = max(1.0, self.top_m - above)
        self.run_in_m = float(landmark.radius_m) + 60.0
        self.approach = Navigate(owner, self._run_in_point, owner.cfg.arrive_m, legs)
        self.settle: DepthChange | None = None
        self.align: Realign | None = None
        self.photo: Photo | None = None
        self.phase = "start"
        self.best_h = math.inf
        self.tries = 0

    def _run_in_point(self, ctx: MissionContext) -> FloatArray:
        if self.from_bearing is None:
            return standoff_point(self.centre, ctx.position_ne_m, self.run_in_m)
        b = self.from_bearing
        return self.centre[:2] + self.run_in_m * np.array([math.cos(b), math.sin(b)])

    def _surface_distance(self, ctx: MissionContext) -> float:
        p = ctx.nav.position_ned_m
        h = max(float(np.hypot(*(p[:2] - self.centre[:2]))) - float(self.lm.radius_m), 0.0)
        dz = max(self.top_m - float(p[2]), float(p[2]) - (float(self.centre[2]) + 0.5 * float(self.lm.height_m)), 0.0)
        return float(math.hypot(h, dz))

    def _depth_off_m(self, ctx: MissionContext) -> float:
        return abs(float(ctx.nav.position_ned_m[2]) - self.photo_depth_m)

    def _rises_past_top(self, ctx: MissionContext) -> bool:
        """Whether the way to the photo depth crosses the object's own depth: the vehicle is not clear above
        its top (a mid-water object over the cruise depth). From above, the way down to the photo depth
        (above the top) never does, and holding off near the object is safe."""
        z = float(ctx.nav.position_ned_m[2])
        return z > self.top_m - ctx.safety.min_clearance_m and self.photo_depth_m < z - PASS_DEPTH_TOLERANCE_M

    def _run_in_reaches_depth(self, ctx: MissionContext) -> bool:
        """Whether the run-in from here is safe for depth: from above the object, always; from below its top,
        when the photo depth is reached before ``PASS_HOLD_OFF_M`` of the object."""
        off = self._depth_off_m(ctx)
        if off <= PASS_DEPTH_TOLERANCE_M or not self._rises_past_top(ctx):
            return True
        h = float(np.hypot(*(ctx.position_ne_m - self.centre[:2])))
        runway = h - float(self.lm.radius_m) - PASS_HOLD_OFF_M
        return runway > 0.0 and off - PASS_DEPTH_TOLERANCE_M <= PASS_DEPTH_PER_M * runway

    def _run_in_course(self, ctx: MissionContext) -> float:
        """The course of the run-in: at the object's centre; for a pass from a set bearing, along the line
        in from that bearing (:func:`run_in_course`), so that the side the photo sees is the bearing's,
        wherever the turn at the run-in point left the vehicle."""
        if self.from_bearing is None:
            return bearing_rad(ctx.position_ne_m, self.centre)
        return run_in_course(ctx.position_ne_m, self.centre, self.from_bearing, PASS_LOS_LOOKAHEAD_M, PASS_HIT_M)

    def _part(self, ctx: MissionContext, part: Skill, failure: str) -> tuple[str, AutopilotSetpoint | None]:
        """Step a part of the pass: ("active", its setpoint), ("failed", None) with the pass ended, or ("done", None)."""
        sp = part.step(ctx)
        if part.status == "active":
            return "active", sp
        if part.status == "failed":
            self.end("failed", f"{failure}: {part.reason}")
            return "failed", None
        return "done", None

    def _again(self, ctx: MissionContext, why: str, **detail: Any) -> bool:
        """A new run-in from the run-in point (False when the tries are spent: the pass has failed)."""
        self.tries += 1
        ctx.log.event(ctx.time_s, why, target=self.lm.id, attempt=self.tries, **detail)
        if self.tries >= PASS_TRIES:
            return False
        self.approach = Navigate(self.owner, self._run_in_point, self.owner.cfg.arrive_m)
        self.phase, self.best_h = "approach", math.inf
        return True

    def _within_limits(self, ctx: MissionContext) -> str | None:
        """Keep the photo depth within the depths the operator allowed; why the pass cannot be flown there (the
        object's top out of the camera's reach from the shallowest allowed, or no room above it), else None."""
        low, high = self.owner.depth_band_m(ctx)
        want = self.photo_depth_m
        self.photo_depth_m = min(max(want, low), high)
        if self.photo_depth_m == want:
            return None
        if self.photo_depth_m > self.top_m - 1.0:
            return (f"cannot be flown: a pass over {self.lm.id} flies above its top ({self.top_m:.0f} m), "
                    f"shallower than the operator allowed ({low:g} m)")
        if self.vis is not None and self.top_m - self.photo_depth_m > 0.6 * self.vis:
            return (f"cannot be flown: {self.lm.id}'s top is at {self.top_m:.0f} m, beyond the camera's reach "
                    f"in this water ({0.6 * self.vis:.0f} m) from {self.photo_depth_m:g} m, the deepest the operator "
                    "allowed")
        return None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.phase == "start":
            why = self._within_limits(ctx)
            if why is not None:
                self.end("failed", why)
                return None
            if self.from_bearing is not None:
                near_run_in = float(np.hypot(*(ctx.position_ne_m - self._run_in_point(ctx)))) < self.owner.cfg.arrive_m
                self.phase = "settle" if near_run_in else "approach"
            else:
                close = self.vis is None or self._surface_distance(ctx) <= 0.6 * self.vis
                far = float(np.hypot(*(ctx.position_ne_m - self.centre[:2]))) > self.run_in_m + 10.0
                # too close to reach the photo depth on the way in: out to the run-in point first
                self.phase = "shoot" if close else (
                    "approach" if far or not self._run_in_reaches_depth(ctx) else "run")
        if self.phase == "approach":
            state, sp = self._part(ctx, self.approach, "could not reach the run-in point")
            if state != "done":
                return sp
            self.phase = "settle"
            # the run-in is judged on the chart: it starts from a fix when the bound has grown past half the
            # limit since the task's own (a long way round to this pass's bearing, or a dive on the way)
            if self.owner.fix_if_loose(ctx, before=f"photo pass of {self.label}"):
                return AutopilotSetpoint(heading_rad=float(ctx.nav.yaw_rad), depth_m=float(ctx.nav.position_ned_m[2]),
                                         speed_m_s=ctx.speed_m_s)
        if self.phase == "settle":
            # at the run-in point: to the photo depth here, clear of the object, unless the run-in gets there
            if self.settle is None and self._run_in_reaches_depth(ctx):
                self.phase = "align"
            else:
                if self.settle is None:
                    ctx.task = f"take_photo({self.lm.id}): to {self.photo_depth_m:.0f} m at the run-in point"
                    self.settle = DepthChange(self.owner, self.photo_depth_m, hold_s=0.0,
                                         tolerance_m=PASS_DEPTH_TOLERANCE_M - 0.5, sets_operating_depth=False)
                state, sp = self._part(ctx, self.settle, "could not reach the photo depth")
                if state != "done":
                    return sp
                self.settle, self.phase = None, "align"
        if self.phase == "align":
            # a pass from a set bearing: the run-in starts heading in along its line (the circling at the
            # depth, or the approach, may have left it heading anywhere), else it sees another side
            if self.align is None:
                inbound = None if self.from_bearing is None else float(wrap_to_pi(self.from_bearing + math.pi))
                if inbound is None or abs(float(wrap_to_pi(ctx.nav.yaw_rad - inbound))) <= PASS_ALIGN_RAD:
                    self.phase = "run"
                else:
                    ctx.task = f"take_photo({self.lm.id}): round onto the run-in"
                    self.align = Realign(self.owner, inbound, depth_m=self.photo_depth_m)
            if self.align is not None:
                state, sp = self._part(ctx, self.align, "could not turn onto the run-in")
                if state != "done":
                    return sp
                self.align, self.phase = None, "run"
        if self.phase == "run":
            if not self.owner.clearance_ok(ctx):
                self.end("failed", ctx.reason)
                return None
            h = float(np.hypot(*(ctx.position_ne_m - self.centre[:2])))
            receding = h > self.best_h + 1.0
            if h <= PASS_HIT_M or (receding and self.best_h <= PASS_CLOSE_M):
                self.phase = "shoot"
            elif receding and self.best_h < float(self.lm.radius_m) + 30.0:
                # the pass missed the object (a turn too wide, a current): a new run-in from further out
                best = self.best_h
                if not self._again(ctx, "photo_pass_missed", closest_m=round(best, 1)):
                    self.end("failed", f"{PASS_TRIES} run-ins passed {self.lm.id} at {best:.0f} m at best")
                    return None
                return self.step(ctx)
            elif (self._depth_off_m(ctx) > PASS_DEPTH_TOLERANCE_M and self._rises_past_top(ctx)
                  and h < float(self.lm.radius_m) + PASS_HOLD_OFF_M):
                # this near, still to rise past the object's top: never run in at it, nor turn away this
                # close at its depth; out to the run-in point, settle at the photo depth there, run in again
                off = self._depth_off_m(ctx)
                if not self._again(ctx, "photo_pass_off_depth", depth_off_m=round(off, 1)):
                    self.end("failed", f"{PASS_TRIES} run-ins reached {self.lm.id} {off:.1f} m off "
                                       f"the photo depth ({self.photo_depth_m:.0f} m)")
                    return None
                return self.step(ctx)
            else:
                course = self._run_in_course(ctx)
                speed = min(1.0, ctx.speed_m_s)
                off_depth = self._depth_off_m(ctx) > PASS_DEPTH_TOLERANCE_M
                if off_depth and h < float(self.lm.radius_m) + PASS_HOLD_OFF_M:
                    # above the object, not down at the photo depth yet: hold off (circle) while descending
                    ctx.task = f"take_photo({self.lm.id}): reaching {self.photo_depth_m:.0f} m before the run-in"
                    self.best_h = math.inf
                    return AutopilotSetpoint(heading_rad=float(wrap_to_pi(course + math.pi / 2)),
                                             depth_m=self.photo_depth_m, speed_m_s=speed)
                self.best_h = min(self.best_h, h)
                ctx.task = f"take_photo({self.lm.id}): run in over it"
                return AutopilotSetpoint(heading_rad=ctx.heading_for_course(course, speed),
                                         depth_m=self.photo_depth_m, speed_m_s=speed)
        if self.photo is None:
            self.photo = Photo(self.index, self.lm.id, self.centre, self.label)
            self.evidence["believed_surface_distance_m"] = round(self._surface_distance(ctx), 2)
        sp = self.photo.step(ctx)
        if self.photo.status != "active":
            self.evidence.update(self.photo.evidence)
            self.end(self.photo.status, self.photo.reason)
            return None
        return AutopilotSetpoint(heading_rad=sp.heading_rad if sp is not None else ctx.nav.yaw_rad,
                                 depth_m=self.photo_depth_m if self.phase != "shoot" or self.vis else
                                 ctx.operating_depth_m, speed_m_s=min(1.0, ctx.speed_m_s))


class PhotoPasses(Skill):
    """An inspection where the water is too murky for an orbit the vehicle can turn: a cloverleaf of
    ``INSPECT_PHOTOS`` photo passes over the object, each run in from a bearing a quarter turn on from
    the last (the first from where the vehicle is), so the photos see it from distinct sides."""

    def __init__(self, owner: GoalPilot, index: int, landmark: Any, visibility_m: float | None,
                 legs: Sequence[Any]) -> None:
        super().__init__()
        self.owner, self.index, self.lm, self.vis, self.legs = owner, index, landmark, visibility_m, list(legs)
        self.passes: list[PhotoPass] = []
        self.k = 0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if not self.passes:
            c = np.asarray(self.lm.position_ned_m, float)[:2]
            b0 = bearing_rad(c, ctx.position_ne_m)
            self.passes = [PhotoPass(self.owner, self.index, self.lm, self.vis, self.legs if k == 0 else (),
                                      b0 + k * math.pi / 2, f"{self.lm.id}-{k + 1}") for k in range(INSPECT_PHOTOS)]
            self.evidence |= {"mode": "passes", "pass_bearings_deg": [round(math.degrees(b0 + k * math.pi / 2) % 360, 1)
                                                                       for k in range(INSPECT_PHOTOS)]}
        while self.k < len(self.passes):
            p = self.passes[self.k]
            sp = p.step(ctx)
            if sp is not None and p.status == "active":
                return sp
            if p.status != "done":
                self.end("failed", f"photo pass {self.k + 1}: {p.reason}", photos=self._photos())
                return None
            self.k += 1
        self.end("done", None, photos=self._photos())
        return None

    def _photos(self) -> list[str]:
        return [str(p.evidence["photo"]) for p in self.passes if "photo" in p.evidence]
