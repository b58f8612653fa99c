"""Write ``site.npz``: a small synthetic DEM of a bending submarine channel, the example of a user's own
seabed for ``oceanchat pilot --scenario examples/my-site/site.toml``.

The seabed is a plateau 25 m deep cut by a channel 70 m deep whose centreline bends in an S (120 m to
either side over 1.1 km), with sloping walls and a little roughness: a route that leaves the box around
its entry and exit. The grid is 5 m, north 0-1100 m, east -300-300 m; depths positive down, in metres.
Run it again to regenerate the file (it is deterministic); any DEM that ``oceanchat.world.dem.load_dem``
reads (.npy, .npz, NetCDF or GeoTIFF with the ``dem`` extra) can take its place.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

PLATEAU_M, FLOOR_M = 25.0, 70.0
FLOOR_HALF_WIDTH_M, WALL_WIDTH_M = 40.0, 35.0


def centreline_east_m(north_m: np.ndarray) -> np.ndarray:
    return 120.0 * np.sin(2.0 * np.pi * north_m / 1100.0)


def main() -> Path:
    north = np.arange(0.0, 1100.0 + 1e-9, 5.0)
    east = np.arange(-300.0, 300.0 + 1e-9, 5.0)
    nn, ee = np.meshgrid(north, east, indexing="ij")
    off = np.abs(ee - centreline_east_m(nn))
    t = np.clip((off - FLOOR_HALF_WIDTH_M) / WALL_WIDTH_M, 0.0, 1.0)
    depth = FLOOR_M - (FLOOR_M - PLATEAU_M) * (3 * t**2 - 2 * t**3)  # smooth walls
    rng = np.random.default_rng(2026)
    depth += 0.5 * rng.standard_normal(depth.shape)
    out = Path(__file__).with_name("site.npz")
    np.savez_compressed(out, north_m=north, east_m=east, depth_m=depth.astype(np.float32))
    return out


if __name__ == "__main__":
    print(main())
