"""Seabed heightfields on a regular north/east grid (ground truth; only ``world`` and ``sim`` read it).

Frame: NED. ``north_m`` and ``east_m`` are the grid axes in metres; ``seabed_depth_m[i, j]`` is the
depth of the seabed (positive down) at ``(north_m[i], east_m[j])``; a negative depth is land above
sea level. Between grid nodes the seabed is the bilinear interpolant of the four surrounding nodes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike

from oceanchat.core.errors import DEMError, OutOfMapError
from oceanchat.core.frames import FloatArray

if TYPE_CHECKING:
    import trimesh  # imported where a mesh is built: trimesh and its scipy take a second to import

_SPACING_RTOL = 1e-6


def _check_axis(name: str, axis: FloatArray) -> float:
    if axis.ndim != 1 or axis.size < 2:
        raise DEMError(f"{name}: must be a 1-D axis with at least 2 values (got shape {axis.shape})")
    if not np.all(np.isfinite(axis)):
        raise DEMError(f"{name}: contains nan or inf")
    step = np.diff(axis)
    if np.any(step <= 0.0):
        raise DEMError(f"{name}: must be strictly increasing (first bad index {int(np.argmax(step <= 0))})")
    spacing = float(axis[-1] - axis[0]) / (axis.size - 1)
    if np.max(np.abs(step - spacing)) > _SPACING_RTOL * max(spacing, 1.0) * 10:
        raise DEMError(f"{name}: must be regularly spaced (steps range {step.min():g}..{step.max():g} m)")
    return spacing


class Bathymetry:
    """A seabed heightfield on a regular grid (static description; immutable).

    Parameters
    ----------
    north_m: (nx,) strictly increasing, regularly spaced north coordinates of the grid rows [m].
    east_m: (ny,) strictly increasing, regularly spaced east coordinates of the grid columns [m].
    seabed_depth_m: (nx, ny) seabed depth, positive down [m]; negative is land above sea level.

    Raises :class:`~oceanchat.core.errors.DEMError` on shape mismatch, non-monotonic or irregular
    axes, or non-finite depths.
    """

    def __init__(self, north_m: ArrayLike, east_m: ArrayLike, seabed_depth_m: ArrayLike) -> None:
        n = np.array(north_m, dtype=float)
        e = np.array(east_m, dtype=float)
        d = np.array(seabed_depth_m, dtype=float)
        self._dn = _check_axis("north_m", n)
        self._de = _check_axis("east_m", e)
        if d.shape != (n.size, e.size):
            raise DEMError(
                f"seabed_depth_m: shape {d.shape} does not match (len(north_m), len(east_m)) = "
                f"({n.size}, {e.size})"
            )
        bad = ~np.isfinite(d)
        if bad.any():
            i, j = np.argwhere(bad)[0]
            raise DEMError(f"seabed_depth_m: {int(bad.sum())} non-finite values (first at index [{i}, {j}])")
        for a in (n, e, d):
            a.setflags(write=False)
        self._north = n
        self._east = e
        self._depth = d

    # ----------------------------------------------------------------------------------- geometry
    @property
    def north_m(self) -> FloatArray:
        return self._north

    @property
    def east_m(self) -> FloatArray:
        return self._east

    @property
    def seabed_depth_m(self) -> FloatArray:
        return self._depth

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self._north.size), int(self._east.size))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(n_min, n_max, e_min, e_max) in metres."""
        return (float(self._north[0]), float(self._north[-1]), float(self._east[0]), float(self._east[-1]))

    @property
    def spacing_m(self) -> tuple[float, float]:
        """Grid spacing (north, east) in metres."""
        return (self._dn, self._de)

    @property
    def resolution_m(self) -> float:
        """The coarser of the two grid spacings, in metres."""
        return max(self._dn, self._de)

    def contains(self, north_m: ArrayLike, east_m: ArrayLike) -> np.ndarray:
        """Boolean mask (same shape as the broadcast inputs): inside the grid, edges included."""
        if type(north_m) is float and type(east_m) is float:  # one point (the simulator's every step)
            b0, b1, c0, c1 = self.bounds
            return np.asarray(b0 <= north_m <= b1 and c0 <= east_m <= c1)
        n = np.asarray(north_m, dtype=float)
        e = np.asarray(east_m, dtype=float)
        n0, n1, e0, e1 = self.bounds
        return np.asarray((n >= n0) & (n <= n1) & (e >= e0) & (e <= e1))

    # ------------------------------------------------------------------------------------ queries
    def _cell(
        self, north_m: ArrayLike, east_m: ArrayLike, outside: str
    ) -> tuple[np.ndarray, np.ndarray, FloatArray, FloatArray, np.ndarray, tuple[int, ...]]:
        n, e = np.broadcast_arrays(np.asarray(north_m, dtype=float), np.asarray(east_m, dtype=float))
        shape = n.shape
        n = n.ravel()
        e = e.ravel()
        inside = self.contains(n, e)
        if outside not in ("raise", "nan"):
            raise ValueError(f"outside: must be 'raise' or 'nan' (got {outside!r})")
        if outside == "raise" and not inside.all():
            k = int(np.argmin(inside))
            n0, n1, e0, e1 = self.bounds
            raise OutOfMapError(
                f"point (north {n[k]:.2f} m, east {e[k]:.2f} m) is outside the bathymetry "
                f"(north {n0:g}..{n1:g} m, east {e0:g}..{e1:g} m)"
            )
        fi = np.where(inside, (n - self._north[0]) / self._dn, 0.0)
        fj = np.where(inside, (e - self._east[0]) / self._de, 0.0)
        i = np.clip(np.floor(fi).astype(np.int64), 0, self._north.size - 2)
        j = np.clip(np.floor(fj).astype(np.int64), 0, self._east.size - 2)
        return i, j, fi - i, fj - j, inside, shape

    def seabed_depth_at(
        self, north_m: ArrayLike, east_m: ArrayLike, outside: Literal["raise", "nan"] = "raise"
    ) -> FloatArray:
        """Bilinear seabed depth [m, positive down] at NED horizontal positions (vectorised).

        Outside the grid: raise :class:`~oceanchat.core.errors.OutOfMapError` (``outside="raise"``)
        or return ``nan`` there (``outside="nan"``). Returns an array of the broadcast input shape
        (a 0-d array for scalar input).
        """
        i, j, ti, tj, inside, shape = self._cell(north_m, east_m, outside)
        d = self._depth
        z = (
            d[i, j] * (1 - ti) * (1 - tj)
            + d[i + 1, j] * ti * (1 - tj)
            + d[i, j + 1] * (1 - ti) * tj
            + d[i + 1, j + 1] * ti * tj
        )
        z = np.where(inside, z, np.nan)
        return z.reshape(shape)

    def gradient_at(
        self, north_m: ArrayLike, east_m: ArrayLike, outside: Literal["raise", "nan"] = "raise"
    ) -> tuple[FloatArray, FloatArray]:
        """Gradient (d depth / d north, d depth / d east) of the bilinear surface [m/m]."""
        i, j, ti, tj, inside, shape = self._cell(north_m, east_m, outside)
        d = self._depth
        dz_dn = ((d[i + 1, j] - d[i, j]) * (1 - tj) + (d[i + 1, j + 1] - d[i, j + 1]) * tj) / self._dn
        dz_de = ((d[i, j + 1] - d[i, j]) * (1 - ti) + (d[i + 1, j + 1] - d[i + 1, j]) * ti) / self._de
        return (
            np.where(inside, dz_dn, np.nan).reshape(shape),
            np.where(inside, dz_de, np.nan).reshape(shape),
        )

    # --------------------------------------------------------------------------------------- mesh
    def to_mesh(self) -> trimesh.Trimesh:
        """Triangle mesh of the heightfield: vertices at (north, east, depth), two triangles per cell,
        wound so that every face normal points up, towards the water (negative NED z)."""
        import trimesh

        nx, ny = self.shape
        nn, ee = np.meshgrid(self._north, self._east, indexing="ij")
        vertices = np.column_stack([nn.ravel(), ee.ravel(), self._depth.ravel()])
        idx = np.arange(nx * ny, dtype=np.int64).reshape(nx, ny)
        v00 = idx[:-1, :-1].ravel()
        v10 = idx[1:, :-1].ravel()
        v01 = idx[:-1, 1:].ravel()
        v11 = idx[1:, 1:].ravel()
        # (v00, v01, v10): (e-step) x (n-step) has a negative z component -> normal points up.
        faces = np.concatenate([np.column_stack([v00, v01, v10]), np.column_stack([v10, v01, v11])])
        return trimesh.Trimesh(vertices=vertices, faces=faces, process=False)

    def __repr__(self) -> str:
        n0, n1, e0, e1 = self.bounds
        return (
            f"Bathymetry(shape={self.shape}, north {n0:g}..{n1:g} m, east {e0:g}..{e1:g} m, "
            f"depth {self._depth.min():.1f}..{self._depth.max():.1f} m)"
        )
