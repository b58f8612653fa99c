"""Heuristics for the A* motion planner: cost-to-go estimates (metres of path) to a goal region.

* :class:`EuclideanHeuristic` — the paper's: the straight-line distance from the rollout position to the
  goal (the canyon's end), minus the goal tolerance. With f = g + h this is the paper's "combination of
  the moved distance and the distance to the canyon's ending position" (Yang et al., OceanChat, §IV).
  It is consistent for path-length costs (triangle inequality), so A* with it is optimal.
* :class:`DijkstraHeuristic` — obstacle aware: an 8-connected Dijkstra from the goal region over a
  coarse copy of the map in which a coarse cell is blocked only when *every* fine cell in it is a
  known obstacle (unknown cells are passable: an optimistic, hence admissible, estimate of the way
  round the walls; it stays admissible on later maps that only add obstacles, so it may be reused). The grid distance is turned into a lower bound of
  the continuous path length by subtracting a slack of two coarse cells (the offsets of the query point
  and of the goal from their cell centres) and dividing by the worst-case ratio of 8-connected to
  Euclidean length, (1 + (sqrt(2) - 1) tan(pi/8)) / sec(pi/8) ~ 1.0824. The result is
  ``max(euclidean, dijkstra bound)``, so it is never weaker than the paper's. Admissibility is checked
  empirically in ``tests/motion`` against optimal paths on random maps.

Both heuristics take points (N, 2) in (north, east) metres and return (N,) metres; outside the map the
Dijkstra bound falls back to the Euclidean one.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numba
import numpy as np

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray

OCTILE_OVER_EUCLID_MAX = math.sqrt(4.0 - 2.0 * math.sqrt(2.0))  # = 1.0824, worst case at 22.5 deg
HEURISTICS = ("euclidean", "dijkstra")


class Heuristic(Protocol):
    """Cost-to-go in metres at points (N, 2) (north, east); (N,) out."""

    @property
    def name(self) -> str: ...

    def __call__(self, points_ne_m: FloatArray) -> FloatArray: ...


@dataclass(frozen=True)
class EuclideanHeuristic:
    """max(0, |p - goal| - goal_tolerance_m): the paper's distance-to-the-end heuristic (metres)."""

    goal_ne_m: tuple[float, float]
    goal_tolerance_m: float = 0.0
    name: str = "euclidean"

    def __call__(self, points_ne_m: FloatArray) -> FloatArray:
        p = np.atleast_2d(points_ne_m)
        d = np.hypot(p[:, 0] - self.goal_ne_m[0], p[:, 1] - self.goal_ne_m[1])
        return np.maximum(d - self.goal_tolerance_m, 0.0)

    def scalar(self, north_m: float, east_m: float) -> float:
        return max(math.hypot(north_m - self.goal_ne_m[0], east_m - self.goal_ne_m[1]) - self.goal_tolerance_m, 0.0)


@numba.njit(cache=True)
def _dijkstra8(blocked: np.ndarray, seed_dist: np.ndarray, cell_m: float) -> np.ndarray:  # pragma: no cover
    """Multi-source 8-connected Dijkstra on a grid; ``seed_dist`` is inf except at sources. Returns
    distances in metres (inf where unreachable). Diagonal moves may cut corners (a lower bound)."""
    nx, ny = blocked.shape
    dist = seed_dist.copy()
    heap = [(0.0, 0)]
    heap.pop()
    for i in range(nx):
        for j in range(ny):
            if dist[i, j] < np.inf and not blocked[i, j]:
                heap.append((dist[i, j], i * ny + j))
    heapq.heapify(heap)
    diag = cell_m * math.sqrt(2.0)
    di = (-1, -1, -1, 0, 0, 1, 1, 1)
    dj = (-1, 0, 1, -1, 1, -1, 0, 1)
    while len(heap) > 0:
        d, k = heapq.heappop(heap)
        i = k // ny
        j = k - i * ny
        if d > dist[i, j]:
            continue
        for m in range(8):
            a = i + di[m]
            b = j + dj[m]
            if a < 0 or a >= nx or b < 0 or b >= ny or blocked[a, b]:
                continue
            nd = d + (diag if di[m] != 0 and dj[m] != 0 else cell_m)
            if nd < dist[a, b]:
                dist[a, b] = nd
                heapq.heappush(heap, (nd, a * ny + b))
    return dist


@dataclass(frozen=True)
class DijkstraHeuristic:
    """Obstacle-aware admissible heuristic (metres); build with :meth:`build`.

    ``distance_m`` (cx, cy) holds the coarse Dijkstra distances to the goal region; ``cell_m`` the coarse
    cell size; ``origin_ne_m`` the map origin. ``build_time_s`` is what building it cost.
    """

    goal_ne_m: tuple[float, float]
    goal_tolerance_m: float
    origin_ne_m: tuple[float, float]
    cell_m: float
    distance_m: FloatArray = field(repr=False)
    build_time_s: float = 0.0
    name: str = "dijkstra"

    @classmethod
    def build(
        cls,
        blocked: np.ndarray,
        origin_ne_m: tuple[float, float] | Sequence[float],
        resolution_m: float,
        goal_ne_m: tuple[float, float] | FloatArray,
        goal_tolerance_m: float,
        coarse_cell_m: float = 8.0,
    ) -> DijkstraHeuristic:
        """From a fine mask ``blocked`` (nx, ny) of cells the vehicle may not enter (e.g. known
        obstacles, or ``clearance < margin``), cells of ``resolution_m`` from ``origin_ne_m``. The
        Dijkstra runs on coarse cells of about ``coarse_cell_m`` (a whole number of fine cells), a coarse
        cell being blocked only when all its fine cells are."""
        t0 = time.perf_counter()
        check_range("coarse_cell_m", coarse_cell_m, 0.05, 1000.0, "m")
        check_range("goal_tolerance_m", goal_tolerance_m, 0.0, None, "m")
        fb = np.asarray(blocked, dtype=bool)
        if fb.ndim != 2:
            raise ConfigError("blocked", f"must be a 2-D array, got shape {fb.shape}")
        k = max(1, round(coarse_cell_m / resolution_m))
        nx, ny = fb.shape
        cx, cy = -(-nx // k), -(-ny // k)
        if k == 1:
            coarse = np.ascontiguousarray(fb)
        else:
            fine_blocked = np.ones((cx * k, cy * k), dtype=bool)
            fine_blocked[:nx, :ny] = fb
            coarse = np.asarray(fine_blocked.reshape(cx, k, cy, k).all(axis=(1, 3)), dtype=np.bool_)
        cell = k * resolution_m
        n0, e0 = float(origin_ne_m[0]), float(origin_ne_m[1])
        gn, ge = float(goal_ne_m[0]), float(goal_ne_m[1])
        cn = n0 + (np.arange(cx) + 0.5) * cell
        ce = e0 + (np.arange(cy) + 0.5) * cell
        d_goal = np.hypot(cn[:, None] - gn, ce[None, :] - ge) - goal_tolerance_m
        seeds = np.full((cx, cy), np.inf)
        sel = d_goal <= cell  # cells whose centre is within one coarse cell of the goal region
        seeds[sel] = np.maximum(d_goal[sel], 0.0)
        dist = _dijkstra8(coarse, seeds, cell)
        dist.setflags(write=False)
        return cls((gn, ge), float(goal_tolerance_m), (n0, e0), float(cell), dist, time.perf_counter() - t0)

    @classmethod
    def from_grid(
        cls, grid: Any, goal_ne_m: tuple[float, float] | FloatArray, goal_tolerance_m: float, coarse_cell_m: float = 8.0
    ) -> DijkstraHeuristic:
        """On a belief map (``states()`` and ``spec`` as ``OccupancyGrid``): known OCCUPIED cells block,
        unknown and free cells are passable; the safety margin is not added (weaker, still admissible,
        and no distance transform needed)."""
        t0 = time.perf_counter()
        occupied = np.asarray(grid.states()) == 1  # CellState.OCCUPIED
        spec = grid.spec
        h = cls.build(occupied, spec.origin_ne_m, float(spec.resolution_m), goal_ne_m, goal_tolerance_m, coarse_cell_m)
        return replace(h, build_time_s=time.perf_counter() - t0)

    def bound_m(self, points_ne_m: FloatArray) -> FloatArray:
        """The Dijkstra lower bound alone (inf where the goal is unreachable; 0 outside the map)."""
        p = np.atleast_2d(points_ne_m)
        i = np.floor((p[:, 0] - self.origin_ne_m[0]) / self.cell_m).astype(np.int64)
        j = np.floor((p[:, 1] - self.origin_ne_m[1]) / self.cell_m).astype(np.int64)
        cx, cy = self.distance_m.shape
        ok = (i >= 0) & (i < cx) & (j >= 0) & (j < cy)
        out = np.zeros(len(p))
        d = self.distance_m[np.where(ok, i, 0), np.where(ok, j, 0)]
        out[ok] = np.maximum(d[ok] - 2.0 * self.cell_m, 0.0) / OCTILE_OVER_EUCLID_MAX
        return out

    def __call__(self, points_ne_m: FloatArray) -> FloatArray:
        p = np.atleast_2d(points_ne_m)
        eu = np.maximum(
            np.hypot(p[:, 0] - self.goal_ne_m[0], p[:, 1] - self.goal_ne_m[1]) - self.goal_tolerance_m, 0.0
        )
        return np.maximum(eu, self.bound_m(p))
