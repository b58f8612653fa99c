"""The photo payload: a photo pointed at a landmark within the visibility range shows it; the files and
records land in the run folder; the camera meters its exposure honestly and cheaply.

How "shows it" is judged: the pixels whose ray first hits the target (the world's ray caster through the
same camera geometry) against the open-water pixels (rays that hit nothing). The per-pixel noise of an
exposed frame is about 1-2 grey levels (``test_open_water_photo_is_noise_only``); a target "shows" when
its mean differs from the water's by at least 10 levels in some channel and by more than 5 standard
deviations of the water pixels, i.e. far beyond what noise could do over even a handful of pixels.
"""

from __future__ import annotations

import json
import math

import imageio.v3 as iio
import numpy as np
import pytest

from oceanchat.core.requests import PhotoRequest
from oceanchat.harness.photos import (
    MAX_INTEGRATION_GAIN,
    MAX_SENSOR_GAIN,
    MIN_EXPOSURE_FACTOR,
    PhotoRecord,
    exposed_spec,
    metered_exposure,
    photo_camera_spec,
    photo_file_name,
    pointed_spec,
    rgb_std,
    simulator_camera_spec,
    take_photo,
)
from oceanchat.sensors.cameras import render_rgb
from oceanchat.sensors.config import RGBCameraSpec
from oceanchat.sensors.optics import visibility_range_m
from oceanchat.sim.recording import read_jsonl
from oceanchat.sim.simulator import Simulator

SHOWS_MIN_LEVELS = 10.0
SHOWS_MIN_SIGMAS = 5.0


def _contrast(site, record, rgb, target_id):
    """(|target mean - water mean|, water pixel std) in grey levels in the channel where the target
    stands out most (in units of that channel's noise), and the target's share of the frame."""
    idx = site.object_index_image(record)
    target = idx == site.index_of(target_id)
    water = idx == -2
    assert water.sum() > 100, "the test pose must leave some open water in the frame"
    px = rgb.astype(float)
    noise = px[water].std(axis=0)
    if not target.any():
        return 0.0, float(noise.max()), 0.0
    diff = np.abs(px[target].mean(axis=0) - px[water].mean(axis=0))
    c = int(np.argmax(diff / np.maximum(noise, 0.5)))
    return float(diff[c]), float(noise[c]), float(target.mean())


def test_visibility_of_the_reef_site():
    # the figures the other tests rely on
    assert visibility_range_m("1C") == pytest.approx(8.09, abs=0.01)
    assert visibility_range_m("IB") == pytest.approx(33.3, abs=0.1)


@pytest.mark.parametrize("bearing_deg", [0.0, 125.0, 305.0])  # end on, sunlit side, shaded side
def test_photo_of_the_wreck_at_6_m_in_1c_shows_it(reef, bearing_deg):
    reef.face("wreck", 6.0, math.radians(bearing_deg))
    rec, rgb = reef.photo("wreck")
    assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8
    diff, noise, share = _contrast(reef, rec, rgb, "wreck")
    assert share > 0.1
    assert diff >= SHOWS_MIN_LEVELS and diff > SHOWS_MIN_SIGMAS * noise, (diff, noise)
    assert rec.rgb_std > 5.0  # an open-water frame is about 0.7 (noise only), see below


def test_the_fixed_exposure_of_the_agent_view_is_what_hides_it(reef):
    # issue 14: the periodic camera's fixed exposure (20, set for daylight near the surface) puts this
    # whole scene, 31 m deep in coastal water, into the lowest grey levels: the wreck at 6 m differs from
    # the water by a few levels only. The same radiance metered as a camera does stands out clearly.
    reef.face("wreck", 6.0, math.radians(125.0))
    state = reef.sim.vehicle.rigid_body()
    spec = simulator_camera_spec(reef.sim)
    fixed = render_rgb(reef.sim.world.raycaster, state, spec, "1C", np.random.default_rng(0))
    rec, rgb = reef.photo("wreck")
    idx = reef.object_index_image(rec)
    target, water = idx == reef.index_of("wreck"), idx == -2
    dark = fixed.rgb.astype(float)
    assert dark.max() < 60  # the brightest pixel of the fixed-exposure frame
    assert np.abs(dark[target].mean(axis=0) - dark[water].mean(axis=0)).max() < 5.0
    assert rec.exposure > 100 * spec.exposure
    assert np.abs(rgb[target].mean(axis=0) - rgb[water].mean(axis=0).astype(float)).max() >= SHOWS_MIN_LEVELS


def test_photo_of_the_wreck_from_15_m_in_clear_water_shows_it(reef_clear):
    reef_clear.face("wreck", 15.0, math.radians(125.0))
    rec, rgb = reef_clear.photo("wreck")
    diff, noise, share = _contrast(reef_clear, rec, rgb, "wreck")
    assert share > 0.05
    assert diff >= SHOWS_MIN_LEVELS and diff > SHOWS_MIN_SIGMAS * noise, (diff, noise)


def test_photo_of_the_wreck_from_15_m_in_1c_shows_nothing(reef):
    # 15 m is almost twice the visibility range of 1C: the contrast is exp(-0.48 * 15) ~ 1e-3 of the
    # inherent one, under one grey level. The camera honestly sees (nearly) open water.
    reef.face("wreck", 15.0, math.radians(125.0))
    rec, rgb = reef.photo("wreck")
    diff, _noise, share = _contrast(reef, rec, rgb, "wreck")
    assert share > 0.05  # the wreck is in the frame geometrically ...
    assert diff < 3.0  # ... but indistinguishable from the water


def test_pan_points_the_camera_away(reef):
    reef.face("reef-east", 5.0, 1.0, depth_m=25.0)
    ahead, _ = reef.photo("reef-east", pan_rad=0.0)
    away, _ = reef.photo("reef-east", pan_rad=math.pi)
    i = reef.index_of("reef-east")
    assert (reef.object_index_image(ahead) == i).mean() > 0.2
    assert not (reef.object_index_image(away) == i).any()
    assert ahead.rgb_std > 3.0 * away.rgb_std


def test_tilt_down_sees_what_is_below(reef):
    lm = reef.sim.world.landmark("wreck")
    above = lm.position_ned_m - np.array([0.0, 0.0, 0.5 * lm.size_m[2] + 5.0])  # 5 m above its deck
    reef.place(above, 0.3)
    level, _ = reef.photo("wreck", tilt_rad=0.0)
    down, _ = reef.photo("wreck", tilt_rad=-math.pi / 2)
    i = reef.index_of("wreck")
    assert (reef.object_index_image(down) == i).mean() > 0.5
    assert (reef.object_index_image(level) == i).mean() < 0.2  # the deck ahead, at the bottom of the frame
    assert down.tilt_rad == pytest.approx(-math.pi / 2)


def test_open_water_photo_is_noise_only(reef):
    # mid-water, looking level: the seabed is 23 m down, far beyond the visibility range
    reef.place(np.array([0.0, 0.0, 12.0]), 0.0)
    rec, rgb = reef.photo(None)
    assert rec.rgb_std < 1.5
    # a well exposed frame, not a black one: the water is mid-grey-blue-green
    mean = rgb.reshape(-1, 3).mean(axis=0)
    assert 60.0 < mean.max() < 200.0


def test_record_and_files_in_the_run_folder(reef, tmp_path):
    pos = reef.face("glider", 3.0, 2.0)
    req = PhotoRequest(task_index=2, target_id="glider", pan_rad=0.1, tilt_rad=-0.05, time_s=12.0,
                       label="glider 1/2")
    nav = pos + np.array([0.5, -0.25, 0.1])
    rec, rgb = take_photo(reef.sim, req, nav, 1.0, tmp_path, 7)
    assert rec.file == "photos/007-glider-1-2.png"
    assert (tmp_path / rec.file).is_file()
    assert np.array_equal(iio.imread(tmp_path / rec.file), rgb)
    assert rec.task_index == 2 and rec.target_id == "glider" and rec.label == "glider 1/2"
    assert rec.pan_rad == 0.1 and rec.tilt_rad == -0.05
    assert np.allclose(rec.true_position_ned_m, pos) and np.allclose(rec.nav_position_ned_m, nav)
    assert rec.nav_yaw_rad == 1.0
    assert rec.true_rpy_rad[2] == pytest.approx(float(reef.sim.vehicle.eta[5]))
    assert rec.hfov_rad == pytest.approx(math.radians(90.0))
    assert rec.vfov_rad == pytest.approx(2 * math.atan(math.tan(math.radians(45.0)) * 240 / 320))
    assert rec.water_type == "1C"
    assert rec.rgb_std == pytest.approx(rgb_std(rgb))
    # a second photo appends a second line; every line reads back as the record
    rec2, _ = take_photo(reef.sim, PhotoRequest(3, None, 0.0, 0.0, 13.0), nav, 1.0, tmp_path, 8)
    lines = read_jsonl(tmp_path / "photos.jsonl")
    assert [PhotoRecord.from_json(d) for d in lines] == [rec, rec2]
    assert json.loads(json.dumps(rec.to_json())) == rec.to_json()
    assert sorted(p.name for p in (tmp_path / "photos").iterdir()) == ["007-glider-1-2.png", "008-photo.png"]


def test_no_run_folder_writes_nothing(reef, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    reef.place(np.array([0.0, 0.0, 12.0]), 0.0)
    rec, _ = reef.photo(None, run_dir=None)
    assert rec.file == "" and not any(tmp_path.iterdir())


def test_photo_is_reproducible(reef):
    reef.face("reef-north", 4.0, 0.5)
    a = reef.photo("reef-north", index=3)[1]
    b = reef.photo("reef-north", index=3)[1]
    c = reef.photo("reef-north", index=4)[1]
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_each_pointing_renders_a_new_photo(reef):
    """A new pointing is rendered afresh, never a cached frame (its cost, under 200 ms, is measured by
    `oceanchat bench sim`, not asserted here: timings are flaky on a shared machine)."""
    reef.face("wreck", 6.0, 0.0)
    frames = [reef.photo("wreck", pan_rad=0.05 * k)[1] for k in range(3)]
    assert not np.array_equal(frames[0], frames[1]) and not np.array_equal(frames[1], frames[2])


def test_camera_spec_is_the_scenarios_even_when_disabled():
    spec = photo_camera_spec(None)
    assert (spec.width_px, spec.height_px) == (320, 240) and spec.hfov_deg == 90.0
    cfg = {"rgb": {"orientation_deg": (0.0, -20.0, 0.0), "hfov_deg": 70.0, "enabled": False},
           "depth": {"type": "DepthSensor"}}
    spec = photo_camera_spec(cfg, width_px=64, height_px=48)
    assert spec.orientation_deg == (0.0, -20.0, 0.0) and spec.hfov_deg == 70.0 and spec.width_px == 64
    named = photo_camera_spec({"sensors": {"cam": {"type": "RGBCamera", "lamp_intensity": 3.0}}})
    assert named.lamp_intensity == 3.0


def test_a_running_rgb_camera_is_the_one_used():
    cfg = {"rgb": {"enabled": True, "hfov_deg": 60.0, "orientation_deg": (0.0, -15.0, 0.0)},
           "depth": {"type": "DepthSensor"}}
    sim = Simulator("reef-survey-v0", seed=0, sensors=cfg)
    rec, rgb = take_photo(sim, PhotoRequest(0, None, 0.0, 0.0, 0.0), np.zeros(3), 0.0, None, 0)
    assert rec.hfov_rad == pytest.approx(math.radians(60.0)) and rgb.shape == (240, 320, 3)
    assert rec.mount_rpy_rad == pytest.approx((0.0, math.radians(-15.0), 0.0))


def test_pointing_adds_pan_to_yaw_and_tilt_to_pitch():
    spec = RGBCameraSpec(orientation_deg=(0.0, -10.0, 5.0))
    aimed = pointed_spec(spec, math.radians(90.0), math.radians(-30.0))
    assert aimed.orientation_deg == pytest.approx((0.0, -40.0, 95.0))


def test_metered_exposure():
    base = 20.0
    assert metered_exposure(np.zeros((6, 8, 3)), base) == base * MAX_INTEGRATION_GAIN * MAX_SENSOR_GAIN
    assert metered_exposure(np.full((6, 8, 3), 100.0), base) == base * MIN_EXPOSURE_FACTOR
    grey = np.full((6, 8, 3), 1e-3)
    assert metered_exposure(grey, base) == pytest.approx(180.0)  # mean to 18 % grey
    spot = grey.copy()
    spot[3, 3:5] = 0.05  # a small bright spot in the centre: kept below clipping
    assert metered_exposure(spot, base) == pytest.approx(0.95 / 0.05)
    # beyond the longest integration the gain amplifies the noise
    spec = RGBCameraSpec()
    assert exposed_spec(spec, 100.0).noise_sigma == spec.noise_sigma
    assert exposed_spec(spec, 2 * 20.0 * MAX_INTEGRATION_GAIN).noise_sigma == pytest.approx(2 * spec.noise_sigma)


def test_file_names_are_safe():
    assert photo_file_name(3, "wreck") == "photos/003-wreck.png"
    assert photo_file_name(12, "../../etc passwd") == "photos/012-etc-passwd.png"
    assert photo_file_name(0, "///") == "photos/000-photo.png"
