"""Depth and RGB cameras: z-depth of known planes, no-hit flags, water optics of the RGB image."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.sensors import (
    DepthCameraReading,
    RGBReading,
    SensorSuite,
    render_depth,
    render_rgb,
    water_optics,
)
from oceanchat.sensors.config import WATER_TYPES


def test_fronto_parallel_wall_has_constant_z_depth(scenes, wall_and_floor):
    img = render_depth(wall_and_floor, scenes.state_at(), {"width_px": 64, "height_px": 48, "hfov_deg": 90})
    assert img.depth_m.shape == (48, 64) and img.depth_m.dtype == np.float32
    assert img.valid.all()
    assert np.allclose(img.depth_m, 10.0, atol=1e-4)


def test_downward_camera_sees_floor_at_altitude(scenes):
    rc = scenes.caster(scenes.floor_z(30.0))
    cfg = {"width_px": 20, "height_px": 10, "hfov_deg": 60, "orientation_deg": (0.0, -90.0, 0.0)}
    img = render_depth(rc, scenes.state_at((0.0, 0.0, 22.0), (0.0, 0.0, 0.7)), cfg)
    assert np.allclose(img.depth_m, 8.0, atol=1e-4)


def test_oblique_wall_depth_is_z_not_range(scenes):
    rc = scenes.caster(scenes.wall_x(10.0))
    yaw = np.radians(30.0)
    img = render_depth(rc, scenes.state_at(euler=(0.0, 0.0, yaw)), {"width_px": 31, "height_px": 11, "hfov_deg": 40})
    # centre column looks along the optical axis: range 10/cos(30°) and z-depth equal there
    centre = img.depth_m[5, 15]
    assert centre == pytest.approx(10.0 / np.cos(yaw), rel=1e-4)
    # the wall recedes to the right (starboard, towards east): depth grows with the column
    row = img.depth_m[5]
    assert np.all(np.diff(row) > 0)


def test_nothing_in_view_reads_minus_one(scenes):
    rc = scenes.caster(scenes.wall_x(10.0))
    img = render_depth(rc, scenes.state_at(euler=(0.0, 0.0, np.pi)), {"width_px": 8, "height_px": 6})
    assert np.all(img.depth_m == -1.0) and not img.valid.any()
    near = render_depth(rc, scenes.state_at(), {"width_px": 8, "height_px": 6, "max_range_m": 5.0})
    assert np.all(near.depth_m == -1.0)


def test_depth_camera_in_suite(scenes, wall_and_floor):
    suite = SensorSuite.from_config({"cam": {"type": "DepthCamera", "hz": 2, "width_px": 16, "height_px": 12}}, 50)
    suite.reset(np.random.default_rng(0))
    r = suite.observe(0, scenes.context(wall_and_floor, scenes.state_at())).get("cam", DepthCameraReading)
    assert r.values.shape == (12, 16) and np.allclose(r.values, 10.0, atol=1e-4) and r.valid.all()


def _centre_linear(rc, state, water_type, **cfg):
    img = render_rgb(rc, state, {"width_px": 9, "height_px": 7, "hfov_deg": 20, **cfg}, water_type)
    return img.linear[3, 4].astype(float), img


@pytest.mark.parametrize("water_type", ["I", "IB", "II", "III", "1C", "3C"])
def test_rgb_darkens_and_turns_blue_green_with_distance(scenes, water_type):
    state = scenes.state_at((0.0, 0.0, 15.0))
    near, _ = _centre_linear(scenes.caster(scenes.wall_x(2.0)), state, water_type)
    far, _ = _centre_linear(scenes.caster(scenes.wall_x(15.0)), state, water_type)
    assert far.sum() < near.sum()
    red_share = lambda c: c[0] / c.sum()  # noqa: E731
    assert red_share(far) < red_share(near)
    assert (far[1] + far[2]) / far.sum() > (near[1] + near[2]) / near.sum()


def test_sunlight_fades_with_depth(scenes):
    for wt in ("I", "II", "1C"):
        shallow, _ = _centre_linear(scenes.caster(scenes.wall_x(3.0)), scenes.state_at((0.0, 0.0, 5.0)), wt,
                                    lamp_intensity=0.0)
        deep, _ = _centre_linear(scenes.caster(scenes.wall_x(3.0)), scenes.state_at((0.0, 0.0, 40.0)), wt,
                                 lamp_intensity=0.0)
        assert np.all(deep < shallow)
        # red fades faster than green with depth; in the ocean also faster than blue (in coastal water
        # dissolved organic matter absorbs blue about as strongly, Jerlov 1976)
        assert deep[0] / shallow[0] < deep[1] / shallow[1]
        if wt in ("I", "II"):
            assert deep[0] / shallow[0] < deep[2] / shallow[2]


def test_open_water_colour_blue_ocean_green_coast(scenes):
    rc = scenes.caster(scenes.wall_x(10.0))
    away = scenes.state_at((0.0, 0.0, 15.0), (0.0, 0.0, np.pi))
    ocean, img = _centre_linear(rc, away, "I")
    coast, _ = _centre_linear(rc, away, "5C")
    assert not img.valid.any()
    assert ocean[2] > ocean[1] > ocean[0]
    assert coast[1] > coast[2] and coast[1] > coast[0]


def test_lamp_is_inverse_square_when_alone(scenes):
    # a deep camera: sunlight negligible in 5C; compare the lamp-lit wall at 1 m and 2 m, backscatter removed
    o = water_optics("I")
    st = scenes.state_at((0.0, 0.0, 400.0))
    vals = []
    for d in (1.0, 2.0):
        c, _ = _centre_linear(scenes.caster(scenes.wall_x(d)), st, "I")
        b_inf = o.b_inf_per_irradiance * o.downwelling(400.0) * np.sin(np.radians(60.0))
        direct = c - b_inf * (1 - np.exp(-o.beta_b_per_m * d))
        vals.append(direct / np.exp(-2 * o.beta_d_per_m * d))
    assert np.allclose(vals[0] / vals[1], 4.0, rtol=0.02)


def test_rgb_outputs_and_noise(scenes, wall_and_floor):
    st = scenes.state_at()
    img = render_rgb(wall_and_floor, st, {}, "II", np.random.default_rng(0))
    assert img.rgb.shape == (120, 160, 3) and img.rgb.dtype == np.uint8
    assert img.linear.shape == (120, 160, 3) and img.linear.dtype == np.float32
    assert img.valid.all() and np.all(img.range_m >= 10.0 - 1e-4) and img.range_m.min() == pytest.approx(10.0, abs=0.1)
    a = render_rgb(wall_and_floor, st, {"width_px": 8, "height_px": 6}, "II", np.random.default_rng(1))
    b = render_rgb(wall_and_floor, st, {"width_px": 8, "height_px": 6}, "II", np.random.default_rng(1))
    c = render_rgb(wall_and_floor, st, {"width_px": 8, "height_px": 6}, "II", None)
    assert np.array_equal(a.linear, b.linear) and not np.array_equal(a.linear, c.linear)
    suite = SensorSuite.from_config({"rgb": {"type": "RGBCamera", "width_px": 8, "height_px": 6}}, 10)
    suite.reset(np.random.default_rng(0))
    r = suite.observe(0, scenes.context(wall_and_floor, st)).get("rgb", RGBReading)
    assert r.values.shape == (6, 8, 3) and r.linear.shape == (6, 8, 3) and r.fresh


def test_optics_coefficients_per_water_type():
    for wt in WATER_TYPES:
        o = water_optics(wt)
        assert o is water_optics(wt)  # cached
        for v in (o.kd_per_m, o.beta_d_per_m, o.beta_b_per_m, o.b_inf_per_irradiance):
            assert v.shape == (3,) and np.all(np.isfinite(v)) and np.all(v > 0)
        assert not np.allclose(o.beta_d_per_m, o.beta_b_per_m, rtol=1e-4, atol=0)  # beta^D != beta^B
    # turbidity orders the attenuation: clear ocean < ocean II < coastal 9C, in every band
    assert np.all(water_optics("I").beta_d_per_m < water_optics("II").beta_d_per_m)
    assert np.all(water_optics("II").beta_d_per_m < water_optics("9C").beta_d_per_m)
    # in clear ocean water red is the most attenuated band
    o = water_optics("I")
    assert o.kd_per_m[0] > o.kd_per_m[1] > o.kd_per_m[2]
