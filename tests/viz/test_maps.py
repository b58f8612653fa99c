"""map.png: an aspect that fits the area, the key and the tasks beside the map, landmarks named, the
estimate drawn over the flown line."""

from __future__ import annotations

import imageio.v3 as iio

from oceanchat.viz.animation import MAP_MIN_ASPECT, plot_belief_map, task_lines


def _map(tmp_path, res, name="map.png", **kw):
    from oceanchat.sim import Simulator

    sim = Simulator("canyon-short-v0", 0)
    return iio.imread(plot_belief_map(
        res.grid, tmp_path / name, flown_ned_m=res.trajectory_ned_m, planned_paths=res.planned_paths,
        landmarks=sim.world.landmarks, tasks=res.summary["tasks"], start_ne_m=sim.world.start_position_ned_m,
        title="test", **kw))[..., :3]


def test_map_reads_at_a_glance(tmp_path, short_mission):
    res = short_mission
    img = _map(tmp_path, res, nav_ned_m=res.nav_trajectory_ned_m)
    h, w = img.shape[:2]
    # not a 400 x 900 strip: the 600 m x 150 m canyon is padded to a readable map, with the key beside it
    assert 0.8 < w / h < 2.0, (w, h)
    assert MAP_MIN_ASPECT == 0.5
    # the vehicle's estimate (white dashes) lies over the flown line (red): white pixels on the track
    without = _map(tmp_path, res, name="no-nav.png")
    red = (without[..., 0] > 180) & (without[..., 1] < 110) & (without[..., 2] < 110)
    now_white = red & (img.min(axis=2) > 150)  # red under the white dashes turns light
    assert red.sum() > 1000 and now_white.sum() > 0.05 * red.sum(), (red.sum(), now_white.sum())


def test_task_lines_say_status_and_verification():
    tasks = [
        {"action": "transit_canyon", "target": "canyon", "status": "done", "verified": True},
        {"action": "take_photo", "target": "wreck", "status": "done", "verified": False},
        {"action": "return_home", "target": "start", "status": "pending", "verified": False},
        {"action": "go_to_landmark", "target": "glider", "status": "failed", "verified": False},
    ]
    assert task_lines(tasks) == [
        "1. transit canyon: done, verified",
        "2. take photo wreck: done, NOT verified",
        "3. return home start: not reached",
        "4. go to landmark glider: FAILED",
    ]
