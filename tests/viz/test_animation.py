"""animation.gif: real frame durations, titled panels, the mission time, a depth colour bar."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
from PIL import Image

from oceanchat.viz.animation import (
    HEADER_PX,
    TITLE_PX,
    compose_frame,
    depth_colour_bar,
    format_mission_time,
    frame_durations_ms,
    write_animation,
)


def test_gif_frames_have_real_durations(tmp_path, short_mission):
    from oceanchat.sim import Simulator

    w = Simulator("canyon-short-v0", 0).world
    frames = short_mission.frames[:5]
    out = write_animation(frames, tmp_path / "a.gif", raycaster=w.raycaster, water_type=w.water_type, fps=8.0)
    im = Image.open(out)
    durations = []
    for k in range(im.n_frames):
        im.seek(k)
        durations.append(im.info.get("duration"))
    assert len(durations) == 5
    assert len(set(durations)) == 1 and durations[0] in (120, 130), durations  # 1000 / 8 = 125 ms, in 10 ms steps
    imgs = imageio.mimread(out)
    assert imgs[0].shape[1] == 600 and imgs[0].shape[0] == 200 + HEADER_PX + TITLE_PX


def test_durations_follow_fps():
    assert frame_durations_ms([0.0, 1.0], 2.0) == [500, 500]
    assert frame_durations_ms([0.0], 50.0) == [20]


def test_frame_has_titles_time_and_colour_bar(short_mission):
    fr = short_mission.frames[3]
    img = compose_frame(fr, None, 200)
    blank = compose_frame(fr, None, 200)
    assert np.array_equal(img, blank)  # deterministic
    header = img[:HEADER_PX]
    assert (header.max(axis=2) > 150).sum() > 200  # light text on the dark header
    titles = img[HEADER_PX : HEADER_PX + TITLE_PX]
    for k in range(3):  # each panel has a title
        assert (titles[:, k * 200 : (k + 1) * 200].max(axis=2) > 150).sum() > 50, k
    # the colour bar under the depth panel runs bright (near) to dark (far)
    bar = img[HEADER_PX + TITLE_PX + 150 + 8 + 4, 200 + 8 : 400 - 8].astype(float)
    assert bar[0].sum() > bar[-1].sum() + 200
    assert np.array_equal(bar.astype(np.uint8), depth_colour_bar(184, 8)[4])
    # a different mission time draws a different header
    later = compose_frame(short_mission.frames[6], None, 200)
    assert not np.array_equal(later[:HEADER_PX], header)


def test_mission_time_reads_as_time():
    assert format_mission_time(45.2) == "45 s"
    assert format_mission_time(185.0) == "3 min 05 s"
    assert format_mission_time(3720.0) == "1 h 02 min"
