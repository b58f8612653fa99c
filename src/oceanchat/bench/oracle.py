"""The oracle path of a canyon run: the shortest feasible path on the fully known map (evaluation only).

The oracle *may* read ground truth: it is what the bench compares a flown path with, never something
a planner sees. For a scenario world (``scenario``, ``seed``) it builds the wall map at the operating
depth with :func:`oceanchat.bench.motion_bench.canyon_map_from_world` (seabed shallower than the
operating depth + :data:`~oceanchat.bench.motion_bench.NAVIGABLE_CLEARANCE_M` is a wall), then plans
from the entry pose to the exit with the vehicle's own A* motion planner (the same unicycle model and
primitives, so the path respects the turning radius) on that fully known grid without a horizon, with
the same safety margin as the executive. The 8-connected grid geodesic with that margin
(:func:`~oceanchat.bench.motion_bench.grid_geodesic_m`) is recorded too, as a cross-check and as the
fallback when the full-map A* does not reach the exit within its budget.

The full-map A* uses a coarse closed-set lattice (5 m, 15 deg) as ``oceanchat bench motion`` does; it
finds the 2 km canyons in 4-9 s on one core. Results are cached per (scenario, seed, margin,
resolution) in ``oracle.jsonl`` in the bench's out directory.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from oceanchat.core.errors import ConfigError, check_range

ORACLE_FILE = "oracle.jsonl"


@dataclass(frozen=True)
class OracleSpec:
    """What one oracle computation needs: a world and the map/planner settings (metres)."""

    scenario: str
    seed: int
    margin_m: float = 4.0
    resolution_m: float = 2.0
    preset: str = "ecomapper"

    def __post_init__(self) -> None:
        check_range("margin_m", self.margin_m, 0.0, 100.0, "m")
        check_range("resolution_m", self.resolution_m, 0.25, 20.0, "m")

    @property
    def key(self) -> tuple[str, int, float, float, str]:
        return (self.scenario, int(self.seed), float(self.margin_m), float(self.resolution_m), self.preset)


@dataclass(frozen=True)
class OracleResult:
    """Oracle path of one world (a value with a status).

    ``status``: ``"found"`` (the full-map A* reached the exit: ``path_length_m`` is its length),
    ``"geodesic_only"`` (A* did not reach the exit within its budget: ``path_length_m`` is the grid
    geodesic, which ignores the turning radius) or ``"no_path"`` (the exit is unreachable with this
    margin: ``path_length_m`` is NaN). ``astar_path_length_m`` / ``grid_geodesic_m``: both lengths (m);
    ``astar_status``: the motion planner's status; ``time_s``: wall time of the computation.
    """

    scenario: str
    seed: int
    margin_m: float
    resolution_m: float
    preset: str
    status: str
    path_length_m: float
    astar_path_length_m: float
    grid_geodesic_m: float
    astar_status: str
    astar_expansions: int
    time_s: float

    @property
    def spec(self) -> OracleSpec:
        return OracleSpec(self.scenario, self.seed, self.margin_m, self.resolution_m, self.preset)

    def to_dict(self) -> dict[str, Any]:
        """Strict-JSON dict (NaN lengths become None)."""
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> OracleResult:
        def length(x: Any) -> float:
            return math.nan if x is None else float(x)

        try:
            return cls(
                scenario=str(d["scenario"]),
                seed=int(d["seed"]),
                margin_m=float(d["margin_m"]),
                resolution_m=float(d["resolution_m"]),
                preset=str(d["preset"]),
                status=str(d["status"]),
                path_length_m=length(d["path_length_m"]),
                astar_path_length_m=length(d["astar_path_length_m"]),
                grid_geodesic_m=length(d["grid_geodesic_m"]),
                astar_status=str(d["astar_status"]),
                astar_expansions=int(d["astar_expansions"]),
                time_s=float(d["time_s"]),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError("oracle record", f"unreadable oracle record {d!r}: {exc}") from None


def compute_oracle(spec: OracleSpec) -> OracleResult:
    """Shortest feasible entry-to-exit path on the fully known map of ``spec``'s world (see module doc).

    Reads ground truth (evaluation only). Takes a few seconds per 2 km canyon.
    """
    import numpy as np

    from oceanchat.bench.motion_bench import canyon_map_from_world, grid_geodesic_m
    from oceanchat.motion.astar import AStarConfig, AStarPlanner
    from oceanchat.motion.primitives import PrimitiveSet
    from oceanchat.motion.unicycle import UnicycleModel
    from oceanchat.perception.occupancy import OccupancyGrid

    t0 = time.perf_counter()
    cmap = canyon_map_from_world(spec.scenario, int(spec.seed), spec.resolution_m)
    geo = grid_geodesic_m(cmap, spec.margin_m)
    model = UnicycleModel.from_vehicle(spec.preset)
    prims = PrimitiveSet.from_model(model)
    # The full-map reference settings of `oceanchat bench motion` (coarse lattice, generous budget).
    cfg = AStarConfig(
        horizon_m=1e5,
        margin_m=spec.margin_m,
        heuristic="dijkstra",
        position_resolution_m=5.0,
        heading_resolution_rad=math.radians(15.0),
        dijkstra_cell_m=4.0,
        max_expansions=400_000,
        time_budget_s=120.0,
    )
    full = OccupancyGrid.from_arrays(cmap.spec, cmap.wall, np.ones_like(cmap.wall))
    r = AStarPlanner(model, prims, cfg).plan(full, cmap.entry_pose, cmap.exit_ne_m)
    astar_len = float(r.path_length_m) if r.reached_goal else math.nan
    if r.reached_goal:
        status, length = "found", astar_len
    elif math.isfinite(geo):
        status, length = "geodesic_only", float(geo)
    else:
        status, length = "no_path", math.nan
    return OracleResult(
        scenario=spec.scenario,
        seed=int(spec.seed),
        margin_m=float(spec.margin_m),
        resolution_m=float(spec.resolution_m),
        preset=spec.preset,
        status=status,
        path_length_m=length,
        astar_path_length_m=astar_len,
        grid_geodesic_m=float(geo),
        astar_status=r.status.value,
        astar_expansions=int(r.expansions),
        time_s=time.perf_counter() - t0,
    )


class OracleCache:
    """Oracle results kept in a JSON-lines file (``<out>/oracle.jsonl``), one line per world.

    Lines are appended as results arrive; an unreadable (e.g. torn last) line is ignored.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._results: dict[tuple[str, int, float, float, str], OracleResult] = {}
        if self.path.exists():
            for line in self.path.read_text(encoding="utf-8").splitlines():
                line = line.strip()
                if not line:
                    continue
                try:
                    res = OracleResult.from_dict(json.loads(line))
                except (json.JSONDecodeError, ConfigError):
                    continue
                self._results[res.spec.key] = res

    def get(self, spec: OracleSpec) -> OracleResult | None:
        return self._results.get(spec.key)

    def missing(self, specs: Iterable[OracleSpec]) -> list[OracleSpec]:
        seen: set[tuple[str, int, float, float, str]] = set()
        out: list[OracleSpec] = []
        for s in specs:
            if s.key not in self._results and s.key not in seen:
                seen.add(s.key)
                out.append(s)
        return out

    def put(self, res: OracleResult) -> None:
        self._results[res.spec.key] = res
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a", encoding="utf-8", buffering=1) as f:
            f.write(json.dumps(res.to_dict(), allow_nan=False) + "\n")

    def __len__(self) -> int:
        return len(self._results)
