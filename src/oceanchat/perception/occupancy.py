"""An occupancy map of the horizontal slice at the operating depth, built only from observations.

Each cell holds the log-odds of being occupied. Range beams update it with an inverse sensor model:
cells the beam crossed become more likely free, the cell where it stopped (if it hit something) more
likely occupied. Unknown cells (log-odds near 0) stay unknown: planners decide whether unknown is an
obstacle (the paper's pessimistic rule) or free (optimistic).

The vehicle's own position uncertainty is bounded, not ignored: a hit is spread over the cells within
``position_sigma_m`` of the measured end point, so an uncertain vehicle maps walls as thicker.

Planners ask "is this swept path clear with margin m?" through :meth:`OccupancyGrid.is_path_clear`,
a lookup into a cached Euclidean distance transform (O(points) per query). That transform is
:func:`clearance_from_states`, the one clearance computation of the project: the grid, the executive's
local window (:class:`oceanchat.executive.context.LocalBelief`) and A*'s known-obstacle lookup all call it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import DTypeLike
from scipy import ndimage

from oceanchat.core.errors import ConfigError, check_range
from oceanchat.core.frames import FloatArray


class CellState(IntEnum):
    UNKNOWN = -1
    FREE = 0
    OCCUPIED = 1


@dataclass(frozen=True)
class GridSpec:
    """Cell (i, j) covers north in [n0 + i·res, n0 + (i+1)·res) and east in [e0 + j·res, e0 + (j+1)·res)."""

    origin_ne_m: tuple[float, float]
    resolution_m: float
    shape: tuple[int, int]

    def __post_init__(self) -> None:
        check_range("grid.resolution_m", self.resolution_m, 0.05, 100.0, "m")
        if len(self.shape) != 2 or min(self.shape) < 1:
            raise ConfigError("grid.shape", f"must be two positive integers, got {self.shape}")
        if self.shape[0] * self.shape[1] > 50_000_000:
            raise ConfigError(
                "grid.shape", f"{self.shape} has too many cells (max 5e7); use a coarser resolution"
            )

    @staticmethod
    def covering(n_min: float, n_max: float, e_min: float, e_max: float, resolution_m: float) -> GridSpec:
        nx = int(np.ceil((n_max - n_min) / resolution_m))
        ny = int(np.ceil((e_max - e_min) / resolution_m))
        return GridSpec((float(n_min), float(e_min)), float(resolution_m), (max(nx, 1), max(ny, 1)))

    @property
    def extent_ne_m(self) -> tuple[float, float, float, float]:
        n0, e0 = self.origin_ne_m
        return (n0, n0 + self.shape[0] * self.resolution_m, e0, e0 + self.shape[1] * self.resolution_m)


@dataclass(frozen=True)
class InverseSensorModel:
    """Log-odds increments of one beam; clamped so that the map can change its mind."""

    log_odds_free: float = -0.4
    log_odds_occupied: float = 0.85
    clamp: float = 4.0
    occupied_threshold: float = 0.65  # probability above which a cell counts as occupied
    free_threshold: float = 0.35  # probability below which a cell counts as free


def clearance_from_states(
    states: np.ndarray,
    resolution_m: float,
    unknown_is_obstacle: bool = True,
    *,
    border_is_obstacle: bool | tuple[bool, bool, bool, bool] = True,
    dtype: DTypeLike = np.float32,
) -> np.ndarray:
    """Distance (m) from each cell centre of ``states`` (an array of :class:`CellState` values) to the
    edge of the nearest obstacle cell: occupied cells, and unknown ones when ``unknown_is_obstacle``.

    The Euclidean distance transform gives the distance between cell centres; half a cell is taken
    off (the distance to the obstacle cell's edge, never below 0) and obstacle cells get 0.
    ``border_is_obstacle`` says what lies just beyond the array: True an obstacle (a map border),
    False free water; a tuple gives it per side (north-min row, north-max row, east-min column,
    east-max column), for a window cut out of a larger map that reaches the map border on some
    sides only. The result has ``dtype`` (float32 for the grids' caches; the distances are computed
    in float64 and rounded once)."""
    st = np.asarray(states)
    occ = CellState.OCCUPIED.value
    obst = (st == occ) | (st == CellState.UNKNOWN.value) if unknown_is_obstacle else st == occ
    sides = (border_is_obstacle,) * 4 if isinstance(border_is_obstacle, bool) else tuple(border_is_obstacle)
    if len(sides) != 4:
        raise ConfigError("border_is_obstacle", f"must be a bool or four bools, got {border_is_obstacle!r}")
    free = np.pad(~obst, 1, constant_values=True)
    if sides[0]:
        free[0, :] = False
    if sides[1]:
        free[-1, :] = False
    if sides[2]:
        free[:, 0] = False
    if sides[3]:
        free[:, -1] = False
    dist = ndimage.distance_transform_edt(free)[1:-1, 1:-1]
    clear = np.maximum(dist - 0.5, 0.0) * float(resolution_m)
    clear[obst] = 0.0
    return clear.astype(dtype, copy=False)


def _logit(p: float) -> float:
    return float(np.log(p / (1.0 - p)))


class OccupancyGrid:
    """Log-odds occupancy grid (changing state; its :class:`GridSpec` is the static description)."""

    def __init__(self, spec: GridSpec, model: InverseSensorModel | None = None) -> None:
        self.spec = spec
        self.model = model or InverseSensorModel()
        self.log_odds = np.zeros(spec.shape, dtype=np.float32)
        self.version = 0
        self._clearance_cache: dict[bool, tuple[int, np.ndarray]] = {}

    # ------------------------------------------------------------ construction helpers
    @classmethod
    def from_arrays(
        cls,
        spec: GridSpec,
        occupied: np.ndarray,
        known: np.ndarray | None = None,
        model: InverseSensorModel | None = None,
    ) -> OccupancyGrid:
        """A grid with ``occupied`` cells occupied, other ``known`` cells free, the rest unknown."""
        occ = np.asarray(occupied, dtype=bool)
        kn = np.ones_like(occ) if known is None else np.asarray(known, dtype=bool)
        if occ.shape != spec.shape or kn.shape != spec.shape:
            raise ConfigError(
                "occupied", f"arrays of shape {occ.shape}/{kn.shape} do not match grid shape {spec.shape}"
            )
        g = cls(spec, model)
        c = g.model.clamp
        g.log_odds[kn] = -c
        g.log_odds[occ] = c
        g.version = 1
        return g

    def copy(self) -> OccupancyGrid:
        g = OccupancyGrid(self.spec, self.model)
        g.log_odds = self.log_odds.copy()
        g.version = self.version
        return g

    # ------------------------------------------------------------ geometry
    def cell_of(self, points_ne_m: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(np.asarray(points_ne_m, dtype=float))
        n0, e0 = self.spec.origin_ne_m
        r = self.spec.resolution_m
        return np.floor(np.column_stack([(p[:, 0] - n0) / r, (p[:, 1] - e0) / r])).astype(np.int64)

    def center_of(self, cells: np.ndarray) -> FloatArray:
        c = np.atleast_2d(np.asarray(cells, dtype=float))
        n0, e0 = self.spec.origin_ne_m
        r = self.spec.resolution_m
        return np.column_stack([n0 + (c[:, 0] + 0.5) * r, e0 + (c[:, 1] + 0.5) * r])

    def in_bounds(self, points_ne_m: np.ndarray) -> np.ndarray:
        c = self.cell_of(points_ne_m)
        nx, ny = self.spec.shape
        return (c[:, 0] >= 0) & (c[:, 0] < nx) & (c[:, 1] >= 0) & (c[:, 1] < ny)

    # ------------------------------------------------------------ reading
    def probabilities(self) -> np.ndarray:
        return 1.0 / (1.0 + np.exp(-self.log_odds.astype(np.float64)))

    def states(self) -> np.ndarray:
        return self._classify(self.log_odds)

    def states_in(self, rows: slice, cols: slice) -> np.ndarray:
        """:meth:`states` of a window of cells only (the whole grid need not be classified)."""
        return self._classify(self.log_odds[rows, cols])

    def _classify(self, log_odds: np.ndarray) -> np.ndarray:
        m = self.model
        s = np.full(log_odds.shape, CellState.UNKNOWN, dtype=np.int8)
        s[log_odds > _logit(m.occupied_threshold)] = CellState.OCCUPIED
        s[log_odds < _logit(m.free_threshold)] = CellState.FREE
        return s

    def known_fraction(self) -> float:
        return float(np.mean(self.states() != CellState.UNKNOWN))

    def obstacles(self, unknown_is_obstacle: bool) -> np.ndarray:
        s = self.states()
        return (s == CellState.OCCUPIED) | ((s == CellState.UNKNOWN) if unknown_is_obstacle else False)

    def clearance_m(self, unknown_is_obstacle: bool = True) -> np.ndarray:
        """Distance (m) from each cell centre to the nearest obstacle cell or the map border (cached)."""
        cached = self._clearance_cache.get(unknown_is_obstacle)
        if cached is not None and cached[0] == self.version:
            return cached[1]
        # the map border is an obstacle
        out = clearance_from_states(self.states(), self.spec.resolution_m, unknown_is_obstacle)
        self._clearance_cache[unknown_is_obstacle] = (self.version, out)
        return out

    def clearance_at(self, points_ne_m: np.ndarray, unknown_is_obstacle: bool = True) -> FloatArray:
        """Clearance (m) at points (nearest cell); ``-inf`` outside the map."""
        c = self.cell_of(points_ne_m)
        nx, ny = self.spec.shape
        ok = (c[:, 0] >= 0) & (c[:, 0] < nx) & (c[:, 1] >= 0) & (c[:, 1] < ny)
        out = np.full(len(c), -np.inf)
        if ok.any():
            out[ok] = self.clearance_m(unknown_is_obstacle)[c[ok, 0], c[ok, 1]]
        return out

    def is_path_clear(
        self, points_ne_m: np.ndarray, margin_m: float, unknown_is_obstacle: bool = True
    ) -> bool:
        """True when every point of the swept path is at least ``margin_m`` from any obstacle."""
        if len(np.atleast_2d(points_ne_m)) == 0:
            return True
        return bool(np.all(self.clearance_at(points_ne_m, unknown_is_obstacle) >= margin_m))

    # ------------------------------------------------------------ updating
    def update_beams(
        self,
        origins_ne_m: np.ndarray,
        directions_ne: np.ndarray,
        ranges_m: np.ndarray,
        hit: np.ndarray,
        max_range_m: float | np.ndarray,
        position_sigma_m: float = 0.0,
    ) -> int:
        """Integrate horizontal beams. ``ranges_m`` are measured ranges where ``hit``; where not, the beam
        saw free water up to ``max_range_m``. Returns the number of cells touched."""
        o = np.atleast_2d(np.asarray(origins_ne_m, dtype=float))
        d = np.atleast_2d(np.asarray(directions_ne, dtype=float))
        n = len(d)
        if n == 0:
            return 0
        o = np.broadcast_to(o, (n, 2))
        norm = np.linalg.norm(d, axis=1, keepdims=True)
        d = d / np.where(norm > 0, norm, 1.0)
        hit = np.asarray(hit, dtype=bool).reshape(n)
        r = np.where(hit, np.asarray(ranges_m, dtype=float).reshape(n), np.broadcast_to(max_range_m, (n,)))
        r = np.where(np.isfinite(r) & (r >= 0), r, 0.0)
        res = self.spec.resolution_m
        step = 0.5 * res
        # free cells: samples from the origin to just before the end point
        free_len = np.maximum(np.where(hit, r - res, r), 0.0)
        k = np.ceil(free_len / step).astype(np.int64)
        total = int(k.sum())
        touched = 0
        m = self.model
        nx, ny = self.spec.shape
        if total:
            beam = np.repeat(np.arange(n), k)
            start = np.repeat(np.cumsum(k) - k, k)
            t = (np.arange(total) - start + 0.5) * step
            t = np.minimum(t, np.repeat(free_len, k))
            pts = o[beam] + d[beam] * t[:, None]
            cells = self.cell_of(pts)
            ok = (cells[:, 0] >= 0) & (cells[:, 0] < nx) & (cells[:, 1] >= 0) & (cells[:, 1] < ny)
            # one update per (beam, cell)
            key = np.unique(np.column_stack([beam[ok], cells[ok]]), axis=0)
            flat = np.unique(key[:, 1] * ny + key[:, 2], return_counts=True)
            idx, cnt = flat
            lo = self.log_odds.reshape(-1)
            lo[idx] += m.log_odds_free * cnt
            touched += len(idx)
        if hit.any():
            ends = o[hit] + d[hit] * r[hit, None]
            touched += self._add_hits(ends, position_sigma_m)
        np.clip(self.log_odds, -m.clamp, m.clamp, out=self.log_odds)
        self.version += 1
        return touched

    def _add_hits(self, ends_ne_m: np.ndarray, sigma_m: float) -> int:
        m = self.model
        nx, ny = self.spec.shape
        res = self.spec.resolution_m
        rad = int(np.ceil(2.0 * sigma_m / res)) if sigma_m > 0 else 0
        offs = np.array([(i, j) for i in range(-rad, rad + 1) for j in range(-rad, rad + 1)], dtype=np.int64)
        if rad:
            dist2 = (offs[:, 0] ** 2 + offs[:, 1] ** 2) * res * res
            w = np.exp(-0.5 * dist2 / (sigma_m * sigma_m))
            keep = w > 0.1
            offs, w = offs[keep], w[keep] / w.max()
        else:
            w = np.ones(1)
        cells = self.cell_of(ends_ne_m)
        all_c = (cells[:, None, :] + offs[None, :, :]).reshape(-1, 2)
        all_w = np.tile(w, len(cells))
        ok = (all_c[:, 0] >= 0) & (all_c[:, 0] < nx) & (all_c[:, 1] >= 0) & (all_c[:, 1] < ny)
        flat = all_c[ok, 0] * ny + all_c[ok, 1]
        np.add.at(self.log_odds.reshape(-1), flat, (m.log_odds_occupied * all_w[ok]).astype(np.float32))
        return len(np.unique(flat))

    def update_points(
        self,
        origin_ne_m: np.ndarray,
        points_ned_m: np.ndarray,
        slice_depth_m: float,
        slice_half_thickness_m: float = 3.0,
        position_sigma_m: float = 0.0,
    ) -> int:
        """Integrate 3-D hit points (e.g. a depth image back-projected) that lie in the depth slice, as
        beams from ``origin_ne_m``."""
        p = np.atleast_2d(np.asarray(points_ned_m, dtype=float))
        sel = np.abs(p[:, 2] - slice_depth_m) <= slice_half_thickness_m
        if not sel.any():
            return 0
        v = p[sel, :2] - np.asarray(origin_ne_m, dtype=float)[None, :]
        r = np.linalg.norm(v, axis=1)
        good = r > 1e-6
        return self.update_beams(
            np.asarray(origin_ne_m, dtype=float),
            v[good],
            r[good],
            np.ones(int(good.sum()), bool),
            0.0,
            position_sigma_m,
        )
