"""The shipped example of a user's own seabed (examples/my-site): a DEM file and a scenario TOML next to
it, flown end to end through the real entry point."""

from __future__ import annotations

import json
import runpy
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SITE = Path(__file__).resolve().parents[2] / "examples" / "my-site"


def test_the_example_dem_is_what_its_script_writes(tmp_path: Path) -> None:
    shutil.copy(SITE / "make_site.py", tmp_path / "make_site.py")
    runpy.run_path(str(tmp_path / "make_site.py"), run_name="__main__")
    fresh, shipped = np.load(tmp_path / "site.npz"), np.load(SITE / "site.npz")
    for k in ("north_m", "east_m", "depth_m"):
        assert np.array_equal(fresh[k], shipped[k]), k


def test_the_example_channel_leaves_the_entry_exit_line() -> None:
    from oceanchat.world import build_world
    from oceanchat.world.scenario import resolve_scenario

    w = build_world(resolve_scenario(SITE / "site.toml"), 0)
    a, b = np.asarray(w.entry_ned_m)[:2], np.asarray(w.exit_ned_m)[:2]
    # a quarter and three quarters of the way the channel lies ~100 m off the straight line: there the
    # line crosses the plateau, shallower than the operating depth (flying it straight hits a wall)
    for f in (0.25, 0.75):
        p = a + f * (b - a)
        assert float(w.bathymetry.seabed_depth_at(p[0], p[1])) < w.operating_depth_m - 10.0


@pytest.mark.slow
def test_the_example_site_flies_from_the_command_line(tmp_path: Path) -> None:
    p = subprocess.run([sys.executable, "-m", "oceanchat", "pilot", "navigate through the canyon", "--scenario",
                        str(SITE / "site.toml"), "--seed", "1", "--no-animation", "--json", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    s = json.loads(p.stdout.strip().splitlines()[-1])
    assert s["success"] and s["collisions"] == 0, s
    assert s["tasks"][0]["action"] == "transit_canyon" and s["tasks"][0]["verified"]
