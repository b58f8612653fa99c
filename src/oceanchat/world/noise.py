"""Seeded fractal (multi-octave value) noise on regular grids, for terrain detail.

Each octave is a lattice of independent standard-normal values at a spacing of
``base_wavelength_m / lacunarity**k``, interpolated with cubic splines and weighted by
``persistence**k``; the sum is divided by its analytic standard deviation so the result has unit
standard deviation (before interpolation smoothing) and the caller scales it to metres.
"""

from __future__ import annotations

import numpy as np

from oceanchat.core.frames import FloatArray


def fractal_noise(
    north_m: FloatArray,
    east_m: FloatArray,
    rng: np.random.Generator,
    octaves: int,
    base_wavelength_m: float,
    persistence: float = 0.5,
    lacunarity: float = 2.0,
) -> FloatArray:
    """Fractal noise sampled at query points ``(north_m, east_m)`` (arrays of one shape), in units
    of roughly one standard deviation. ``octaves == 0`` returns zeros (and draws nothing)."""
    n = np.asarray(north_m, dtype=float)
    e = np.asarray(east_m, dtype=float)
    out = np.zeros(np.broadcast_shapes(n.shape, e.shape))
    if octaves <= 0:
        return out
    from scipy import ndimage  # here: scipy.ndimage takes most of a second to import

    n0, e0 = float(np.min(n)), float(np.min(e))
    total_var = 0.0
    for k in range(octaves):
        wavelength = base_wavelength_m / lacunarity**k
        amp = persistence**k
        gi = (n - n0) / wavelength + 2.0
        gj = (e - e0) / wavelength + 2.0
        lattice = rng.standard_normal((int(np.max(gi)) + 5, int(np.max(gj)) + 5))
        out += amp * ndimage.map_coordinates(lattice, [gi, gj], order=3, mode="nearest", prefilter=False)
        total_var += amp * amp
    # Cubic B-spline smoothing without prefilter shrinks the variance of a white 2-D lattice to about 0.16
    # (about 0.4 per axis).
    return out / np.sqrt(total_var * 0.16)
