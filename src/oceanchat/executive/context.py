"""What a pipeline may use while it flies: the belief, the navigation estimate, the current estimate,
the event log and a planning clock. Nothing here holds ground truth.

Also the pieces every pipeline shares: :class:`PathTracker` (LOS tracking of a planned path with the
crab angle that compensates the estimated current), range-finder hit points in the navigation frame,
and the "is a known obstacle on this path?" test.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.executive.log import EventLog
from oceanchat.executive.navigation import DeadReckoning
from oceanchat.perception.current import CurrentEstimate
from oceanchat.perception.mapping import BeliefMapper
from oceanchat.perception.occupancy import clearance_from_states
from oceanchat.vehicle import LOSGuidance


@dataclass
class SafetyEnvelope:
    """Limits enforced by the executive (metres): a range-finder hit closer than
    ``min_clearance_m`` to the vehicle, an altitude below ``min_altitude_m``, a depth outside
    [``min_depth_m``, ``max_depth_m``] or a position outside the geofence (the mission area) is
    unrecoverable: abort and surface."""

    min_clearance_m: float = 2.0
    min_altitude_m: float = 2.0
    min_depth_m: float = 1.0
    max_depth_m: float = 95.0
    geofence_ne_m: tuple[float, float, float, float] = (-math.inf, math.inf, -math.inf, math.inf)


#: The planners keep this far outside a no-go object's charted radius or a no-go area (m); the evaluator
#: verifies half of it.
NO_GO_PLAN_MARGIN_M = 10.0


def _no_go_zones(constraints: Any, scene: Any) -> list[tuple[float, float, float]]:
    """The operator's no-go zones as said, as horizontal discs (north, east, radius; metres): each object named
    in ``constraints.no_go_ids`` (its charted position and radius in the scene summary) and each of
    ``constraints.no_go_areas``."""
    if constraints is None:
        return []
    out: list[tuple[float, float, float]] = []
    by_id = {lm.id: lm for lm in getattr(scene, "landmarks", ())}
    for lid in constraints.no_go_ids:
        lm = by_id.get(lid)
        if lm is not None:
            out.append((float(lm.position_ned_m[0]), float(lm.position_ned_m[1]), float(lm.radius_m)))
    for area in constraints.no_go_areas:
        out.append((float(area.center_ned_m[0]), float(area.center_ned_m[1]), float(area.radius_m)))
    return out


def no_go_discs_ne_m(constraints: Any, scene: Any) -> list[tuple[float, float, float]]:
    """The operator's no-go zones for the belief map: discs (north, east, radius; metres) widened by
    :data:`NO_GO_PLAN_MARGIN_M`."""
    return [(n, e, r + NO_GO_PLAN_MARGIN_M) for n, e, r in _no_go_zones(constraints, scene)]


def target_in_no_go(goal: Any, scene: Any) -> str | None:
    """Why the goal cannot be flown when a task's place (its landmark or position) lies inside one of the
    operator's no-go zones (their radius plus half :data:`NO_GO_PLAN_MARGIN_M`); None when none does."""
    zones = _no_go_zones(getattr(goal, "constraints", None), scene)
    if not zones:
        return None
    by_id = {lm.id: lm for lm in getattr(scene, "landmarks", ())}
    for i, task in enumerate(getattr(goal, "tasks", ())):
        lid = getattr(task, "landmark_id", None) or getattr(task, "target_id", None)
        pos = getattr(task, "position_ned_m", None)
        if lid in by_id:
            where, name = by_id[lid].position_ned_m, f"the {lid}"
        elif pos is not None:
            where, name = pos, "the position"
        else:
            continue
        n, e = float(where[0]), float(where[1])
        for cn, ce, r in zones:
            if math.hypot(n - cn, e - ce) < r + 0.5 * NO_GO_PLAN_MARGIN_M:
                return (f"task {i + 1} ({task.action}) goes to {name}, which lies inside a no-go zone the operator "
                        f"set (centre {cn:.0f} m N, {ce:.0f} m E): lift the limit or pick another place")
    return None


@dataclass
class TaskRecord:
    """What the executive claims about one goal task, judged from its own belief: ``status`` is
    ``pending``, ``active``, ``done``, ``failed`` or ``skipped``; ``evidence`` holds what it measured (the
    believed distance, the photos taken, the angle swept...); times are mission seconds."""

    index: int
    action: str
    target: str | None = None
    status: str = "pending"
    started_s: float | None = None
    ended_s: float | None = None
    reason: str | None = None
    evidence: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "action": self.action, "target": self.target, "status": self.status,
                "started_s": self.started_s, "ended_s": self.ended_s, "reason": self.reason,
                "evidence": dict(self.evidence)}


@dataclass
class MissionContext:
    """The executive's changing state during one mission (no ground truth in here)."""

    nav: DeadReckoning
    mapper: BeliefMapper
    current: CurrentEstimate
    log: EventLog
    goal_ne_m: FloatArray | None
    operating_depth_m: float
    speed_m_s: float
    safety: SafetyEnvelope
    aided_navigation: bool = False  # surface for GPS fixes when the estimate's bound grows (GoalPilot)
    time_s: float = 0.0
    observation: Any = None
    planning_time_s: float = 0.0
    plans: int = 0
    replans: int = 0
    task_replans: int = 0
    task: str = "start"
    planned_paths: list[FloatArray] = field(default_factory=list)
    done: bool = False
    outcome: str | None = None
    reason: str | None = None
    question: str | None = None
    tasks: list[TaskRecord] = field(default_factory=list)
    photo_requests: list[Any] = field(default_factory=list)  # core.requests.PhotoRequest, for the harness
    photos: list[str] = field(default_factory=list)  # the harness's acknowledgements: file names
    _current_here: FloatArray | None = None
    _current_at_s: float = -math.inf

    # ------------------------------------------------------------------ the goal's tasks
    def begin_task(self, index: int) -> TaskRecord | None:
        """Mark goal task ``index`` active (no-op when there is no such record)."""
        if not 0 <= index < len(self.tasks):
            return None
        rec = self.tasks[index]
        if rec.status == "pending":
            rec.status, rec.started_s = "active", self.time_s
            self.log.decision(self.time_s, "task_begin", index=index, action=rec.action, target=rec.target)
        return rec

    def end_task(self, index: int, status: str, reason: str | None = None, **evidence: Any) -> None:
        """Close goal task ``index`` with ``status`` (``done`` | ``failed`` | ``skipped``)."""
        if not 0 <= index < len(self.tasks):
            return
        rec = self.tasks[index]
        if rec.status in ("done", "failed", "skipped"):
            return
        if rec.started_s is None:
            rec.started_s = self.time_s
        rec.status, rec.ended_s, rec.reason = status, self.time_s, reason
        rec.evidence.update(evidence)
        self.log.decision(self.time_s, "task_end", index=index, action=rec.action, status=status, reason=reason,
                          evidence=rec.evidence)

    def skip_open_tasks(self, reason: str) -> None:
        """Close every task not yet ended: the active one failed, the pending ones skipped."""
        for rec in self.tasks:
            if rec.status == "active":
                self.end_task(rec.index, "failed", reason)
            elif rec.status == "pending":
                self.end_task(rec.index, "skipped", reason)

    @contextmanager
    def planning(self) -> Iterator[None]:
        """Time a planner call (perf_counter): the paper's planning-computation metric."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.planning_time_s += time.perf_counter() - t0

    def finish(self, outcome: str, reason: str | None = None, question: str | None = None) -> None:
        self.done = True
        self.outcome = outcome
        self.reason = reason
        self.question = question

    @property
    def position_ne_m(self) -> FloatArray:
        return self.nav.position_ned_m[:2].copy()

    def distance_to_go_m(self) -> float:
        if self.goal_ne_m is None:
            return math.nan
        return float(np.hypot(*(self.goal_ne_m - self.nav.position_ned_m[:2])))

    def course_rad(self) -> float:
        """Course over ground from the DVL (falls back to the compass heading when slow)."""
        v = self.nav.velocity_ne_m_s
        if float(np.hypot(v[0], v[1])) > 0.3:
            return float(math.atan2(v[1], v[0]))
        return float(self.nav.yaw_rad)

    def planning_pose(self) -> FloatArray:
        """(n, e, psi) for the motion planner: the path direction is the course over ground."""
        p = self.nav.position_ned_m
        return np.array([float(p[0]), float(p[1]), self.course_rad()])

    # ------------------------------------------------------------------ sensing helpers
    def range_hits_ne(self) -> FloatArray:
        """Horizontal range-finder hits of the latest reading (the beams the mapper uses), in the
        navigation frame (K, 2)."""
        return self.mapper.horizontal_beams(self.observation, self.nav.position_ned_m, self.nav.yaw_rad).hit_points_ne()

    def path_blocked(self, path_ne_m: FloatArray, margin_m: float) -> bool:
        """True when a cell believed occupied lies within ``margin_m`` of any point of ``path_ne_m``."""
        pts = np.atleast_2d(np.asarray(path_ne_m, dtype=float))
        if len(pts) == 0:
            return False
        g = self.mapper.grid
        res = g.spec.resolution_m
        di, dj = _disc_offsets(float(margin_m), float(res))
        cells = g.cell_of(pts)
        ii = (cells[:, :1] + di[None, :]).ravel()
        jj = (cells[:, 1:2] + dj[None, :]).ravel()
        nx, ny = g.spec.shape
        ok = (ii >= 0) & (ii < nx) & (jj >= 0) & (jj < ny)
        thr = math.log(g.model.occupied_threshold / (1.0 - g.model.occupied_threshold))
        return bool(np.any(g.log_odds_at(ii[ok], jj[ok]) > thr))

    def believed_free_m(self, heading_rad: float, max_m: float, step_m: float = 2.0) -> float:
        """How far (m, up to ``max_m``) the belief map has no occupied cell straight along ``heading_rad``
        from the vehicle."""
        g = self.mapper.grid
        d = np.arange(step_m, max(max_m, step_m) + 1e-9, step_m)
        pts = self.nav.position_ned_m[None, :2] + d[:, None] * np.array([math.cos(heading_rad), math.sin(heading_rad)])
        cells = g.cell_of(pts)
        nx, ny = g.spec.shape
        inside = (cells[:, 0] >= 0) & (cells[:, 0] < nx) & (cells[:, 1] >= 0) & (cells[:, 1] < ny)
        thr = math.log(g.model.occupied_threshold / (1.0 - g.model.occupied_threshold))
        occ = np.ones(len(d), bool)
        occ[inside] = g.log_odds_at(cells[inside, 0], cells[inside, 1]) > thr
        k = np.flatnonzero(occ)
        return float(max_m) if len(k) == 0 else float(d[k[0]] - step_m)

    def hits_near_path(self, path_ne_m: FloatArray, margin_m: float) -> int:
        """How many of the latest range-finder hits lie within ``margin_m`` of ``path_ne_m``."""
        hits = self.range_hits_ne()
        pts = np.atleast_2d(np.asarray(path_ne_m, dtype=float))
        if len(hits) == 0 or len(pts) == 0:
            return 0
        d = np.min(np.linalg.norm(hits[:, None, :] - pts[None, :, :], axis=2), axis=1)
        return int(np.sum(d < margin_m))

    def heading_for_course(self, course_rad: float, speed_m_s: float | None = None) -> float:
        """Heading (rad) that makes good ``course_rad`` over ground in the estimated current: the crab
        angle psi = chi - asin(c_perp / v) where c_perp is the current across the course and v the
        speed through water (``speed_m_s``, default the mission speed)."""
        if self.time_s - self._current_at_s >= 1.0 or self._current_here is None:
            self._current_here = self.current.velocity_ne_m_s(self.nav.position_ned_m[None, :2])[0]
            self._current_at_s = self.time_s
        c = self._current_here
        c_perp = -c[0] * math.sin(course_rad) + c[1] * math.cos(course_rad)
        v = self.speed_m_s if speed_m_s is None else speed_m_s
        ratio = max(-0.9, min(0.9, c_perp / max(v, 1e-3)))
        return float(wrap_to_pi(course_rad - math.asin(ratio)))


@functools.lru_cache(maxsize=64)
def _disc_offsets(margin_m: float, res: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell offsets (di, dj) whose centres lie within ``margin_m`` plus half a cell of a cell centre."""
    k = math.ceil(margin_m / res)
    a = np.arange(-k, k + 1)
    di, dj = np.meshgrid(a, a, indexing="ij")
    disc = (di * di + dj * dj) * res * res <= (margin_m + 0.5 * res) ** 2
    di, dj = di[disc], dj[disc]
    di.setflags(write=False)
    dj.setflags(write=False)
    return di, dj


def resample_path(path_ne_m: FloatArray, spacing_m: float) -> FloatArray:
    """Points along a polyline every ``spacing_m`` (end point included)."""
    p = np.atleast_2d(np.asarray(path_ne_m, dtype=float))
    if len(p) < 2:
        return p.copy()
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.append(np.arange(0.0, s[-1], spacing_m), s[-1])
    return np.column_stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])])


class PathTracker:
    """Track a planned path over ground with LOS guidance and current compensation.

    ``path_ne_m`` is resampled every ``spacing_m``; ``lookahead_m`` is the LOS lookahead (Fossen 2021,
    ch. 12: a lookahead of 1.5-2.5 hull... here of the order of half the turning radius, which keeps the
    arcs of the motion primitives within a couple of metres)."""

    def __init__(self, path_ne_m: FloatArray, depth_m: float, lookahead_m: float = 10.0, spacing_m: float = 4.0):
        pts = resample_path(path_ne_m, spacing_m)
        self.path_ne_m = pts
        wp = np.column_stack([pts[1:], np.full(len(pts) - 1, depth_m)]) if len(pts) > 1 else np.array(
            [[pts[0, 0], pts[0, 1], depth_m]]
        )
        self.los = LOSGuidance(wp, lookahead_m=lookahead_m, acceptance_radius_m=2.0)
        self._cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])

    @property
    def length_m(self) -> float:
        return float(self._cum[-1])

    def progress_m(self, position_ne_m: FloatArray) -> float:
        """Arc length (m) of the path point nearest ``position_ne_m``."""
        d = np.linalg.norm(self.path_ne_m - np.asarray(position_ne_m)[None, :2], axis=1)
        return float(self._cum[int(np.argmin(d))])

    def progress_near_m(self, position_ne_m: FloatArray, from_m: float, ahead_m: float) -> float:
        """Arc length (m) of the path point nearest ``position_ne_m`` among those from ``from_m`` to ``ahead_m``
        further along: progress that cannot jump to a later part of a path that passes close to itself (a
        lawnmower's bulb turns reach round to the lanes beyond)."""
        lo = int(np.searchsorted(self._cum, from_m, side="left"))
        hi = max(int(np.searchsorted(self._cum, from_m + ahead_m, side="right")), lo + 1)
        lo = min(lo, len(self._cum) - 1)
        d = np.linalg.norm(self.path_ne_m[lo:hi] - np.asarray(position_ne_m)[None, :2], axis=1)
        return float(self._cum[lo + int(np.argmin(d))])

    def remaining(self, position_ne_m: FloatArray, ahead_m: float) -> FloatArray:
        """Path points from the nearest one to ``ahead_m`` further along."""
        d = np.linalg.norm(self.path_ne_m - np.asarray(position_ne_m)[None, :2], axis=1)
        i = int(np.argmin(d))
        j = int(np.searchsorted(self._cum, self._cum[i] + ahead_m, side="right"))
        return self.path_ne_m[i : max(j, i + 1)]

    def cross_track_m(self, position_ned_m: FloatArray) -> float:
        return float(self.los.cross_track_error_m(position_ned_m))

    def update(self, ctx: MissionContext) -> tuple[float, float, bool]:
        """(heading_rad, depth_m, done): LOS course turned into a heading that crabs into the current."""
        course, depth, done = self.los.update(ctx.nav.position_ned_m)
        return ctx.heading_for_course(course), depth, done


class LocalBelief:
    """The belief map seen through a window around the vehicle (the ``ltm`` horizon's observed region).

    It has the full map's :class:`GridSpec` (so goals anywhere in the mission area are valid), but its
    clearance and cell states are computed only in a square of half-width ``half_width_m`` around
    ``centre_ne_m``; outside it every cell is *unknown* (and, counted as obstacle, has clearance 0).
    With the window wider than the horizon plus the longest primitive plus the margin, a pessimistic
    planner (unknown = obstacle) gets exactly the plans it would get on the full map, at a fraction of
    the cost of a full-map distance transform."""

    def __init__(self, grid: Any, centre_ne_m: FloatArray, half_width_m: float) -> None:
        self.grid = grid
        self.spec = grid.spec
        res = float(grid.spec.resolution_m)
        nx, ny = grid.spec.shape
        c = grid.cell_of(np.asarray(centre_ne_m, dtype=float)[None, :2])[0]
        k = math.ceil(half_width_m / res)
        self.i0, self.i1 = max(int(c[0]) - k, 0), min(int(c[0]) + k + 1, nx)
        self.j0, self.j1 = max(int(c[1]) - k, 0), min(int(c[1]) + k + 1, ny)
        m = grid.model
        lo = grid.window(self.i0, self.i1, self.j0, self.j1)
        occ_t = math.log(m.occupied_threshold / (1.0 - m.occupied_threshold))
        free_t = math.log(m.free_threshold / (1.0 - m.free_threshold))
        st = np.full(lo.shape, -1, dtype=np.int8)
        st[lo > occ_t] = 1
        st[lo < free_t] = 0
        self._win_states = st
        self._cache: dict[bool, np.ndarray] = {}

    def states(self) -> np.ndarray:
        out = np.full(self.spec.shape, -1, dtype=np.int8)
        out[self.i0 : self.i1, self.j0 : self.j1] = self._win_states
        return out

    def states_in(self, rows: slice, cols: slice) -> np.ndarray:
        """:meth:`states` of a box of cells only (unknown outside the window)."""
        nx, ny = self.spec.shape
        i0, i1, _ = rows.indices(nx)
        j0, j1, _ = cols.indices(ny)
        out = np.full((max(i1 - i0, 0), max(j1 - j0, 0)), -1, dtype=np.int8)
        a, b = max(i0, self.i0), min(i1, self.i1)
        c, d = max(j0, self.j0), min(j1, self.j1)
        if a < b and c < d:
            out[a - i0 : b - i0, c - j0 : d - j0] = self._win_states[a - self.i0 : b - self.i0, c - self.j0 : d - self.j0]
        return out

    def _window_clearance(self, unknown_is_obstacle: bool) -> np.ndarray:
        c = self._cache.get(unknown_is_obstacle)
        if c is None:
            # beyond the window every cell is unknown: an obstacle exactly when unknown is one (so is the
            # map border where the window reaches it; the full grid's clearance counts the border an
            # obstacle always, so the two differ there for an optimistic planner only)
            c = clearance_from_states(self._win_states, float(self.spec.resolution_m), unknown_is_obstacle,
                                      border_is_obstacle=unknown_is_obstacle)
            self._cache[unknown_is_obstacle] = c
        return c

    def clearance_window(self, unknown_is_obstacle: bool = True) -> tuple[np.ndarray, tuple[float, float], float]:
        """The clearance of the window alone, the (north, east) of its first cell's corner and the value
        beyond it: what a planner that stays inside the window needs, without an array of the whole
        map's shape (-inf beyond when unknown is an obstacle: no plan may leave the window; +inf else)."""
        res = float(self.spec.resolution_m)
        n0, e0 = self.spec.origin_ne_m
        outside = -math.inf if unknown_is_obstacle else math.inf
        return self._window_clearance(unknown_is_obstacle), (n0 + self.i0 * res, e0 + self.j0 * res), outside

    def clearance_m(self, unknown_is_obstacle: bool = True) -> np.ndarray:
        """The window's clearance in an array of the whole map's shape (0 beyond the window when unknown
        is an obstacle, inf else)."""
        clear = self._window_clearance(unknown_is_obstacle)
        out = np.zeros(self.spec.shape, dtype=np.float32)
        if not unknown_is_obstacle:
            out[:] = np.inf
        out[self.i0 : self.i1, self.j0 : self.j1] = clear
        return out
