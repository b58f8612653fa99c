"""The oracle path on the fully known map: it reaches the exit, is no shorter than the straight line and
no longer than the grid geodesic allows, and is cached per world."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from oceanchat.bench.canyon_bench import oracle_lengths
from oceanchat.bench.motion_bench import canyon_map_from_world
from oceanchat.bench.oracle import OracleCache, OracleResult, OracleSpec, compute_oracle
from oceanchat.core.errors import ConfigError, ParameterRangeError


@pytest.mark.slow
def test_oracle_on_canyon_easy_and_its_cache(tmp_path: Path) -> None:
    res = oracle_lengths("canyon-easy-v0", [0], tmp_path, margin_m=4.0, progress=False)
    r = res[0]
    assert r.status == "found" and r.astar_status == "found"
    cmap = canyon_map_from_world("canyon-easy-v0", 0)
    straight = float(np.hypot(*(cmap.exit_ne_m - cmap.entry_pose[:2])))
    # The A* path ends within the goal tolerance (10 m) of the exit: never much shorter than the
    # straight line; the 8-connected geodesic overestimates a free-space path by at most 8 %.
    assert straight - 10.0 <= r.path_length_m <= 1.1 * r.grid_geodesic_m
    assert r.path_length_m == r.astar_path_length_m
    lines = (tmp_path / "oracle.jsonl").read_text().splitlines()
    assert len(lines) == 1 and json.loads(lines[0])["seed"] == 0

    # cached: a second call computes nothing (an oracle function that would fail is never called)
    def boom(spec: OracleSpec) -> OracleResult:
        raise AssertionError("recomputed a cached oracle")

    again = oracle_lengths("canyon-easy-v0", [0], tmp_path, margin_m=4.0, oracle_fn=boom, progress=False)
    assert again[0] == r
    # a different margin is a different oracle, and a wider margin cannot shorten the path
    wider = compute_oracle(OracleSpec("canyon-easy-v0", 0, margin_m=8.0))
    assert wider.grid_geodesic_m >= r.grid_geodesic_m - 1e-9


def test_oracle_cache_round_trip_and_torn_lines(tmp_path: Path) -> None:
    res = OracleResult("canyon-v0", 3, 4.0, 2.0, "ecomapper", "geodesic_only", 2001.0, math.nan, 2001.0,
                       "node_budget", 400000, 12.0)  # fmt: skip
    c = OracleCache(tmp_path / "o.jsonl")
    assert c.get(res.spec) is None and c.missing([res.spec, res.spec]) == [res.spec]
    c.put(res)
    with (tmp_path / "o.jsonl").open("a") as f:
        f.write('{"scenario": "canyon-v0", "se')
    c2 = OracleCache(tmp_path / "o.jsonl")
    got = c2.get(res.spec)
    assert got is not None and got.path_length_m == 2001.0 and math.isnan(got.astar_path_length_m)
    assert len(c2) == 1 and c2.missing([res.spec]) == []
    with pytest.raises(ConfigError, match="oracle record"):
        OracleResult.from_dict({"scenario": "x"})
    with pytest.raises(ParameterRangeError, match="margin_m"):
        OracleSpec("canyon-v0", 0, margin_m=-1.0)
