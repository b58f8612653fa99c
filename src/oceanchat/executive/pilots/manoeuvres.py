"""Manoeuvre skills: depth changes and surfacing (circling in place, the floor kept below), a
realignment to a heading, and the literal turns and runs forward an operator asks for."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from oceanchat.core.frames import wrap_to_pi
from oceanchat.executive.context import MissionContext
from oceanchat.executive.pilots.skills import Skill
from oceanchat.vehicle import AutopilotSetpoint

if TYPE_CHECKING:
    from oceanchat.executive.pilots.goal_pilot import GoalPilot

#: A depth is reached when held within this (m) for this long (s): half the verification's tolerance, so
#: that the vehicle's own claim has room for its pressure sensor's error.
DEPTH_TOLERANCE_M = 0.5
DEPTH_HOLD_S = 10.0
#: Metres the terrain floor keeps above a minimum altitude the operator said (``GoalPilot._keep_altitude``).
SAID_ALTITUDE_SPARE_M = 1.0
#: The surface: depth at most this (m).
SURFACE_DEPTH_M = 0.5


class Loiter(Skill):
    """A skill that stays where it is while the depth changes: it circles at the turning radius to the
    side where the turn stays clear of the walls already mapped (straight on when neither does)."""

    def __init__(self, owner: GoalPilot) -> None:
        super().__init__()
        self.owner = owner
        self.side: float | None = None
        self._flipped_s = -math.inf

    def loiter_heading(self, ctx: MissionContext) -> float:
        yaw = float(ctx.nav.yaw_rad)
        alt = ctx.nav.altitude_m
        low = math.isfinite(alt) and alt < ctx.safety.min_altitude_m + 3.0
        if self.side is None or (low and ctx.time_s - self._flipped_s > 20.0):
            eng = self.owner.ltm_engine()
            pose = ctx.planning_pose()
            free = [sd for sd in (1.0, -1.0)
                    if not ctx.path_blocked(eng._escape_arc(pose, sd), ctx.safety.min_clearance_m + 2.0)]
            if low and self.side is not None:
                self.side, self._flipped_s = -self.side, ctx.time_s  # the floor rises on this side: the other
            elif len(free) == 2:
                self.side = self._more_open_side(ctx)
            else:
                self.side = free[0] if free else 0.0
            ctx.log.decision(ctx.time_s, "loiter", side={1.0: "starboard", -1.0: "port", 0.0: "none"}[self.side],
                             low_altitude=low)
        return float(wrap_to_pi(yaw + self.side * math.radians(35.0)))

    @staticmethod
    def _more_open_side(ctx: MissionContext) -> float:
        """+1 (starboard) or -1 (port): the side whose horizontal beams see further, the belief agreeing."""
        v = ctx.mapper.horizontal_beams(ctx.observation, ctx.nav.position_ned_m, ctx.nav.yaw_rad)
        score = 0.0
        for az, length in zip(v.azimuths_body_rad(), v.lengths_m, strict=True):
            if abs(math.sin(az)) > 0.3:
                h = float(wrap_to_pi(ctx.nav.yaw_rad + az))
                score += math.copysign(min(float(length), ctx.believed_free_m(h, float(length))), math.sin(az))
        return 1.0 if score >= 0.0 else -1.0


class DepthChange(Loiter):
    """Change depth at a safe pitch (the depth autopilot's), circling in place, the floor kept below.
    Done when within ``tolerance_m`` for ``hold_s``; a depth task makes it the operating depth."""

    def __init__(self, owner: GoalPilot, depth_m: float, hold_s: float = DEPTH_HOLD_S,
                 tolerance_m: float = DEPTH_TOLERANCE_M, sets_operating_depth: bool = True,
                 floor_ends_it: bool = False) -> None:
        super().__init__(owner)
        self.depth_m = float(depth_m)
        # floor_ends_it: a dive of the pilot's own (back to the cruise depth) that the operator's minimum
        # altitude stops ends there, the cruise going on at that depth; an operator's depth task fails instead
        self.floor_ends_it = floor_ends_it
        self.hold_s, self.tolerance_m, self.sets_operating_depth = float(hold_s), float(tolerance_m), sets_operating_depth
        self.heading: float | None = None
        self.held_since: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.heading is None:
            self.heading = float(ctx.nav.yaw_rad)
            low, high = self.owner.depth_band_m(ctx)
            if not low - DEPTH_TOLERANCE_M <= self.depth_m <= high + DEPTH_TOLERANCE_M:
                self.end("failed", f"refused before motion: {self.depth_m:g} m is outside the depths the operator "
                         f"allowed ({low:g}-{high:g} m)")
                return None
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        z = float(ctx.nav.position_ned_m[2])
        alt = ctx.nav.altitude_m
        deeper = self.depth_m > z + DEPTH_TOLERANCE_M
        said = self.owner.said_min_altitude_m()
        at_said = said is not None and alt < said + SAID_ALTITUDE_SPARE_M + 0.5  # the operator's floor
        if deeper and math.isfinite(alt) and (at_said or alt < ctx.safety.min_altitude_m + 3.0):
            if self.floor_ends_it:  # the pilot's own dive back to the cruise depth: it goes on at this depth
                if self.sets_operating_depth:
                    ctx.operating_depth_m = z
                self.end("done", None, depth_m=round(z, 2), held_off_the_bottom_m=said if at_said else round(alt, 2))
            else:
                asked = f" {said:g} m off the bottom, as the operator asked" if at_said else ""
                self.end("failed", f"the seabed is {alt:.1f} m below at {z:.1f} m: {self.depth_m:g} m is out of "
                         f"reach{asked}", depth_m=round(z, 2))
            return None
        if abs(z - self.depth_m) <= self.tolerance_m:
            self.held_since = ctx.time_s if self.held_since is None else self.held_since
            if ctx.time_s - self.held_since >= self.hold_s:
                if self.sets_operating_depth:
                    ctx.operating_depth_m = self.depth_m
                self.end("done", None, depth_m=round(z, 2))
                return None
        else:
            self.held_since = None
        return self.hold(ctx, self.loiter_heading(ctx), self.depth_m)


class Realign(Loiter):
    """Keep circling (at the cruise depth, or ``depth_m``) until the heading is back within 15 deg of ``heading_rad``: a
    loiter circle tangent to the track brings the vehicle back to where it left it, flying the same way
    (at most one more circle, ``max_s``)."""

    def __init__(self, owner: GoalPilot, heading_rad: float, max_s: float = 150.0,
                 depth_m: float | None = None) -> None:
        super().__init__(owner)
        self.target_heading, self.max_s = float(heading_rad), float(max_s)
        self.depth_m = depth_m  # None: the cruise depth
        self.started_s: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        self.started_s = ctx.time_s if self.started_s is None else self.started_s
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        off = abs(float(wrap_to_pi(float(ctx.nav.yaw_rad) - self.target_heading)))
        if off <= math.radians(15.0) or ctx.time_s - self.started_s > self.max_s:
            self.end("done", None, heading_off_deg=round(math.degrees(off), 1))
            return None
        return self.hold(ctx, self.loiter_heading(ctx),
                         self.owner.cruise_depth_m if self.depth_m is None else self.depth_m)


class Surface(Loiter):
    """Come up, circling in place; at the surface wait for a GPS fix and reset dead reckoning
    to it."""

    def __init__(self, owner: GoalPilot) -> None:
        super().__init__(owner)
        self.heading: float | None = None
        self.surfaced_s: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.heading is None:
            self.heading = float(ctx.nav.yaw_rad)
        z = float(ctx.nav.position_ned_m[2])
        if z <= SURFACE_DEPTH_M:
            self.surfaced_s = ctx.time_s if self.surfaced_s is None else self.surfaced_s
            fix = ctx.nav.gps_fix(ctx.observation) if ctx.observation is not None else None
            if fix is not None:
                offset = fix[:2] - ctx.nav.position_ned_m[:2]
                err = ctx.nav.reset_to_fix(fix)
                cells = ctx.mapper.shift(offset)  # the map seen from the old estimate moves with it
                ctx.log.event(ctx.time_s, "gps_fix", position_ned_m=fix, correction_m=round(err, 2),
                              map_shift_cells=list(cells),
                              heading_correction_deg=round(math.degrees(ctx.nav.heading_correction_rad), 3),
                              speed_scale=round(ctx.nav.speed_scale, 5),
                              drift_fraction=round(ctx.nav.absolute_drift_fraction, 5))
                self.end("done", None, depth_m=round(z, 2), fix_ne_m=[round(float(x), 2) for x in fix[:2]],
                         correction_m=round(err, 2))
                return None
            if ctx.time_s - self.surfaced_s > 120.0:
                self.end("failed", "no GPS fix after 120 s at the surface", depth_m=round(z, 2))
                return None
        return self.hold(ctx, self.loiter_heading(ctx), 0.0)  # cruise speed: the fins need it to climb


class Turn(Skill):
    """The operator's literal turn by an angle (+ to starboard), refused if the turn circle would cross
    mapped terrain."""

    def __init__(self, owner: GoalPilot, angle_rad: float) -> None:
        super().__init__()
        self.owner, self.angle = owner, float(angle_rad)
        self.turned = 0.0
        self.last: float | None = None

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        yaw = float(ctx.nav.yaw_rad)
        if self.last is None:
            r = self.owner.model.min_turn_radius_m * 1.2
            side = 1.0 if self.angle > 0 else -1.0
            arc = self.owner.ltm_engine()._escape_arc(ctx.planning_pose(), side) if r > 0 else np.zeros((0, 2))
            if len(arc) and ctx.path_blocked(arc, ctx.safety.min_clearance_m):
                self.end("failed", "refused before motion: the turn would cross mapped terrain")
                return None
            self.last = yaw
        self.turned += float(wrap_to_pi(yaw - self.last))
        self.last = yaw
        remaining = abs(self.angle) - abs(self.turned)
        if remaining <= math.radians(3.0):
            self.end("done", None, turned_deg=round(math.degrees(self.turned), 1))
            return None
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        step = math.copysign(min(remaining, math.radians(45.0)), self.angle)
        return self.hold(ctx, float(wrap_to_pi(yaw + step)))


#: The seabed's rise (m per m flown) beyond which the depth autopilot cannot climb with it while flying on (its
#: pitch limit less the response: it climbs about 0.15 m per m), so a literal run forward stops and climbs in place.
CLIMB_GRADIENT = 0.15
#: The rise is measured over the last this many metres flown (at least half of it), by the DVL's seabed depth.
RISE_WINDOW_M = 15.0
#: ... and projected this far ahead (m): where the floor would come closer than the terrain floor's altitude there,
#: the vehicle climbs now, by the shortfall twice as far ahead (a climb costs a circle: one should clear the bank)
#: and ``CLIMB_SPARE_M`` more.
RISE_LOOKAHEAD_M = 20.0
CLIMB_SPARE_M = 3.0
#: The rise is read only while the vehicle holds its operating depth (within this, m): in a climb or a dive the
#: DVL's altitude lags the depth sensor and the seabed would seem to move with the vehicle.
LEVEL_TOLERANCE_M = 0.5


class SeabedRise:
    """The seabed's rise under the vehicle per metre flown, from the DVL (seabed depth = depth + altitude) over
    the last ``RISE_WINDOW_M`` flown at a steady depth: a least-squares slope, None until half the window is
    covered."""

    def __init__(self) -> None:
        self.s_m: list[float] = []
        self.seabed_m: list[float] = []

    def note(self, ctx: MissionContext) -> None:
        s, z = float(ctx.nav.distance_m), float(ctx.nav.position_ned_m[2])
        alt = ctx.nav.altitude_m
        if abs(z - ctx.operating_depth_m) > LEVEL_TOLERANCE_M or not math.isfinite(alt):
            self.clear()
            return
        if self.s_m and s - self.s_m[-1] < 0.5:
            return
        self.s_m.append(s)
        self.seabed_m.append(z + float(alt))
        while self.s_m[-1] - self.s_m[0] > RISE_WINDOW_M:
            self.s_m.pop(0)
            self.seabed_m.pop(0)

    def rise(self) -> float | None:
        if len(self.s_m) < 4 or self.s_m[-1] - self.s_m[0] < 0.5 * RISE_WINDOW_M:
            return None
        slope = float(np.polyfit(np.asarray(self.s_m), np.asarray(self.seabed_m), 1)[0])
        return -slope  # the seabed's depth falls where it rises

    def clear(self) -> None:
        """Forget the samples (the next look starts a new window)."""
        self.s_m.clear()
        self.seabed_m.clear()


class Forward(Skill):
    """The operator's literal move forward, refused if the straight line crosses mapped terrain."""

    def __init__(self, owner: GoalPilot, distance_m: float) -> None:
        super().__init__()
        self.owner, self.distance_m = owner, float(distance_m)
        self.start_m: float | None = None
        self.heading = 0.0

    def step(self, ctx: MissionContext) -> AutopilotSetpoint | None:
        if self.start_m is None:
            self.heading = float(ctx.nav.yaw_rad)
            u = np.array([math.cos(self.heading), math.sin(self.heading)])
            line = ctx.position_ne_m[None, :] + np.linspace(0.0, self.distance_m, 20)[:, None] * u[None, :]
            if ctx.path_blocked(line, ctx.safety.min_clearance_m + 1.0):
                self.end("failed", "refused before motion: mapped terrain lies on the line ahead")
                return None
            self.start_m = ctx.nav.distance_m
        flown = ctx.nav.distance_m - self.start_m
        if flown >= self.distance_m:
            self.end("done", None, distance_m=round(flown, 2))
            return None
        if not self.owner.clearance_ok(ctx):
            self.end("failed", ctx.reason)
            return None
        return self.hold(ctx, self.heading)
