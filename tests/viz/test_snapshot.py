"""``oceanchat scenario snapshot``: files, figures, and clear errors for bad input."""

from __future__ import annotations

import json

import imageio.v3 as iio
import numpy as np
import pytest

from oceanchat.cli import main


def _run(capsys, *args):
    rc = main(["scenario", "snapshot", *args])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_snapshot_at_the_start_pose_reports_open_water(tmp_path, capsys):
    rc, out, _ = _run(capsys, "canyon-v0", "--out", str(tmp_path))
    assert rc == 0
    d = json.loads(out)
    rgb = iio.imread(tmp_path / "rgb.png")
    depth = iio.imread(tmp_path / "depth.png")
    assert rgb.shape == (120, 160, 3) and depth.shape == (120, 160, 3)
    assert d["rgb_std"] == pytest.approx(float(np.mean(rgb.reshape(-1, 3).astype(float).std(axis=0))), abs=1e-3)
    assert d["water_type"] == "II" and d["visibility_range_m"] == pytest.approx(8.56, abs=0.01)
    # the start pose of the canyon: the nearest surface is far beyond what the water lets through
    assert d["nearest_surface_m"] > 3 * d["visibility_range_m"]
    assert d["within_visibility_fraction"] == 0.0 and d["scene_std"] < 0.5
    assert d["pose"]["depth_m"] == 45.0


def test_snapshot_near_the_wreck_shows_it(tmp_path, capsys):
    rc, out, _ = _run(capsys, "reef-survey-v0", "--seed", "0", "--pose", "108,104,24,45", "--out", str(tmp_path))
    assert rc == 0
    d = json.loads(out)
    assert d["nearest_surface_m"] < 8.0
    assert d["within_visibility_fraction"] > 0.1
    assert d["scene_std"] > 10.0 and d["rgb_std"] > 10.0
    assert d["pose"] == {"north_m": 108.0, "east_m": 104.0, "depth_m": 24.0, "heading_deg": 45.0}


def test_negative_coordinates_are_a_pose_not_an_option(tmp_path, capsys):
    rc, out, _ = _run(capsys, "reef-survey-v0", "--pose", "-300,0,5,90", "--out", str(tmp_path))
    assert rc == 0
    assert json.loads(out)["pose"]["north_m"] == -300.0


@pytest.mark.parametrize(("args", "message"), [
    (["nope-v0"], "unknown scenario"),
    (["canyon-v0", "--pose", "1,2"], "N,E,D,HEADING_DEG"),
    (["canyon-v0", "--pose", "a,b,c,d"], "four numbers"),
    (["canyon-v0", "--pose", "0,0,200,0"], "inside the seabed"),
    (["canyon-v0", "--pose", "0,99999,20,0"], "outside the map"),
    (["canyon-v0", "--pose", "0,0,-5,0"], "depth D must be"),
    (["canyon-v0", "--width", "4"], "--width"),
])
def test_bad_input_is_one_clear_line(tmp_path, capsys, args, message):
    rc, _, err = _run(capsys, *args, "--out", str(tmp_path / "x"))
    assert rc != 0
    assert message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
