"""A* over sequences of motion primitives within a planning horizon, on the vehicle's belief map.

Search space: a hybrid lattice. A node keeps its exact continuous pose (n, e, psi) (so the returned
path is exactly what the unicycle flies) and is deduplicated in the closed set by its discretised key
``(round(n / position_resolution_m), round(e / position_resolution_m), round(psi / heading_resolution_rad))``.
With a tiny ``position_resolution_m`` the search is exact over primitive sequences (what the brute-force
test checks); with the default of 1 m it is the usual hybrid-A* approximation.

Cost of a primitive (metres): its path length + ``turn_penalty_m_per_rad * |heading change|`` +
``clearance_weight * integral of max(0, clearance_preference_m - known clearance) ds`` (off by default:
a soft preference for the middle of a passage, measured to *known* obstacles only, so that a plan does
not hug a wall a current may push it onto) +
``current_weight * max(0, v * t_over_ground - length)`` where a current estimate is given: the extra
still-water distance the vehicle must fly because the current slows it down along the path (a
following current earns no credit, so the heuristics stay admissible; a primitive along which the
cross-current is at least the vehicle speed, or the ground speed drops below 5 % of v, is infeasible).
The autopilot is assumed to hold the path (crabbing into the current), so the swept path over ground is
the primitive's geometry.

Collision check: every sampled point of a primitive's swept path (at most ``sample_spacing_m`` apart)
must have clearance >= ``margin_m`` in the map's cached clearance map (nearest cell, exactly as
:meth:`OccupancyGrid.is_path_clear`); with 1 m samples the continuous path keeps at least
``margin_m - 0.5 m`` (clearance is 1-Lipschitz). ``unknown_is_obstacle=True`` is the paper's
pessimistic rule (the unobserved region is an obstacle within the horizon); ``False`` is the optimistic
free-space assumption of D* Lite.

Termination semantics (A* on the horizon-truncated problem):

* a generated node whose end point is within ``goal_tolerance_m`` of the goal is a *goal* node;
* a generated node farther than ``horizon_m`` (straight line) from the start is a *frontier* node; its
  value is g + h (the heuristic standing in for the unknown rest of the way);
* in the pessimistic mode (with ``stop_at_known_edge``), a popped node that has made progress (h at
  least ``min_progress_m`` below the start's) and from which some primitive is blocked by *unknown*
  cells only is a *known-edge* node: the plan ends where knowledge ends (the paper's "the observed
  region is only used in the current horizon"), instead of exhausting the known pocket;
* all these are terminal (never expanded). The first terminal node popped from the open list has the
  least g + h of all (consistent heuristic): the result is ``FOUND`` with ``reached_goal`` True (goal)
  or False (``terminal`` = ``"horizon"`` or ``"known_edge"``).
* if the open list empties first (the known free space ends inside the horizon: common in the
  pessimistic mode), the result is the generated node with the least g + h among those that reduce h
  by at least ``min_progress_m`` from the start: ``FOUND``, ``reached_goal`` False, ``terminal`` =
  ``"best_progress"``; if no node progresses that much: ``NO_PATH_WITHIN_HORIZON`` (empty plan).
* ``max_expansions`` / ``time_budget_s`` exhausted: ``NODE_BUDGET`` / ``TIMEOUT``, carrying the best
  progressing partial plan found so far (possibly empty) so that an executive may still use it.

Bad input: configuration errors raise (``ParameterRangeError`` for horizon <= 0, negative margin,
budgets <= 0 ...; ``ConfigError`` for an empty primitive set, an unknown heuristic, non-finite poses);
situations of the world are statuses: ``START_IN_COLLISION`` (the start is outside the map or closer
than the margin to an obstacle under the chosen unknown rule) and ``GOAL_OUTSIDE_MAP``.
:meth:`MotionPlanResult.raise_for_status` turns those into ConfigError when an error is wanted.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray
from oceanchat.motion import _astar_kernel as _kernel
from oceanchat.motion.heuristics import HEURISTICS, DijkstraHeuristic, EuclideanHeuristic, Heuristic
from oceanchat.motion.primitives import PrimitiveSet
from oceanchat.motion.unicycle import UnicycleModel
from oceanchat.perception.occupancy import clearance_from_states

TWO_PI = 2.0 * math.pi
ENGINES = ("auto", "compiled", "python")


class MotionStatus(Enum):
    FOUND = "found"
    NO_PATH_WITHIN_HORIZON = "no_path_within_horizon"
    START_IN_COLLISION = "start_in_collision"
    GOAL_OUTSIDE_MAP = "goal_outside_map"
    TIMEOUT = "timeout"
    NODE_BUDGET = "node_budget"


class BeliefMap(Protocol):
    """What the planner needs from a map (``oceanchat.perception.occupancy.OccupancyGrid`` has it)."""

    @property
    def spec(self) -> Any: ...  # origin_ne_m, resolution_m, shape

    def clearance_m(self, unknown_is_obstacle: bool = True) -> np.ndarray: ...

    def states(self) -> np.ndarray: ...


CurrentFn = Callable[[FloatArray], FloatArray]


@dataclass(frozen=True)
class AStarConfig:
    """Parameters of the A* motion planner (validated; lengths in metres, angles in radians).

    ``horizon_m``: planning horizon, straight-line distance from the start (> 0).
    ``margin_m``: required clearance of every swept-path sample (>= 0).
    ``goal_tolerance_m``: radius of the goal region (>= 0).
    ``heuristic``: ``"euclidean"`` (the paper's) or ``"dijkstra"`` (obstacle aware, admissible).
    ``unknown_is_obstacle``: True = pessimistic (paper), False = optimistic (D* Lite style).
    ``turn_penalty_m_per_rad``: extra cost per radian of heading change (>= 0).
    ``current_weight``: weight of the current's extra distance (>= 0).
    ``position_resolution_m`` / ``heading_resolution_rad``: closed-set lattice (the default 15 deg matches
    the default turn angles, so headings are exact and only positions are binned).
    ``stop_at_known_edge``: in the pessimistic mode, a node from which some primitive is blocked only by
    *unknown* cells (it is clear on the known obstacles) is terminal: the plan ends where knowledge ends.
    ``max_expansions`` / ``time_budget_s``: budgets; the planner never loops forever.
    ``min_progress_m``: least reduction of h for a dead-end fallback to count as progress.
    ``dijkstra_cell_m``: coarse cell of the Dijkstra heuristic.
    ``current_grid_m``: spacing of the lattice on which a current estimate is sampled once per plan.
    ``clearance_preference_m`` / ``clearance_weight``: a path sample whose clearance to *known* obstacles
    (unknown counted free) is below the preference
    costs ``clearance_weight * (preference - clearance)`` extra metres per metre of path (0 = off; the
    cost is non-negative, so the heuristics stay admissible).
    ``engine``: ``"compiled"`` runs the search loop in numba (``_astar_kernel``), ``"python"`` in Python
    and numpy (the reference; any :class:`Heuristic`), ``"auto"`` the compiled loop whenever the heuristic
    is a :class:`EuclideanHeuristic` or :class:`DijkstraHeuristic`. Both give the same plan; the compiled
    loop looks at the clock every 64 expansions only, so a ``TIMEOUT`` may come a few expansions late.
    """

    horizon_m: float = 80.0
    margin_m: float = 4.0
    goal_tolerance_m: float = 10.0
    heuristic: str = "euclidean"
    unknown_is_obstacle: bool = True
    turn_penalty_m_per_rad: float = 2.0
    current_weight: float = 1.0
    position_resolution_m: float = 2.0
    heading_resolution_rad: float = math.radians(15.0)
    stop_at_known_edge: bool = True
    max_expansions: int = 20_000
    time_budget_s: float = 1.0
    min_progress_m: float = 1.0
    dijkstra_cell_m: float = 8.0
    current_grid_m: float = 10.0
    clearance_preference_m: float = 0.0
    clearance_weight: float = 0.0
    engine: str = "auto"

    def __post_init__(self) -> None:
        if self.engine not in ENGINES:
            raise ConfigError("engine", f"unknown engine {self.engine!r}; known: {', '.join(ENGINES)}")
        check_range("horizon_m", self.horizon_m, 1e-6, 1e5, "m")
        check_range("margin_m", self.margin_m, 0.0, 1e3, "m")
        check_range("goal_tolerance_m", self.goal_tolerance_m, 0.0, 1e5, "m")
        if self.heuristic not in HEURISTICS:
            raise ConfigError("heuristic", f"unknown heuristic {self.heuristic!r}; known: {', '.join(HEURISTICS)}")
        check_range("turn_penalty_m_per_rad", self.turn_penalty_m_per_rad, 0.0, 1e4, "m/rad")
        check_range("current_weight", self.current_weight, 0.0, 1e4)
        check_range("position_resolution_m", self.position_resolution_m, 1e-9, 100.0, "m")
        check_range("heading_resolution_rad", self.heading_resolution_rad, 1e-9, math.pi, "rad")
        check_range("max_expansions", self.max_expansions, 1, 1e9)
        check_range("time_budget_s", self.time_budget_s, 1e-6, 3600.0, "s")
        check_range("min_progress_m", self.min_progress_m, 0.0, 1e5, "m")
        check_range("dijkstra_cell_m", self.dijkstra_cell_m, 0.05, 1000.0, "m")
        check_range("current_grid_m", self.current_grid_m, 0.1, 1e4, "m")
        check_range("clearance_preference_m", self.clearance_preference_m, 0.0, 1e3, "m")
        check_range("clearance_weight", self.clearance_weight, 0.0, 1e3)


@dataclass(frozen=True)
class MotionPlanResult:
    """Result of one plan (a value with a status).

    ``primitives``: ((name, angle_rad or distance_m), ...); ``primitive_indices``: their indices in the
    primitive set; ``poses`` (K+1, 3): (n, e, psi) at the start and after each primitive;
    ``swept_path_ne_m`` (N, 2): start point plus every sampled point (the path that was checked);
    ``cost``: path cost in metres (g of the chosen node); ``value``: g + h of the chosen node;
    ``path_length_m``; ``expansions``; ``generated``; ``time_s``: wall time of the call (heuristic
    build included), ``heuristic_time_s`` its share; ``reached_goal``; ``terminal``: ``"goal"``,
    ``"horizon"``, ``"known_edge"``, ``"best_progress"`` or ``"none"``; ``heuristic``: the name used; ``message``.
    """

    status: MotionStatus
    primitives: tuple[tuple[str, float], ...]
    primitive_indices: tuple[int, ...]
    swept_path_ne_m: FloatArray
    poses: FloatArray
    cost: float
    value: float
    path_length_m: float
    expansions: int
    generated: int
    time_s: float
    heuristic_time_s: float
    reached_goal: bool
    terminal: str
    heuristic: str
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status is MotionStatus.FOUND

    def raise_for_status(self) -> MotionPlanResult:
        """Return self when FOUND; else raise ConfigError naming the field at fault."""
        if self.ok:
            return self
        fieldname = {
            MotionStatus.START_IN_COLLISION: "start_pose",
            MotionStatus.GOAL_OUTSIDE_MAP: "goal_ne_m",
        }.get(self.status, "motion_plan")
        raise ConfigError(fieldname, f"{self.status.value}: {self.message}")

    def to_dict(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "primitives": [list(p) for p in self.primitives],
            "cost": self.cost,
            "path_length_m": self.path_length_m,
            "expansions": self.expansions,
            "time_s": self.time_s,
            "reached_goal": self.reached_goal,
            "terminal": self.terminal,
            "heuristic": self.heuristic,
            "message": self.message,
        }


class _ClearanceLookup:
    """Nearest-cell lookup in a clearance array, -inf outside (same rule as OccupancyGrid.clearance_at)."""

    def __init__(
        self,
        clearance: np.ndarray,
        origin_ne_m: tuple[float, float],
        resolution_m: float,
        outside: float = -math.inf,
    ) -> None:
        self.c = np.ascontiguousarray(clearance, dtype=np.float64)
        self.nx, self.ny = self.c.shape
        self.outside = float(outside)
        self.n0 = float(origin_ne_m[0])
        self.e0 = float(origin_ne_m[1])
        self.inv = 1.0 / float(resolution_m)
        self._padded: np.ndarray | None = None

    @property
    def padded(self) -> np.ndarray:
        """The array padded on every side with ``outside``, so that out-of-map points index the pad after
        clipping (built on first use: the compiled search tests the bounds instead)."""
        if self._padded is None:
            self._padded = np.full((self.nx + 2, self.ny + 2), self.outside)
            self._padded[1:-1, 1:-1] = self.c
        return self._padded

    def at(self, n: float, e: float) -> float:
        """The lookup at one point (no padded copy needed)."""
        i = math.floor((n - self.n0) * self.inv)
        j = math.floor((e - self.e0) * self.inv)
        if 0 <= i < self.nx and 0 <= j < self.ny:
            return float(self.c[i, j])
        return self.outside

    def __call__(self, n: FloatArray, e: FloatArray) -> FloatArray:
        i = np.floor((n - self.n0) * self.inv)
        j = np.floor((e - self.e0) * self.inv)
        np.clip(i, -1, self.nx, out=i)
        np.clip(j, -1, self.ny, out=j)
        return self.padded[i.astype(np.int64) + 1, j.astype(np.int64) + 1]


class _CurrentLattice:
    """A current estimate sampled once per plan on a square lattice around the start (nearest lookup)."""

    def __init__(self, fn: CurrentFn, centre_ne: FloatArray, half_width_m: float, spacing_m: float) -> None:
        m = max(1, math.ceil(half_width_m / spacing_m))
        ax = (np.arange(-m, m + 1)) * spacing_m
        self.n0 = float(centre_ne[0]) - m * spacing_m
        self.e0 = float(centre_ne[1]) - m * spacing_m
        self.size = 2 * m + 1
        self.inv = 1.0 / spacing_m
        nn, ee = np.meshgrid(float(centre_ne[0]) + ax, float(centre_ne[1]) + ax, indexing="ij")
        pts = np.column_stack([nn.ravel(), ee.ravel()])
        v = np.asarray(fn(pts), dtype=float)
        if v.shape != (len(pts), 2) or not np.all(np.isfinite(v)):
            raise ConfigError("current", f"the current estimate must return finite (N, 2) velocities, got {v.shape}")
        self.v = v.reshape(self.size, self.size, 2)

    def __call__(self, n: FloatArray, e: FloatArray) -> FloatArray:
        i = np.clip(np.rint((n - self.n0) * self.inv), 0, self.size - 1).astype(np.int64)
        j = np.clip(np.rint((e - self.e0) * self.inv), 0, self.size - 1).astype(np.int64)
        return self.v[i, j]


def _known_obstacle_lookup(grid: BeliefMap, centre_ne: FloatArray, half_width_m: float) -> _ClearanceLookup:
    """Clearance to *known* obstacles (unknown counted free) in a square window around ``centre_ne``
    (the map border counts as an obstacle where the window reaches it). Used only to tell whether a
    blocked primitive was blocked by unknown space, so it need not match the map's own clearance."""
    spec = grid.spec
    res = float(spec.resolution_m)
    n0, e0 = float(spec.origin_ne_m[0]), float(spec.origin_ne_m[1])
    nx, ny = int(spec.shape[0]), int(spec.shape[1])
    w = math.ceil(half_width_m / res)
    ci = math.floor((float(centre_ne[0]) - n0) / res)
    cj = math.floor((float(centre_ne[1]) - e0) / res)
    i0, i1 = max(ci - w, 0), min(ci + w + 1, nx)
    j0, j1 = max(cj - w, 0), min(cj + w + 1, ny)
    states_in = getattr(grid, "states_in", None)  # a window of the map, where it can give one
    block = states_in(slice(i0, i1), slice(j0, j1)) if callable(states_in) else np.asarray(grid.states())[i0:i1, j0:j1]
    clear = clearance_from_states(
        np.asarray(block), res, unknown_is_obstacle=False,
        border_is_obstacle=(i0 == 0, i1 == nx, j0 == 0, j1 == ny), dtype=np.float64,
    )
    return _ClearanceLookup(clear, (n0 + i0 * res, e0 + j0 * res), res, outside=np.inf)


def _as_current_fn(current: Any) -> CurrentFn | None:
    if current is None:
        return None
    if hasattr(current, "velocity_ne_m_s"):
        return current.velocity_ne_m_s
    if callable(current):
        return current
    raise ConfigError(
        "current", "must be None, a callable points (N,2) -> (N,2) m/s, or an object with velocity_ne_m_s()"
    )


@dataclass
class _HeadingCache:
    """Per-heading rotated samples (plan-local)."""

    rot_samples: FloatArray  # (S, 2) world offsets of all samples
    end_offsets: FloatArray  # (P, 2)
    end_psi: FloatArray  # (P,)
    tangents: FloatArray  # (S, 2) unit path directions at the samples


@dataclass(frozen=True)
class _SearchInput:
    """What both search loops start from (built once per plan)."""

    start: FloatArray  # (n, e, psi)
    psi0: float  # the start yaw wrapped to [-pi, pi)
    goal: FloatArray  # (n, e)
    look: _ClearanceLookup  # clearance under the configured unknown rule
    known: _ClearanceLookup | None  # clearance to known obstacles (edge test, clearance preference)
    heuristic: Heuristic
    h_start: float
    current: _CurrentLattice | None
    edge_test: bool
    deadline: float  # time.perf_counter() value
    pos_inv: float  # closed-set lattice: 1 / position resolution, 1 / heading resolution, heading bins
    head_inv: float
    n_head: int


@dataclass(frozen=True)
class _RawSearch:
    """What a search loop found: the raw status, chosen node and the node table (arrays or lists)."""

    status: MotionStatus
    chosen: int
    terminal: str
    best_fallback: int
    expansions: int
    node_n: Any
    node_e: Any
    node_psi: Any
    node_g: Any
    node_parent: Any
    node_prim: Any


_KERNEL_STATUS = {
    _kernel.STATUS_NO_PATH: MotionStatus.NO_PATH_WITHIN_HORIZON,
    _kernel.STATUS_FOUND: MotionStatus.FOUND,
    _kernel.STATUS_NODE_BUDGET: MotionStatus.NODE_BUDGET,
    _kernel.STATUS_TIMEOUT: MotionStatus.TIMEOUT,
}
_NO_ARRAY_2D = np.zeros((1, 1))
_NO_CURRENT = np.zeros((1, 1, 2))
_NO_LOOKUP = _ClearanceLookup(np.zeros((1, 1)), (0.0, 0.0), 1.0, outside=math.inf)


class AStarPlanner:
    """A* over primitive sequences (static description: model, primitive set, config).

    ``plan`` is a pure function of its arguments: same inputs, same result (up to the time budget).
    """

    def __init__(self, model: UnicycleModel, primitives: PrimitiveSet, config: AStarConfig | None = None) -> None:
        if not isinstance(primitives, PrimitiveSet):
            raise ConfigError("primitives", f"must be a PrimitiveSet, got {type(primitives).__name__}")
        if len(primitives) == 0:  # PrimitiveSet already refuses this; keep the planner honest too
            raise ConfigError("primitives", "the primitive set is empty")
        self.model = model
        self.primitives = primitives
        self.config = config or AStarConfig()
        p = primitives
        costs = np.array([q.length_m for q in p], dtype=float)
        turns = np.array([abs(q.delta_heading_rad) for q in p], dtype=float)
        self._base_cost = costs + self.config.turn_penalty_m_per_rad * turns
        self._lengths = costs
        self._sample_starts = p.sample_starts
        sb = p.stacked_samples_body
        self._sx = sb[:, 0].copy()
        self._sy = sb[:, 1].copy()
        self._sdpsi = sb[:, 2].copy()
        self._ex = np.array([q.end_body[0] for q in p])
        self._ey = np.array([q.end_body[1] for q in p])
        self._edpsi = np.array([q.end_body[2] for q in p])
        counts = np.diff(np.append(p.sample_starts, sb.shape[0]))
        self._sample_prim = np.repeat(np.arange(len(p)), counts)
        # arc-length step of every sample (for the time over ground under a current)
        ds = np.concatenate([np.full(c, q.length_m / c) for q, c in zip(p, counts, strict=True)])
        self._ds = ds

    # --------------------------------------------------------------------------------------- helpers
    def build_heuristic(self, grid: BeliefMap, goal_ne_m: ArrayLike) -> Heuristic:
        """The configured heuristic for ``goal_ne_m`` on ``grid`` (reuse it across plans on one map)."""
        cfg = self.config
        g = np.asarray(goal_ne_m, dtype=float)
        if cfg.heuristic == "euclidean":
            return EuclideanHeuristic((float(g[0]), float(g[1])), cfg.goal_tolerance_m)
        return DijkstraHeuristic.from_grid(grid, (float(g[0]), float(g[1])), cfg.goal_tolerance_m, cfg.dijkstra_cell_m)

    def _heading_cache(self, psi: float) -> _HeadingCache:
        c, s = math.cos(psi), math.sin(psi)
        rot = np.empty((self._sx.size, 2))
        rot[:, 0] = c * self._sx - s * self._sy
        rot[:, 1] = s * self._sx + c * self._sy
        ends = np.column_stack([c * self._ex - s * self._ey, s * self._ex + c * self._ey])
        end_psi = (psi + self._edpsi + math.pi) % TWO_PI - math.pi
        th = psi + self._sdpsi
        tang = np.column_stack([np.cos(th), np.sin(th)])
        return _HeadingCache(rot, ends, end_psi, tang)

    # ------------------------------------------------------------------------------------------ plan
    def plan(
        self,
        grid: BeliefMap,
        start_pose: ArrayLike,
        goal_ne_m: ArrayLike,
        current: Any = None,
        heuristic: Heuristic | None = None,
    ) -> MotionPlanResult:
        """Plan from ``start_pose`` (n, e, psi; metres, radians clockwise from north) towards the goal
        point ``goal_ne_m`` (n, e) on ``grid``. ``current``: None, a callable points (N, 2) ->
        water velocity (N, 2) m/s, or an object with ``velocity_ne_m_s(points)`` (e.g.
        ``oceanchat.perception.current.CurrentEstimate``). ``heuristic``: a prebuilt one (see
        :meth:`build_heuristic`), else built here (its time is counted in ``time_s``)."""
        t0 = time.perf_counter()
        cfg = self.config
        start = np.asarray(start_pose, dtype=float)
        if start.shape != (3,) or not np.all(np.isfinite(start)):
            raise ConfigError("start_pose", f"must be three finite numbers (north_m, east_m, yaw_rad); got {start_pose!r}")
        goal = np.asarray(goal_ne_m, dtype=float)
        if goal.shape != (2,) or not np.all(np.isfinite(goal)):
            raise ConfigError("goal_ne_m", f"must be two finite numbers (north_m, east_m); got {goal_ne_m!r}")
        current_fn = _as_current_fn(current)
        spec = grid.spec
        origin = (float(spec.origin_ne_m[0]), float(spec.origin_ne_m[1]))
        res = float(spec.resolution_m)
        nx, ny = int(spec.shape[0]), int(spec.shape[1])
        hname = cfg.heuristic

        def early(status: MotionStatus, message: str) -> MotionPlanResult:
            return MotionPlanResult(
                status, (), (), start[None, :2].copy(), start[None, :].copy(), 0.0, math.inf, 0.0, 0, 0,
                time.perf_counter() - t0, 0.0, False, "none", hname, message,
            )

        gi = math.floor((goal[0] - origin[0]) / res)
        gj = math.floor((goal[1] - origin[1]) / res)
        if not (0 <= gi < nx and 0 <= gj < ny):
            n0, n1, e0, e1 = origin[0], origin[0] + nx * res, origin[1], origin[1] + ny * res
            return early(
                MotionStatus.GOAL_OUTSIDE_MAP,
                f"goal ({goal[0]:.1f}, {goal[1]:.1f}) m is outside the map "
                f"(north [{n0:g}, {n1:g}) m, east [{e0:g}, {e1:g}) m)",
            )
        window = getattr(grid, "clearance_window", None)  # a map seen through a window says so
        if callable(window):
            w_clear, w_origin, w_outside = window(cfg.unknown_is_obstacle)
            look = _ClearanceLookup(w_clear, w_origin, res, outside=w_outside)
        else:
            look = _ClearanceLookup(grid.clearance_m(unknown_is_obstacle=cfg.unknown_is_obstacle), origin, res)
        edge_test = cfg.unknown_is_obstacle and cfg.stop_at_known_edge
        c_start = look.at(float(start[0]), float(start[1]))
        if c_start < cfg.margin_m:
            where = "outside the map" if c_start == -math.inf else f"only {c_start:.2f} m from an obstacle"
            rule = "unknown counted as obstacle" if cfg.unknown_is_obstacle else "unknown counted as free"
            return early(
                MotionStatus.START_IN_COLLISION,
                f"start ({start[0]:.1f}, {start[1]:.1f}) m is {where}; margin_m is {cfg.margin_m:g} m ({rule})",
            )

        th0 = time.perf_counter()
        h_fn = heuristic if heuristic is not None else self.build_heuristic(grid, goal)
        h_time = time.perf_counter() - th0 if heuristic is None else 0.0
        hname = getattr(h_fn, "name", hname)
        message = ""
        h_start = float(h_fn(start[None, :2])[0])
        if not math.isfinite(h_start):
            h_fn = EuclideanHeuristic((float(goal[0]), float(goal[1])), cfg.goal_tolerance_m)
            h_start = float(h_fn(start[None, :2])[0])
            message = "the goal is unreachable on the known map from the start; fell back to the euclidean heuristic"
            hname = "euclidean(fallback)"

        cur: _CurrentLattice | None = None
        if current_fn is not None and cfg.current_weight > 0.0:
            # every sample the search looks at lies within horizon + one primitive of the start (nodes
            # beyond the horizon are terminal, never expanded)
            half = cfg.horizon_m + self.primitives.max_length_m
            # no farther than the map reaches from the start (a long horizon must not sample an
            # enormous lattice of current estimates outside the map)
            corners = np.array([[origin[0], origin[1]], [origin[0] + nx * res, origin[1] + ny * res]])
            reach_map = float(np.max(np.abs(corners - start[None, :2]))) + self.primitives.max_length_m
            cur = _CurrentLattice(current_fn, start[:2], min(half, reach_map), cfg.current_grid_m)

        reach = self.primitives.max_length_m + cfg.margin_m + 2.0 * res
        look_known: _ClearanceLookup | None = None  # clearance to known obstacles, where something uses it
        if edge_test or cfg.clearance_weight > 0.0:
            look_known = _known_obstacle_lookup(grid, start[:2], cfg.horizon_m + reach)
        head_inv = 1.0 / cfg.heading_resolution_rad
        search = _SearchInput(
            start, float((start[2] + math.pi) % TWO_PI - math.pi), goal, look, look_known, h_fn, h_start, cur,
            edge_test, t0 + cfg.time_budget_s, 1.0 / cfg.position_resolution_m, head_inv,
            max(1, round(TWO_PI * head_inv)),
        )
        compiled = cfg.engine != "python" and isinstance(h_fn, EuclideanHeuristic | DijkstraHeuristic)
        if cfg.engine == "compiled" and not compiled:
            raise ConfigError(
                "engine",
                f"the compiled engine knows the euclidean and dijkstra heuristics, not {type(h_fn).__name__}; "
                "use engine='python' (or 'auto') for a heuristic of your own",
            )
        raw = self._search_compiled(search) if compiled else self._search_python(search)
        status, chosen, terminal, expansions = raw.status, raw.chosen, raw.terminal, raw.expansions
        best_fallback = raw.best_fallback

        if status is MotionStatus.NO_PATH_WITHIN_HORIZON and best_fallback >= 0:
            status, chosen, terminal = MotionStatus.FOUND, best_fallback, "best_progress"
            message = message or "the search space inside the horizon was exhausted; best progressing node returned"
        elif status in (MotionStatus.NODE_BUDGET, MotionStatus.TIMEOUT):
            chosen = best_fallback
            terminal = "best_progress" if chosen >= 0 else "none"
            message = (
                f"{'max_expansions' if status is MotionStatus.NODE_BUDGET else 'time_budget_s'} exhausted after "
                f"{expansions} expansions; carrying the best partial plan ({'none' if chosen < 0 else 'progressing'})"
            )
        elif status is MotionStatus.NO_PATH_WITHIN_HORIZON:
            message = f"no primitive sequence inside the horizon reduces the heuristic by {cfg.min_progress_m:g} m"

        return self._result(
            status, chosen, terminal, hname, message, h_fn, raw, t0, h_time,
        )

    def _search_compiled(self, s: _SearchInput) -> _RawSearch:
        """The search loop in numba (``_astar_kernel.search``): the same search as :meth:`_search_python`."""
        cfg = self.config
        h = s.heuristic
        assert isinstance(h, EuclideanHeuristic | DijkstraHeuristic)
        if isinstance(h, DijkstraHeuristic):
            h_kind, h_dist = _kernel.HEURISTIC_DIJKSTRA, np.ascontiguousarray(h.distance_m, dtype=float)
            h_n0, h_e0, h_cell = float(h.origin_ne_m[0]), float(h.origin_ne_m[1]), float(h.cell_m)
        else:
            h_kind, h_dist, h_n0, h_e0, h_cell = _kernel.HEURISTIC_EUCLIDEAN, _NO_ARRAY_2D, 0.0, 0.0, 1.0
        k = s.known if s.known is not None else _NO_LOOKUP
        if s.current is not None:
            cur_v, cur_n0, cur_e0, cur_inv = s.current.v, s.current.n0, s.current.e0, s.current.inv
        else:
            cur_v, cur_n0, cur_e0, cur_inv = _NO_CURRENT, 0.0, 0.0, 1.0
        out = _kernel.search(
            float(s.start[0]), float(s.start[1]), s.psi0, s.h_start,
            float(s.goal[0]), float(s.goal[1]),
            self._sx, self._sy, self._sdpsi, self._sample_starts, self._ex, self._ey, self._edpsi,
            self._base_cost, self._ds, self._lengths,
            s.look.c, s.look.outside, s.look.n0, s.look.e0, s.look.inv,
            k.c, k.outside, k.n0, k.e0, k.inv,
            h_kind, float(h.goal_ne_m[0]), float(h.goal_ne_m[1]), float(h.goal_tolerance_m), h_dist, h_n0, h_e0,
            h_cell,
            cur_v, cur_n0, cur_e0, cur_inv, s.current is not None, float(cfg.current_weight), self.model.speed_m_s,
            s.pos_inv, s.head_inv, s.n_head, cfg.goal_tolerance_m**2, cfg.horizon_m**2,
            cfg.margin_m, cfg.clearance_preference_m, cfg.clearance_weight if s.known is not None else 0.0,
            s.edge_test, s.h_start - cfg.min_progress_m, int(cfg.max_expansions), s.deadline,
        )
        code, chosen, term, best_fallback, expansions, _count, nn, ne, npsi, ng, npar, nprim = out
        return _RawSearch(
            _KERNEL_STATUS[code], int(chosen), _kernel.TERMINAL_NAMES[term], int(best_fallback), int(expansions),
            nn, ne, npsi, ng, npar, nprim,
        )

    def _search_python(self, s: _SearchInput) -> _RawSearch:
        """The search loop in Python and numpy (the reference the compiled loop is checked against)."""
        cfg = self.config
        look, look_known, h_fn, cur, edge_test = s.look, s.known, s.heuristic, s.current, s.edge_test
        start, goal, h_start, deadline = s.start, s.goal, s.h_start, s.deadline
        v = self.model.speed_m_s
        pos_inv, head_inv, n_head = s.pos_inv, s.head_inv, s.n_head
        tol2 = cfg.goal_tolerance_m**2
        hor2 = cfg.horizon_m**2
        margin = cfg.margin_m
        pref_m, pref_w = cfg.clearance_preference_m, cfg.clearance_weight
        starts = self._sample_starts
        base_cost = self._base_cost
        n_prim = len(base_cost)
        sx0, sy0 = float(start[0]), float(start[1])
        gx, gy = float(goal[0]), float(goal[1])

        # node storage (parallel lists)
        node_n: list[float] = [sx0]
        node_e: list[float] = [sy0]
        node_psi: list[float] = [s.psi0]
        node_g: list[float] = [0.0]
        node_h: list[float] = [h_start]
        node_parent: list[int] = [-1]
        node_prim: list[int] = [-1]

        def key_of(n: float, e: float, psi: float) -> tuple[int, int, int]:
            return (round(n * pos_inv), round(e * pos_inv), round(psi * head_inv) % n_head)

        best_g: dict[tuple[int, int, int], float] = {key_of(sx0, sy0, node_psi[0]): 0.0}
        closed: set[tuple[int, int, int]] = set()
        heap: list[tuple[float, float, int, int]] = [(h_start, 0.0, 0, 0)]  # (f, g, tie, node); terminal flag in set
        terminal_kind: dict[int, str] = {}
        heading_caches: dict[int, _HeadingCache] = {}
        best_fallback = -1
        best_fallback_f = math.inf
        progress_h = h_start - cfg.min_progress_m
        expansions = 0
        tie = 0
        status = MotionStatus.NO_PATH_WITHIN_HORIZON
        chosen = -1
        terminal = "none"

        while heap:
            _f, g, _, idx = heapq.heappop(heap)
            kind = terminal_kind.get(idx)
            if kind is not None:
                chosen, terminal, status = idx, kind, MotionStatus.FOUND
                break
            n, e, psi = node_n[idx], node_e[idx], node_psi[idx]
            k = key_of(n, e, psi)
            if k in closed:
                continue
            closed.add(k)
            if expansions >= cfg.max_expansions:
                status = MotionStatus.NODE_BUDGET
                break
            if time.perf_counter() > deadline:
                status = MotionStatus.TIMEOUT
                break
            expansions += 1
            hk = round(psi * 1e9)
            hc = heading_caches.get(hk)
            if hc is None:
                hc = self._heading_cache(psi)
                heading_caches[hk] = hc
            pn = hc.rot_samples[:, 0] + n
            pe = hc.rot_samples[:, 1] + e
            clear = look(pn, pe)
            ok = np.minimum.reduceat(clear, starts) >= margin
            if edge_test and idx > 0 and not ok.all() and node_h[idx] <= progress_h:
                # blocked only by unknown space: this node is at the edge of what is known
                assert look_known is not None
                ok_known = np.minimum.reduceat(look_known(pn, pe), starts) >= margin
                if (ok_known & ~ok).any():
                    chosen, terminal, status = idx, "known_edge", MotionStatus.FOUND
                    break
            if not ok.any():
                continue
            step_cost = base_cost
            if pref_w > 0.0:
                assert look_known is not None
                ck = look_known(pn, pe)
                short = np.maximum(pref_m - np.minimum(ck, pref_m), 0.0) * self._ds
                step_cost = step_cost + pref_w * np.add.reduceat(short, starts)
            if cur is not None:
                step_cost = step_cost + cfg.current_weight * self._current_extra(cur, pn, pe, hc.tangents, v)
            end_n = hc.end_offsets[:, 0] + n
            end_e = hc.end_offsets[:, 1] + e
            ends = np.column_stack([end_n, end_e])
            h_end = h_fn(ends)
            for p in range(n_prim):
                if not ok[p]:
                    continue
                sc = float(step_cost[p])
                if not math.isfinite(sc):
                    continue
                hp = float(h_end[p])
                if not math.isfinite(hp):
                    continue
                en, ee, ep = float(end_n[p]), float(end_e[p]), float(hc.end_psi[p])
                gn = g + sc
                kk = key_of(en, ee, ep)
                if kk in closed:
                    continue
                old = best_g.get(kk)
                if old is not None and old <= gn:
                    continue
                best_g[kk] = gn
                j = len(node_n)
                node_n.append(en)
                node_e.append(ee)
                node_psi.append(ep)
                node_g.append(gn)
                node_h.append(hp)
                node_parent.append(idx)
                node_prim.append(p)
                fn = gn + hp
                if (en - gx) ** 2 + (ee - gy) ** 2 <= tol2:
                    terminal_kind[j] = "goal"
                elif (en - sx0) ** 2 + (ee - sy0) ** 2 > hor2:
                    terminal_kind[j] = "horizon"
                if hp <= progress_h and fn < best_fallback_f:
                    best_fallback, best_fallback_f = j, fn
                tie += 1
                heapq.heappush(heap, (fn, gn, tie, j))

        return _RawSearch(
            status, chosen, terminal, best_fallback, expansions, node_n, node_e, node_psi, node_g, node_parent,
            node_prim,
        )

    def _current_extra(
        self, cur: _CurrentLattice, pn: FloatArray, pe: FloatArray, tangents: FloatArray, v: float
    ) -> FloatArray:
        """Extra still-water distance (m) per primitive caused by the current (inf when infeasible)."""
        w = cur(pn, pe)
        along = w[:, 0] * tangents[:, 0] + w[:, 1] * tangents[:, 1]
        cross2 = (w[:, 0] ** 2 + w[:, 1] ** 2) - along**2
        rad = v * v - cross2
        ground = along + np.sqrt(np.maximum(rad, 0.0))
        bad = (rad <= 0.0) | (ground < 0.05 * v)
        dt = self._ds / np.where(bad, 1.0, ground)
        t = np.add.reduceat(dt, self._sample_starts)
        extra = np.maximum(v * t - self._lengths, 0.0)
        infeasible = np.add.reduceat(bad.astype(np.int64), self._sample_starts) > 0
        return np.where(infeasible, np.inf, extra)

    def _result(
        self,
        status: MotionStatus,
        chosen: int,
        terminal: str,
        hname: str,
        message: str,
        h_fn: Heuristic,
        raw: _RawSearch,
        t0: float,
        h_time: float,
    ) -> MotionPlanResult:
        node_n, node_e, node_psi, node_g = raw.node_n, raw.node_e, raw.node_psi, raw.node_g
        node_parent, node_prim = raw.node_parent, raw.node_prim
        expansions, generated = raw.expansions, len(node_n) - 1
        chain: list[int] = []
        j = chosen
        while j > 0:
            chain.append(j)
            j = int(node_parent[j])
        chain.reverse()
        poses = np.empty((len(chain) + 1, 3))
        poses[0] = (node_n[0], node_e[0], node_psi[0])
        pieces = [poses[:1, :2].copy()]
        prims: list[tuple[str, float]] = []
        indices: list[int] = []
        for k, j in enumerate(chain):
            poses[k + 1] = (node_n[j], node_e[j], node_psi[j])
            prim = self.primitives[int(node_prim[j])]
            pieces.append(prim.swept_path_ne(poses[k]))
            prims.append(prim.as_tuple())
            indices.append(int(node_prim[j]))
        cost = float(node_g[chosen]) if chosen >= 0 else 0.0
        value = cost + float(h_fn(poses[-1:, :2])[0]) if chosen >= 0 else math.inf
        length = float(sum(self.primitives[i].length_m for i in indices))
        return MotionPlanResult(
            status=status,
            primitives=tuple(prims),
            primitive_indices=tuple(indices),
            swept_path_ne_m=np.concatenate(pieces, axis=0),
            poses=poses,
            cost=float(cost),
            value=float(value),
            path_length_m=length,
            expansions=expansions,
            generated=generated,
            time_s=time.perf_counter() - t0,
            heuristic_time_s=h_time,
            reached_goal=terminal == "goal",
            terminal=terminal,
            heuristic=hname,
            message=message,
        )


_WARM = False


def warm_up() -> None:
    """Compile (or load from numba's disk cache) the compiled search for both heuristics, and the
    current estimate's kernel regression it samples, on a tiny open map, once per process. A mission
    calls this before its clock for planning starts, so that compiling (seconds, on the first run of a
    fresh checkout) is never counted as planning time."""
    global _WARM
    if _WARM:
        return
    from oceanchat.perception.current import CurrentEstimate
    from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

    spec = GridSpec((0.0, 0.0), 1.0, (40, 40))
    grid = OccupancyGrid.from_arrays(spec, np.zeros(spec.shape, bool), np.ones(spec.shape, bool))
    current = CurrentEstimate()
    current.add(np.array([5.0, 5.0]), np.array([0.1, 0.0]))
    model = UnicycleModel(1.0, 5.0)
    prims = PrimitiveSet.from_model(model, [math.radians(30.0)], [5.0])
    for heuristic in HEURISTICS:
        cfg = AStarConfig(horizon_m=20.0, margin_m=1.0, heuristic=heuristic, engine="compiled",
                          clearance_preference_m=2.0, clearance_weight=0.5, max_expansions=50)
        AStarPlanner(model, prims, cfg).plan(grid, (5.0, 5.0, 0.0), (35.0, 35.0), current=current)
    _WARM = True


def plan_motion(
    grid: BeliefMap,
    start_pose: ArrayLike,
    goal_ne_m: ArrayLike,
    model: UnicycleModel,
    primitives: PrimitiveSet | None = None,
    config: AStarConfig | None = None,
    current: Any = None,
) -> MotionPlanResult:
    """One-call convenience: A* with ``primitives`` (default: :meth:`PrimitiveSet.from_model`)."""
    prims = primitives if primitives is not None else PrimitiveSet.from_model(model)
    return AStarPlanner(model, prims, config).plan(grid, start_pose, goal_ne_m, current=current)
