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

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import numba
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
    cap_m: float | None = None,
) -> np.ndarray:
    """Distance (m) from each cell centre of ``states`` (an array of :class:`CellState` values) to the
    edge of the nearest obstacle cell: occupied cells, and unknown ones when ``unknown_is_obstacle``.

    The Euclidean distance transform gives the distance between cell centres; half a cell is taken
    off (the distance to the obstacle cell's edge, never below 0) and obstacle cells get 0.
    ``border_is_obstacle`` says what lies just beyond the array: True an obstacle (a map border),
    False free water; a tuple gives it per side (north-min row, north-max row, east-min column,
    east-max column), for a window cut out of a larger map that reaches the map border on some
    sides only. The result has ``dtype`` (float32 for the grids' caches; the distances are computed
    in float64 and rounded once).

    ``cap_m``: only clearances below it are needed (a route that cares about walls nearer than
    ``prefer_m``); they come out the same, every larger one comes out as ``cap_m``. The transform then
    runs tile by tile on the cells within reach of free water, skipping the solid ones."""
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
    if cap_m is None:
        dist = ndimage.distance_transform_edt(free)[1:-1, 1:-1]
    else:
        dist = _capped_edt(free, float(cap_m) / float(resolution_m) + 0.5)[1:-1, 1:-1]
    clear = np.maximum(dist - 0.5, 0.0) * float(resolution_m)
    clear[obst] = 0.0
    return clear.astype(dtype, copy=False)


_EDT_TILE = 64


def _capped_edt(free: np.ndarray, cap_cells: float) -> FloatArray:
    """``ndimage.distance_transform_edt(free)`` where it is below ``cap_cells`` (the same floats), and
    ``cap_cells`` elsewhere. A tile's distances below the cap have their nearest obstacle within the
    cap, so the transform of the tile and a margin of the cap around it finds the same one."""
    pad = math.ceil(cap_cells) + 1
    out = np.zeros(free.shape)
    nr, nc = free.shape
    t = _EDT_TILE
    for r0 in range(0, nr, t):
        r1 = min(r0 + t, nr)
        for c0 in range(0, nc, t):
            c1 = min(c0 + t, nc)
            if not free[r0:r1, c0:c1].any():
                continue  # all obstacle: 0
            a0, a1, b0, b1 = max(r0 - pad, 0), min(r1 + pad, nr), max(c0 - pad, 0), min(c1 + pad, nc)
            sub = free[a0:a1, b0:b1]
            if sub.all():
                out[r0:r1, c0:c1] = cap_cells
                continue
            d = ndimage.distance_transform_edt(sub)
            out[r0:r1, c0:c1] = np.minimum(d[r0 - a0:r1 - a0, c0 - b0:c1 - b0], cap_cells)
    return out


def _logit(p: float) -> float:
    return float(np.log(p / (1.0 - p)))


def hit_kernel(sigma_m: float, res: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell offsets (K, 2) and weights (K,) over which one hit is spread for a position uncertainty of
    ``sigma_m`` on cells of ``res`` m: the cells within 2 sigma whose Gaussian weight exceeds 0.1 of the
    centre's (the centre cell alone, weight 1, without uncertainty)."""
    rad = int(np.ceil(2.0 * sigma_m / res)) if sigma_m > 0 else 0
    offs = np.array([(i, j) for i in range(-rad, rad + 1) for j in range(-rad, rad + 1)], dtype=np.int64)
    if rad == 0:
        return offs.reshape(-1, 2), np.ones(1)
    d2 = (offs[:, 0] ** 2 + offs[:, 1] ** 2) * res * res
    w = np.exp(-0.5 * d2 / (sigma_m * sigma_m))
    keep = w > 0.1
    return offs[keep], w[keep] / w[keep].max()


TILE_CELLS = 64
"""Side of one stored tile of the belief grid, in cells (128 m at the missions' 2 m cells)."""


@numba.njit(cache=True)
def _tiles_copy(pool: np.ndarray, index: np.ndarray, t: int, i0: int, j0: int, block: np.ndarray,
                to_tiles: bool) -> None:  # pragma: no cover - compiled
    """Copy between ``block`` (the box of cells from row ``i0``, column ``j0``) and the tiles: into the
    allocated tiles when ``to_tiles``, else out of them (0 where a tile is not allocated)."""
    i1, j1 = i0 + block.shape[0], j0 + block.shape[1]
    for ti in range(i0 // t, (i1 - 1) // t + 1):
        r0, r1 = max(i0, ti * t), min(i1, (ti + 1) * t)
        for tj in range(j0 // t, (j1 - 1) // t + 1):
            c0, c1 = max(j0, tj * t), min(j1, (tj + 1) * t)
            k = index[ti, tj]
            box = block[r0 - i0 : r1 - i0, c0 - j0 : c1 - j0]
            if k < 0:
                if not to_tiles:
                    box[:, :] = 0.0
            elif to_tiles:
                pool[k, r0 - ti * t : r1 - ti * t, c0 - tj * t : c1 - tj * t] = box
            else:
                box[:, :] = pool[k, r0 - ti * t : r1 - ti * t, c0 - tj * t : c1 - tj * t]


@numba.njit(cache=True)
def _tiles_missing(index: np.ndarray, t: int, i0: int, j0: int, block: np.ndarray) -> np.ndarray:  # pragma: no cover
    """The tiles (rows of tile row, tile column) a write of ``block`` at (i0, j0) would put something
    other than 0 in and that are not allocated yet."""
    i1, j1 = i0 + block.shape[0], j0 + block.shape[1]
    out = np.empty((((i1 - 1) // t - i0 // t + 1) * ((j1 - 1) // t - j0 // t + 1), 2), dtype=np.int64)
    n = 0
    for ti in range(i0 // t, (i1 - 1) // t + 1):
        r0, r1 = max(i0, ti * t), min(i1, (ti + 1) * t)
        for tj in range(j0 // t, (j1 - 1) // t + 1):
            if index[ti, tj] >= 0:
                continue
            c0, c1 = max(j0, tj * t), min(j1, (tj + 1) * t)
            if np.any(block[r0 - i0 : r1 - i0, c0 - j0 : c1 - j0] != 0.0):
                out[n, 0] = ti
                out[n, 1] = tj
                n += 1
    return out[:n]


@numba.njit(cache=True)
def _tiles_gather(pool: np.ndarray, index: np.ndarray, t: int, ii: np.ndarray, jj: np.ndarray,
                  out: np.ndarray) -> None:  # pragma: no cover - compiled
    for q in range(ii.shape[0]):
        k = index[ii[q] // t, jj[q] // t]
        out[q] = pool[k, ii[q] % t, jj[q] % t] if k >= 0 else 0.0


class _TileStore:
    """A 2-D float32 array of a fixed shape kept as square tiles, each allocated when something other
    than 0 is first written to it; cells of a tile never written read 0. Memory grows with the area
    observed, not with the area the grid spans (a 10 km operating area costs nothing until the vehicle
    sees it). The tiles sit in one pool (tiles x T x T) found through a small index of tile rows and
    columns, so that boxes are read and written by compiled loops."""

    def __init__(self, shape: tuple[int, int], tile: int = TILE_CELLS) -> None:
        self.shape = (int(shape[0]), int(shape[1]))
        self.tile = t = int(tile)
        self.index = np.full((-(-self.shape[0] // t), -(-self.shape[1] // t)), -1, dtype=np.int64)
        self.pool = np.zeros((4, t, t), dtype=np.float32)
        self.count = 0

    def __len__(self) -> int:
        return self.count

    def keys(self) -> list[tuple[int, int]]:
        """The (tile row, tile column) of every allocated tile."""
        ti, tj = np.nonzero(self.index >= 0)
        return list(zip(ti.tolist(), tj.tolist(), strict=True))

    def tile_at(self, ti: int, tj: int) -> np.ndarray | None:
        k = int(self.index[ti, tj])
        return None if k < 0 else self.pool[k]

    def _allocate(self, ti: int, tj: int) -> None:
        if self.count == len(self.pool):
            grown = np.zeros((2 * len(self.pool), self.tile, self.tile), dtype=np.float32)
            grown[: self.count] = self.pool[: self.count]
            self.pool = grown
        self.index[ti, tj] = self.count
        self.count += 1

    def read(self, i0: int, i1: int, j0: int, j1: int) -> np.ndarray:
        """A copy of the box [i0, i1) x [j0, j1) (inside the shape)."""
        out = np.empty((max(i1 - i0, 0), max(j1 - j0, 0)), dtype=np.float32)
        if out.size:
            _tiles_copy(self.pool, self.index, self.tile, i0, j0, out, False)
        return out

    def write(self, i0: int, j0: int, block: np.ndarray) -> None:
        """Store ``block`` at rows from ``i0`` and columns from ``j0``; an all-zero part of a tile never
        allocated stays unallocated."""
        i1, j1 = i0 + block.shape[0], j0 + block.shape[1]
        if i1 <= i0 or j1 <= j0:
            return
        t = self.tile
        block = np.ascontiguousarray(block, dtype=np.float32)
        for ti, tj in _tiles_missing(self.index, t, i0, j0, block).tolist():
            self._allocate(ti, tj)
        _tiles_copy(self.pool, self.index, t, i0, j0, block, True)

    def gather(self, ii: np.ndarray, jj: np.ndarray) -> np.ndarray:
        """The values at cells (ii, jj) (inside the shape)."""
        out = np.empty(len(ii), dtype=np.float32)
        if len(ii):
            _tiles_gather(self.pool, self.index, self.tile, np.ascontiguousarray(ii, dtype=np.int64),
                          np.ascontiguousarray(jj, dtype=np.int64), out)
        return out

    def copy(self) -> _TileStore:
        c = _TileStore(self.shape, self.tile)
        c.index = self.index.copy()
        c.pool = self.pool[: max(self.count, 1)].copy()
        c.count = self.count
        return c

    @property
    def nbytes(self) -> int:
        """Memory held: the allocated tiles and the index."""
        return self.count * self.tile * self.tile * 4 + self.index.nbytes


class OccupancyGrid:
    """Log-odds occupancy grid (changing state; its :class:`GridSpec` is the static description).

    The log-odds live in tiles of :data:`TILE_CELLS` cells allocated as beams first reach them, so the
    grid may span a whole operating area at little cost. Read and write it through boxes of cells
    (:meth:`window`, :meth:`write_window`) or cell lists (:meth:`log_odds_at`); :attr:`log_odds` is the
    whole grid as one dense read-only array, for small grids and tests only. A fence (:meth:`set_fence`)
    makes every cell outside a box of cells read as occupied for good, without storing them."""

    def __init__(self, spec: GridSpec, model: InverseSensorModel | None = None) -> None:
        self.spec = spec
        self.model = model or InverseSensorModel()
        self._store = _TileStore(spec.shape)
        self._fence: tuple[int, int, int, int] | None = None  # the inside: rows [i0, i1), columns [j0, j1)
        self._keep_out: tuple[tuple[float, float, float], ...] = ()  # discs (row, column, radius), in cells
        self.version = 0
        self._clearance_cache: dict[bool, tuple[int, np.ndarray]] = {}

    # ------------------------------------------------------------ storage
    @property
    def log_odds(self) -> np.ndarray:
        """The whole grid's log-odds as a dense read-only array (O(cells): small grids and tests)."""
        a = self.window(0, self.spec.shape[0], 0, self.spec.shape[1])
        a.setflags(write=False)
        return a

    @property
    def allocated_bytes(self) -> int:
        """Memory held by the stored tiles and their index (bytes)."""
        return self._store.nbytes

    @property
    def allocated_tiles(self) -> int:
        return len(self._store)

    def clip_box(self, i0: int, i1: int, j0: int, j1: int) -> tuple[int, int, int, int]:
        """A box of cells cut to the grid."""
        nx, ny = self.spec.shape
        return max(int(i0), 0), min(int(i1), nx), max(int(j0), 0), min(int(j1), ny)

    def window(self, i0: int, i1: int, j0: int, j1: int) -> np.ndarray:
        """A float32 copy of the log-odds in rows [i0, i1) and columns [j0, j1) (cut to the grid), the
        fence applied."""
        i0, i1, j0, j1 = self.clip_box(i0, i1, j0, j1)
        block = self._store.read(i0, i1, j0, j1)
        self._apply_fence(block, i0, j0)
        self._apply_keep_out(block, i0, j0)
        return block

    def write_window(self, i0: int, j0: int, block: np.ndarray) -> None:
        """Store ``block`` (log-odds) at rows from ``i0`` and columns from ``j0`` (inside the grid); the
        caller bumps :attr:`version` once it has finished an update."""
        nx, ny = self.spec.shape
        if i0 < 0 or j0 < 0 or i0 + block.shape[0] > nx or j0 + block.shape[1] > ny:
            raise ConfigError("window", f"box at ({i0}, {j0}) of shape {block.shape} leaves the grid {self.spec.shape}")
        self._store.write(int(i0), int(j0), np.asarray(block, dtype=np.float32))

    def log_odds_at(self, ii: np.ndarray, jj: np.ndarray) -> np.ndarray:
        """Log-odds at cells (ii, jj), which must lie inside the grid; the fence applied."""
        ii = np.asarray(ii, dtype=np.int64).reshape(-1)
        jj = np.asarray(jj, dtype=np.int64).reshape(-1)
        out = self._store.gather(ii, jj)
        if self._fence is not None:
            f0, f1, g0, g1 = self._fence
            out[(ii < f0) | (ii >= f1) | (jj < g0) | (jj >= g1)] = self.model.clamp
        for ci, cj, r in self._keep_out:
            out[(ii + 0.5 - ci) ** 2 + (jj + 0.5 - cj) ** 2 <= r * r] = self.model.clamp
        return out

    def set_keep_out(self, discs_cells: Sequence[tuple[float, float, float]]) -> int:
        """Believe every cell whose centre lies inside one of the discs (row, column, radius, in cells; the
        operator's no-go zones) occupied, for good, as the fence is: the lasers seeing water there change
        nothing. Replaces the discs set before; returns the number of cells covered (overlaps counted
        twice)."""
        self._keep_out = tuple((float(i), float(j), float(r)) for i, j, r in discs_cells if r > 0.0)
        self.version += 1
        return int(sum(math.pi * r * r for _, _, r in self._keep_out))

    def _apply_keep_out(self, block: np.ndarray, i0: int, j0: int) -> None:
        """Set the cells of ``block`` (the box from row ``i0``, column ``j0``) inside a keep-out disc to the
        clamp (occupied)."""
        h, w = block.shape
        for ci, cj, r in self._keep_out:
            a, b = max(int(ci - r) - i0, 0), min(int(ci + r) + 2 - i0, h)
            c, d = max(int(cj - r) - j0, 0), min(int(cj + r) + 2 - j0, w)
            if a >= b or c >= d:
                continue
            rr = (np.arange(a, b) + i0 + 0.5 - ci)[:, None] ** 2 + (np.arange(c, d) + j0 + 0.5 - cj)[None, :] ** 2
            block[a:b, c:d][rr <= r * r] = np.float32(self.model.clamp)

    def set_fence(self, inside: tuple[int, int, int, int] | None) -> int:
        """Believe every cell outside rows [i0, i1) x columns [j0, j1) occupied, for good (None: no
        fence). Returns the number of fenced cells."""
        nx, ny = self.spec.shape
        if inside is None:
            self._fence = None
            return 0
        i0, i1, j0, j1 = self.clip_box(*inside)
        i1, j1 = max(i1, i0), max(j1, j0)
        self._fence = (i0, i1, j0, j1)
        self.version += 1
        count = nx * ny - (i1 - i0) * (j1 - j0)
        if count == 0:
            self._fence = None
        return count

    def _apply_fence(self, block: np.ndarray, i0: int, j0: int, value: float | None = None) -> None:
        """Set the cells of ``block`` (the box from row ``i0``, column ``j0``) outside the fence to
        ``value`` (default: the clamp, occupied)."""
        if self._fence is None or block.size == 0:
            return
        f0, f1, g0, g1 = self._fence
        h, w = block.shape
        a, b = min(max(f0 - i0, 0), h), min(max(f1 - i0, 0), h)
        c, d = min(max(g0 - j0, 0), w), min(max(g1 - j0, 0), w)
        if a == 0 and b == h and c == 0 and d == w:
            return  # the box lies inside the fence
        v = np.float32(self.model.clamp if value is None else value)
        block[:a, :] = v
        block[b:, :] = v
        block[a:b, :c] = v
        block[a:b, d:] = v

    def shift_cells(self, di: int, dj: int) -> None:
        """Move every stored belief by ``di`` rows and ``dj`` columns (what leaves the grid is lost, the
        cells uncovered become unknown); the fence stays where it is and does not move with them."""
        if di == 0 and dj == 0:
            return
        old = self._store
        new = _TileStore(self.spec.shape, old.tile)
        nx, ny = self.spec.shape
        t = old.tile
        for ti, tj in old.keys():
            tile = old.tile_at(ti, tj)
            assert tile is not None
            i0, j0 = ti * t, tj * t
            block = tile[: min(t, nx - i0), : min(t, ny - j0)].copy()
            self._apply_fence(block, i0, j0, 0.0)  # the fence is not moved
            a0, b0 = i0 + di, j0 + dj
            ra, rb = max(a0, 0), min(a0 + block.shape[0], nx)
            ca, cb = max(b0, 0), min(b0 + block.shape[1], ny)
            if ra < rb and ca < cb:
                new.write(ra, ca, block[ra - a0 : rb - a0, ca - b0 : cb - b0])
        self._store = new
        self.version += 1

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
        lo = np.zeros(spec.shape, dtype=np.float32)
        lo[kn] = -c
        lo[occ] = c
        g.write_window(0, 0, lo)
        g.version = 1
        return g

    def copy(self) -> OccupancyGrid:
        g = OccupancyGrid(self.spec, self.model)
        g._store = self._store.copy()
        g._fence = self._fence
        g._keep_out = self._keep_out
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
        """Every cell's :class:`CellState` (a dense int8 array of the grid's shape: O(cells))."""
        return self._classify(self.window(0, self.spec.shape[0], 0, self.spec.shape[1]))

    def states_in(self, rows: slice, cols: slice) -> np.ndarray:
        """:meth:`states` of a window of cells only (the whole grid need not be classified)."""
        nx, ny = self.spec.shape
        i0, i1, _ = rows.indices(nx)
        j0, j1, _ = cols.indices(ny)
        return self._classify(self.window(i0, max(i1, i0), j0, max(j1, j0)))

    def _classify(self, log_odds: np.ndarray) -> np.ndarray:
        m = self.model
        s = np.full(log_odds.shape, CellState.UNKNOWN, dtype=np.int8)
        s[log_odds > _logit(m.occupied_threshold)] = CellState.OCCUPIED
        s[log_odds < _logit(m.free_threshold)] = CellState.FREE
        return s

    def known_fraction(self) -> float:
        """The fraction of the grid's cells known (free or occupied; fenced cells are known occupied),
        counted tile by tile."""
        nx, ny = self.spec.shape
        known = 0
        fenced_stored = 0
        t = self._store.tile
        for ti, tj in self._store.keys():
            i0, i1, j0, j1 = self.clip_box(ti * t, (ti + 1) * t, tj * t, (tj + 1) * t)
            known += int(np.count_nonzero(self._classify(self.window(i0, i1, j0, j1)) != CellState.UNKNOWN))
            fenced_stored += self._fenced_in(i0, i1, j0, j1)
        known += self._fenced_in(0, nx, 0, ny) - fenced_stored
        return known / float(nx * ny)

    def _fenced_in(self, i0: int, i1: int, j0: int, j1: int) -> int:
        """How many cells of the box lie outside the fence."""
        if self._fence is None:
            return 0
        f0, f1, g0, g1 = self._fence
        inside = max(min(i1, f1) - max(i0, f0), 0) * max(min(j1, g1) - max(j0, g0), 0)
        return (i1 - i0) * (j1 - j0) - inside

    def obstacles(self, unknown_is_obstacle: bool) -> np.ndarray:
        s = self.states()
        return (s == CellState.OCCUPIED) | ((s == CellState.UNKNOWN) if unknown_is_obstacle else False)

    def clearance_m(self, unknown_is_obstacle: bool = True) -> np.ndarray:
        """Distance (m) from each cell centre to the nearest obstacle cell or the map border (cached; a
        dense array of the grid's shape: the executive's ``LocalBelief.clearance_window`` is the bounded
        form a short-horizon planner uses)."""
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
        m = self.model
        nx, ny = self.spec.shape
        free_i = free_j = np.zeros(0, dtype=np.int64)
        free_cnt = np.zeros(0, dtype=np.int64)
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
            idx, free_cnt = np.unique(key[:, 1] * ny + key[:, 2], return_counts=True)
            free_i, free_j = idx // ny, idx % ny
        hit_i = hit_j = np.zeros(0, dtype=np.int64)
        hit_w = np.zeros(0, dtype=np.float32)
        if hit.any():
            ends = o[hit] + d[hit] * r[hit, None]
            hit_i, hit_j, hit_w = self._hit_cells(ends, position_sigma_m)
        touched = len(free_i) + len(np.unique(hit_i * ny + hit_j))
        rows, cols = np.concatenate([free_i, hit_i]), np.concatenate([free_j, hit_j])
        if len(rows):
            # the box of cells touched, read once, updated, written back
            i0, i1, j0, j1 = int(rows.min()), int(rows.max()) + 1, int(cols.min()), int(cols.max()) + 1
            block = self._store.read(i0, i1, j0, j1)
            w = j1 - j0
            flat = block.reshape(-1)
            flat[(free_i - i0) * w + (free_j - j0)] += m.log_odds_free * free_cnt
            np.add.at(flat, (hit_i - i0) * w + (hit_j - j0), (m.log_odds_occupied * hit_w).astype(np.float32))
            np.clip(block, -m.clamp, m.clamp, out=block)
            self._store.write(i0, j0, block)
        self.version += 1
        return touched

    def _hit_cells(self, ends_ne_m: np.ndarray, sigma_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The cells (rows, columns, inside the grid) over which hits at ``ends_ne_m`` are spread, and
        each one's weight."""
        nx, ny = self.spec.shape
        offs, w = hit_kernel(sigma_m, self.spec.resolution_m)
        cells = self.cell_of(ends_ne_m)
        all_c = (cells[:, None, :] + offs[None, :, :]).reshape(-1, 2)
        all_w = np.tile(w, len(cells))
        ok = (all_c[:, 0] >= 0) & (all_c[:, 0] < nx) & (all_c[:, 1] >= 0) & (all_c[:, 1] < ny)
        return all_c[ok, 0], all_c[ok, 1], all_w[ok]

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
