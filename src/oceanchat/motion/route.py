"""A global route on the belief map: the shortest way through water the vehicle has already seen.

The ltm navigator plans short horizons toward a goal point. When the straight line to the goal is
walled off (the way home lies back through a canyon the vehicle has flown, not across the ridge
beside it), a short horizon that makes "best progress" toward the goal wanders along the wall. The
route gives it a better point to aim for: the shortest 8-connected path over cells *believed free*
(unknown cells and cells believed occupied are walls) that keeps ``margin_m`` of clearance,
with a soft cost for passing closer than ``prefer_m`` to a wall. A carrot on that route, a few tens
of metres ahead of the vehicle, becomes the navigator's goal.

Only the belief grid is read (the planner never sees ground truth).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numba
import numpy as np

from oceanchat.core.frames import FloatArray
from oceanchat.perception.occupancy import CellState, clearance_from_states

if TYPE_CHECKING:
    from oceanchat.perception.occupancy import OccupancyGrid

_FREE, _OCCUPIED, _UNKNOWN = CellState.FREE.value, CellState.OCCUPIED.value, CellState.UNKNOWN.value

_SQRT2 = math.sqrt(2.0)


@numba.njit(cache=True)
def _astar_cells(passable: np.ndarray, extra: np.ndarray, si: int, sj: int, gi: int, gj: int,
                 max_expansions: int) -> np.ndarray:  # pragma: no cover - compiled
    """8-connected A* over ``passable`` cells; a step costs its length (cells) x (1 + extra[cell]).
    Returns the cells of the path (k, 2), start first; empty when the goal cannot be reached."""
    nx, ny = passable.shape
    inf = np.inf
    g = np.full((nx, ny), inf)
    parent = np.full((nx, ny), -1, dtype=np.int64)
    closed = np.zeros((nx, ny), dtype=np.bool_)
    g[si, sj] = 0.0
    h0 = math.hypot(si - gi, sj - gj)
    heap = [(h0, si * ny + sj)]
    di = np.array([-1, -1, -1, 0, 0, 1, 1, 1])
    dj = np.array([-1, 0, 1, -1, 1, -1, 0, 1])
    dl = np.array([_SQRT2, 1.0, _SQRT2, 1.0, 1.0, _SQRT2, 1.0, _SQRT2])
    expansions = 0
    found = False
    while len(heap) > 0:
        _f, idx = heapq.heappop(heap)
        i, j = idx // ny, idx % ny
        if closed[i, j]:
            continue
        closed[i, j] = True
        if i == gi and j == gj:
            found = True
            break
        expansions += 1
        if expansions > max_expansions:
            break
        gij = g[i, j]
        for k in range(8):
            a, b = i + di[k], j + dj[k]
            if a < 0 or a >= nx or b < 0 or b >= ny or closed[a, b] or not passable[a, b]:
                continue
            ng = gij + dl[k] * (1.0 + extra[a, b])
            if ng < g[a, b]:
                g[a, b] = ng
                parent[a, b] = i * ny + j
                heapq.heappush(heap, (ng + math.hypot(a - gi, b - gj), a * ny + b))
    if not found:
        return np.zeros((0, 2), dtype=np.int64)
    n = 0
    idx = gi * ny + gj
    while idx >= 0:
        n += 1
        idx = parent[idx // ny, idx % ny]
    out = np.zeros((n, 2), dtype=np.int64)
    idx = gi * ny + gj
    for q in range(n - 1, -1, -1):
        out[q, 0], out[q, 1] = idx // ny, idx % ny
        idx = parent[idx // ny, idx % ny]
    return out


@dataclass(frozen=True)
class Route:
    """A route on the belief map: ``points_ne_m`` (k, 2) from the start to the goal, the distance along
    it to each point (``cumulative_m``, k; 0 first), and ``status``: ``found``, ``no_route`` (the goal
    is not reachable through believed-free water) or ``outside`` (start or goal off the map)."""

    status: str
    points_ne_m: FloatArray
    cumulative_m: FloatArray

    @staticmethod
    def along(status: str, points_ne_m: FloatArray) -> Route:
        """A route through ``points_ne_m`` (none: an empty route with this status)."""
        pts = np.asarray(points_ne_m, float).reshape(-1, 2)
        cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]) if len(pts) else np.zeros(0)
        return Route(status, pts, cum)

    @property
    def found(self) -> bool:
        return self.status == "found"

    @property
    def length_m(self) -> float:
        """Its length (m); infinite when there is no route."""
        return float(self.cumulative_m[-1]) if len(self.cumulative_m) else math.inf

    def carrot(self, position_ne_m: FloatArray, lookahead_m: float) -> FloatArray:
        """The point ``lookahead_m`` along the route past the route point nearest ``position_ne_m``
        (the goal when that lies closer)."""
        pts, cum = self.points_ne_m, self.cumulative_m
        if len(pts) == 0:
            raise ValueError("an empty route has no carrot")
        i = int(np.argmin(np.hypot(pts[:, 0] - position_ne_m[0], pts[:, 1] - position_ne_m[1])))
        k = int(np.searchsorted(cum, cum[i] + lookahead_m))
        return pts[min(k, len(pts) - 1)].copy()


def plan_route(grid: OccupancyGrid, start_ne_m: FloatArray, goal_ne_m: FloatArray, *, margin_m: float,
               prefer_m: float = 12.0, weight: float = 1.0, free_radius_m: float = 10.0,
               max_expansions: int = 3_000_000) -> Route:
    """The shortest route from ``start_ne_m`` to ``goal_ne_m`` through cells believed free with at
    least ``margin_m`` of clearance (unknown counts as a wall); cells within ``free_radius_m`` of the
    start or the goal are passable whatever their clearance (the vehicle is already there; the goal
    may lie near a wall). A cell closer than ``prefer_m`` to a wall costs ``weight`` x the missing
    fraction more per metre."""
    spec = grid.spec
    res = spec.resolution_m
    a = np.asarray(start_ne_m, float)[:2]
    b = np.asarray(goal_ne_m, float)[:2]
    cells = grid.cell_of(np.vstack([a, b]))
    nx, ny = spec.shape
    if not all(0 <= c[0] < nx and 0 <= c[1] < ny for c in cells):
        return Route.along("outside", np.zeros((0, 2)))
    states = grid.states()
    if states[cells[1, 0], cells[1, 1]] != _FREE:
        # the goal lies in water never seen (or in a wall): no route through seen water reaches it
        return Route.along("no_route", np.zeros((0, 2)))
    # search the box around the water seen (and the two ends): everything outside it is unknown, a
    # wall to the route, so the clearance computed in the box (its border a wall) is the grid's own
    seen = states != _UNKNOWN
    rows_any, cols_any = np.flatnonzero(seen.any(axis=1)), np.flatnonzero(seen.any(axis=0))
    k = math.ceil(free_radius_m / res) + 1
    r0 = max(min(int(rows_any[0]), int(cells[:, 0].min()) - k), 0)
    r1 = min(max(int(rows_any[-1]), int(cells[:, 0].max()) + k) + 1, nx)
    c0 = max(min(int(cols_any[0]), int(cells[:, 1].min()) - k), 0)
    c1 = min(max(int(cols_any[-1]), int(cells[:, 1].max()) + k) + 1, ny)
    box = states[r0:r1, c0:c1]
    # the route reads the clearance only against margin_m and prefer_m: beyond both, any value will do
    clear = clearance_from_states(box, res, unknown_is_obstacle=True, border_is_obstacle=True,
                                  cap_m=max(margin_m, prefer_m) + res)
    passable = (clear >= margin_m) & (clear > 0.0)  # an obstacle cell has clearance 0
    rows = spec.origin_ne_m[0] + (np.arange(r0, r1) + 0.5) * res
    cols = spec.origin_ne_m[1] + (np.arange(c0, c1) + 0.5) * res
    occupied = box == _OCCUPIED
    local = cells - np.array([r0, c0])
    bn, bm = box.shape
    for p, c in zip((a, b), local, strict=True):
        i0, i1 = max(c[0] - k, 0), min(c[0] + k + 1, bn)
        j0, j1 = max(c[1] - k, 0), min(c[1] + k + 1, bm)
        disc = np.hypot(rows[i0:i1, None] - p[0], cols[None, j0:j1] - p[1]) <= free_radius_m
        passable[i0:i1, j0:j1] |= disc & ~occupied[i0:i1, j0:j1]
    extra = (weight * np.clip(1.0 - clear / max(prefer_m, 1e-6), 0.0, 1.0)).astype(np.float64)
    path = _astar_cells(passable, extra, int(local[0, 0]), int(local[0, 1]), int(local[1, 0]),
                        int(local[1, 1]), int(max_expansions))
    if len(path) == 0:
        return Route.along("no_route", np.zeros((0, 2)))
    pts = grid.center_of(path + np.array([r0, c0]))
    pts[0], pts[-1] = a, b
    return Route.along("found", pts)
