"""Numba kernel of :meth:`oceanchat.world.world.World.terrain_clearance_m` (see there for the method)."""

from __future__ import annotations

import math

import numba
import numpy as np

from oceanchat.core.frames import FloatArray


@numba.njit(cache=True)
def _bilinear(depth: FloatArray, n0: float, e0: float, dn: float, de: float, n: float, e: float) -> float:
    nx, ny = depth.shape
    fi = (n - n0) / dn
    fj = (e - e0) / de
    if fi < 0.0 or fj < 0.0 or fi > nx - 1 or fj > ny - 1:
        return math.nan
    i = min(math.floor(fi), nx - 2)
    j = min(math.floor(fj), ny - 2)
    ti = fi - i
    tj = fj - j
    return (
        depth[i, j] * (1 - ti) * (1 - tj)
        + depth[i + 1, j] * ti * (1 - tj)
        + depth[i, j + 1] * (1 - ti) * tj
        + depth[i + 1, j + 1] * ti * tj
    )


@numba.njit(cache=True)
def terrain_clearance(
    depth: FloatArray,
    n0: float,
    e0: float,
    dn: float,
    de: float,
    points: FloatArray,
    radii: FloatArray,
    n_directions: int,
) -> FloatArray:
    """Clearance (N,) of points (N,3) above a bilinear heightfield; +inf outside it."""
    out = np.empty(points.shape[0])
    cos_a = np.cos(2.0 * math.pi * np.arange(n_directions) / n_directions)
    sin_a = np.sin(2.0 * math.pi * np.arange(n_directions) / n_directions)
    for k in range(points.shape[0]):
        n = points[k, 0]
        e = points[k, 1]
        z = points[k, 2]
        d0 = _bilinear(depth, n0, e0, dn, de, n, e)
        if math.isnan(d0):
            out[k] = math.inf
            continue
        gap = d0 - z
        # slope of the bilinear surface at (n, e): central differences of half a cell
        hn = 0.5 * dn
        he = 0.5 * de
        dpn = _bilinear(depth, n0, e0, dn, de, n + hn, e)
        dmn = _bilinear(depth, n0, e0, dn, de, n - hn, e)
        dpe = _bilinear(depth, n0, e0, dn, de, n, e + he)
        dme = _bilinear(depth, n0, e0, dn, de, n, e - he)
        gn = 0.0 if (math.isnan(dpn) or math.isnan(dmn)) else (dpn - dmn) / (2 * hn)
        ge = 0.0 if (math.isnan(dpe) or math.isnan(dme)) else (dpe - dme) / (2 * he)
        best = gap / math.sqrt(1.0 + gn * gn + ge * ge)
        if gap > 0.0:
            for r in radii:
                if r >= best:
                    break  # a farther ring cannot give less than the current best
                for m in range(n_directions):
                    zq = _bilinear(depth, n0, e0, dn, de, n + r * cos_a[m], e + r * sin_a[m])
                    if math.isnan(zq):
                        continue
                    dz = zq - z
                    cand = r if dz <= 0.0 else math.sqrt(r * r + dz * dz)
                    if cand < best:
                        best = cand
        out[k] = best
    return out


@numba.njit(cache=True)
def landmarks_within(points: FloatArray, centres: FloatArray, reach_m: FloatArray) -> np.ndarray:
    """Indices of the landmarks (centres (L,3), reach (L,)) whose centre lies closer than its reach to
    the bounding box of ``points`` (N,3): only these can have a point closer than the reach."""
    lo = np.empty(3)
    hi = np.empty(3)
    for a in range(3):
        lo[a] = points[0, a]
        hi[a] = points[0, a]
    for k in range(1, points.shape[0]):
        for a in range(3):
            v = points[k, a]
            if v < lo[a]:
                lo[a] = v
            if v > hi[a]:
                hi[a] = v
    out = np.empty(centres.shape[0], dtype=np.int64)
    m = 0
    for i in range(centres.shape[0]):
        d2 = 0.0
        for a in range(3):
            c = centres[i, a]
            g = lo[a] - c if c < lo[a] else (c - hi[a] if c > hi[a] else 0.0)
            d2 += g * g
        if math.sqrt(d2) < reach_m[i]:
            out[m] = i
            m += 1
    return out[:m]
