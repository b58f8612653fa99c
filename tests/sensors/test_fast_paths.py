"""The sensors' fast paths give the same floats, bit for bit, as the straightforward computations they
stand for (written out here as references): batched casts against one cast per sensor, the IMU's block
of samples against one sample at a time, the range finder, DVL and RGB camera against their plain
numpy formulas, the compass wrap against ``wrap_to_pi``, and the suite's lazily made stale readings."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest

from oceanchat.core.frames import wrap_to_pi
from oceanchat.core.state import RigidBodyState
from oceanchat.sensors import SensorContext, SensorSuite, default_sensor_config
from oceanchat.sensors.base import RayRequest, cast_batched, sensor_rng, slice_hits
from oceanchat.sensors.cameras import (
    MIN_LAMP_RANGE_M,
    CameraGeometry,
    RGBCamera,
    _cached_geometry,
    _rgb_from_hits,
    render_rgb,
    sun_direction_in_water,
)
from oceanchat.sensors.config import parse_sensor_spec
from oceanchat.sensors.navigation import IMU, _wrap_to_pi
from oceanchat.sensors.optics import water_optics
from oceanchat.sensors.ranging import DVL, NO_HIT, RangeFinder
from oceanchat.world.raycast import RayHits


def same(a, b) -> bool:
    """Same dtype, shape and bytes (so -0.0 differs from 0.0 and NaNs compare by their bits)."""
    a, b = np.asarray(a), np.asarray(b)
    return (a.dtype == b.dtype and a.shape == b.shape
            and np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes())


def same_reading(r1, r2) -> bool:
    if type(r1) is not type(r2):
        return False
    for f in dataclasses.fields(r1):
        x, y = getattr(r1, f.name), getattr(r2, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if not same(x, y):
                return False
        elif x != y or type(x) is not type(y):
            return False
    return True


def sensor(cls, name, raw, physics_hz=50):
    spec = parse_sensor_spec(name, raw)
    return cls(name, spec, round(physics_hz / spec.hz), physics_hz)


def random_state(rng, depth=(5.0, 25.0)) -> RigidBodyState:
    return RigidBodyState(
        0.0, np.array([rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(*depth)]),
        np.array([rng.normal() * 0.2, rng.normal() * 0.2, rng.uniform(-np.pi, np.pi)]),
        rng.normal(size=3), rng.normal(size=3) * 0.3, rng.normal(size=3),
    )


def random_hits(rng, n, max_range=100.0) -> RayHits:
    """Hits as a cast gives them: a miss is inf / False / zeros / -2; normals with signed zeros."""
    hit = rng.random(n) < 0.7
    dist = np.where(hit, rng.uniform(0.0, max_range, n), np.inf)
    dist[hit & (rng.random(n) < 0.05)] = -0.0
    normal = rng.normal(size=(n, 3))
    normal[rng.random((n, 3)) < 0.2] = -0.0
    normal[~hit] = 0.0
    albedo = np.where(hit[:, None], rng.random((n, 3)), 0.0)
    obj = np.where(hit, rng.integers(-1, 4, n), -2)
    return RayHits(dist, hit, normal, albedo, obj)


# ------------------------------------------------------------------------------------ batched casts


def slice_hits_reference(hits, start, stop, max_range_m):
    """Mask every ray beyond the range, as the suite did before (misses included)."""
    dist = hits.distance_m[start:stop]
    far = dist > max_range_m
    keep = ~far
    return RayHits(
        np.where(far, np.inf, dist),
        hits.hit[start:stop] & keep,
        hits.normal_ned[start:stop] * keep[:, None],
        hits.albedo_rgb[start:stop] * keep[:, None],
        np.where(far, -2, hits.object_index[start:stop]),
    )


def assert_same_hits(a: RayHits, b: RayHits, surface: bool = True) -> None:
    assert same(a.distance_m, b.distance_m) and same(a.hit, b.hit)
    if surface:
        assert same(a.normal_ned, b.normal_ned) and same(a.albedo_rgb, b.albedo_rgb)
        assert same(a.object_index, b.object_index)


@pytest.mark.parametrize("n", [1, 4, 8, 37, 3072])
def test_slice_hits_is_masking_every_ray(n):
    rng = np.random.default_rng(n)
    for _ in range(20):
        hits = random_hits(rng, n + 5)
        start, stop = 2, 2 + n
        for max_range in (0.0, 5.0, 50.0, 100.0, 1e9):
            ref = slice_hits_reference(hits, start, stop, max_range)
            assert_same_hits(slice_hits(hits, start, stop, max_range), ref)
            fast = slice_hits(hits, start, stop, max_range, surface=False)
            assert_same_hits(fast, ref, surface=False)


def cast_batched_reference(raycaster, requests):
    """The batch as the suite cast it before: broadcast origins, concatenated rays, every slice masked."""
    origins = np.concatenate(
        [np.broadcast_to(np.asarray(q.origins_ned_m, dtype=float), q.directions_ned.shape) for q in requests]
    )
    dirs = np.concatenate([q.directions_ned for q in requests])
    hits = raycaster.cast(origins, dirs, max(q.max_range_m for q in requests))
    out, start = [], 0
    for q in requests:
        out.append(slice_hits_reference(hits, start, start + q.n_rays, q.max_range_m))
        start += q.n_rays
    return out


def test_cast_batched_is_the_masked_batch_and_one_cast_per_request(scenes, wall_and_floor):
    rng = np.random.default_rng(3)
    for _ in range(30):
        requests = []
        for k in range(int(rng.integers(2, 5))):
            n = int(rng.choice([1, 4, 8, 200]))
            d = rng.normal(size=(n, 3))
            d /= np.linalg.norm(d, axis=1)[:, None]
            origin = np.array([rng.uniform(-5, 9), rng.uniform(-5, 5), rng.uniform(0, 29)])
            origins = origin if k % 2 else np.repeat(origin[None, :], n, axis=0)
            requests.append(RayRequest(origins, d, float(rng.choice([5.0, 12.0, 25.0, 100.0])),
                                       surface=bool(rng.random() < 0.5)))
        got = cast_batched(wall_and_floor, requests)
        for q, fast, ref in zip(requests, got, cast_batched_reference(wall_and_floor, requests), strict=True):
            assert_same_hits(fast, ref, surface=q.surface)
            # and what one cast of the request alone gives (a masked normal may be -0.0 where one
            # cast leaves 0.0: equal values)
            alone = wall_and_floor.cast(q.origins_ned_m, q.directions_ned, q.max_range_m)
            assert same(fast.distance_m, alone.distance_m) and same(fast.hit, alone.hit)
            if q.surface:
                assert np.array_equal(fast.normal_ned, alone.normal_ned) and same(fast.albedo_rgb, alone.albedo_rgb)
                assert same(fast.object_index, alone.object_index)


@pytest.mark.parametrize("cls, raw", [
    (RangeFinder, {"type": "RangeFinderSensor", "max_range_m": 20.0, "dropout_probability": 0.3}),
    (DVL, {"type": "DVLSensor", "max_range_m": 40.0}),
])
def test_sensors_without_surface_read_only_distance_and_hit(scenes, wall_and_floor, cls, raw):
    """A request with ``surface=False``: the reading does not depend on normals, albedo or indices."""
    s = sensor(cls, "x", raw)
    rng = np.random.default_rng(0)
    for i in range(20):
        ctx = scenes.context(wall_and_floor, random_state(rng))
        req = s.ray_request(ctx)
        assert req.surface is False
        hits = wall_and_floor.cast(req.origins_ned_m, req.directions_ned, req.max_range_m)
        junk = RayHits(hits.distance_m, hits.hit, np.full_like(hits.normal_ned, np.nan),
                       np.full_like(hits.albedo_rgb, -7.0), np.full_like(hits.object_index, 99))
        a = s.measure_hits(ctx, s.init_state(sensor_rng(i, "x")), req, hits)
        b = s.measure_hits(ctx, s.init_state(sensor_rng(i, "x")), req, junk)
        assert same_reading(a, b)


# ------------------------------------------------------------------------------------------ ranging


def range_reference(s: RangeFinder, ctx, rng, req, hits):
    origin, dirs = req.origins_ned_m, req.directions_ned
    n = s.n_beams
    noise = rng.standard_normal(n) * s.noise_sigma_m
    keep = rng.random(n) >= s.dropout_probability
    valid = hits.hit & keep
    ranges = np.where(valid, np.clip(hits.distance_m + noise, 0.0, s.max_range_m), NO_HIT)
    return ranges, valid.astype(np.int8), np.repeat(origin[None, :], n, axis=0), np.ascontiguousarray(dirs)


@pytest.mark.parametrize("sigma, dropout", [(0.05, 0.0), (0.05, 0.25), (0.0, 0.0), (0.0, 1.0)])
def test_range_finder_is_its_formula(scenes, wall_and_floor, sigma, dropout):
    s = sensor(RangeFinder, "range", {"type": "RangeFinderSensor", "max_range_m": 30.0, "noise_sigma_m": sigma,
                                      "dropout_probability": dropout, "position_body_m": (0.5, 0.1, 0.2)})
    rng = np.random.default_rng(1)
    st = s.init_state(sensor_rng(5, "range"))
    twin = sensor_rng(5, "range")
    for _ in range(50):
        ctx = scenes.context(wall_and_floor, random_state(rng))
        req = s.ray_request(ctx)
        hits = random_hits(rng, s.n_beams, 30.0)  # signed zero distances included
        r = s.measure_hits(ctx, st, req, hits)
        ranges, valid, origins, dirs = range_reference(s, ctx, twin, req, hits)
        assert same(r.values, ranges) and same(r.valid, valid)
        assert same(r.origins_ned_m, origins) and same(r.directions_ned, dirs)


def dvl_reference(s: DVL, ctx, rng, req, hits):
    sp = s.s
    state, r, dirs = ctx.state, req.extra, req.directions_ned
    range_noise = rng.standard_normal(4) * sp.range_sigma_m
    vel_noise = rng.standard_normal(3) * sp.velocity_sigma_m_s
    wt_noise = rng.standard_normal(3) * sp.water_track_sigma_m_s
    beam_valid = hits.hit & (dirs[:, 2] > 1e-6)
    slant = np.where(beam_valid, np.maximum(hits.distance_m + range_noise, 0.0), NO_HIT)
    n_valid = int(beam_valid.sum())
    altitude = float(np.mean(slant[beam_valid] * dirs[beam_valid, 2])) if n_valid else NO_HIT
    bottom_ok = n_valid >= sp.min_valid_beams
    v_body = np.asarray(state.velocity_body_m_s, dtype=float) + np.cross(
        state.angular_velocity_body_rad_s, s.mount.position_body_m)
    current_body = r.T @ np.asarray(ctx.water_velocity_ned_m_s, dtype=float)
    bottom = v_body + vel_noise if bottom_ok else np.zeros(3)
    return (bottom, np.array([1 if bottom_ok else 0], dtype=np.int8), np.array([altitude]), slant,
            beam_valid.astype(np.int8), v_body - current_body + wt_noise)


def test_dvl_is_its_formula(scenes, wall_and_floor):
    s = sensor(DVL, "dvl", {"type": "DVLSensor", "position_body_m": (0.3, -0.2, 0.4),
                            "orientation_deg": (2.0, -3.0, 20.0), "min_valid_beams": 3})
    rng = np.random.default_rng(2)
    st = s.init_state(sensor_rng(9, "dvl"))
    twin = sensor_rng(9, "dvl")
    n_valid_seen = set()
    for i in range(200):
        state = random_state(rng)
        if i % 7 == 0:  # upside down: beams looking up are never valid
            state = dataclasses.replace(state, euler_rad=np.array([np.pi, 0.0, 0.3]))
        ctx = scenes.context(wall_and_floor, state, current=tuple(rng.normal(size=3)))
        req = s.ray_request(ctx)
        hits = random_hits(rng, 4)
        r = s.measure_hits(ctx, st, req, hits)
        ref = dvl_reference(s, ctx, twin, req, hits)
        got = (r.values, r.bottom_valid, r.altitude_m, r.beam_ranges_m, r.beam_valid, r.water_track_m_s)
        assert all(same(a, b) for a, b in zip(got, ref, strict=True)), i
        n_valid_seen.add(int(r.beam_valid.sum()))
    assert n_valid_seen == {0, 1, 2, 3, 4}


def test_mean_is_sum_over_count():
    """np.mean of a 1-D float64 array is np.add.reduce of it over its length (the DVL's altitude)."""
    rng = np.random.default_rng(0)
    for n in range(1, 9):
        for _ in range(2000):
            x = rng.normal(size=n) * 10.0 ** rng.integers(-5, 6, n)
            assert same(np.float64(np.add.reduce(x) / n), np.mean(x))


# ------------------------------------------------------------------------------------- navigation


def test_compass_wrap_is_wrap_to_pi():
    rng = np.random.default_rng(0)
    values = np.concatenate([
        rng.normal(size=20000) * 4.0, rng.normal(size=5000) * 1e4, rng.uniform(-1e-300, 1e-300, 500),
        np.arange(-20, 21) * math.pi, np.nextafter(np.arange(-20, 21) * math.pi, np.inf),
        np.nextafter(np.arange(-20, 21) * math.pi, -np.inf), [0.0, -0.0, 1e308, -1e308, 5e-324, -5e-324],
    ])
    for v in values.tolist():
        assert same(np.float64(_wrap_to_pi(v)), np.float64(wrap_to_pi(v))), v


def imu_reference(s: IMU, rng, bias, ctx):
    """One IMU sample the straightforward way: four 3-vectors of normals, two biases."""
    sp = s.s
    sqdt = np.sqrt(s.period_s)
    z = rng.standard_normal(12)
    ba = bias[0:3] + z[0:3] * sp.accel_bias_walk_m_s2_sqrt_s * sqdt
    bg = bias[3:6] + z[3:6] * sp.gyro_bias_walk_rad_s_sqrt_s * sqdt
    r = ctx.state.rotation()
    r_bs = s.mount.sensor_to_body.T
    f_body = np.asarray(ctx.state.acceleration_body_m_s2, dtype=float) - r.T @ np.array([0.0, 0.0, sp.gravity_m_s2])
    f = r_bs @ f_body + ba + z[6:9] * sp.accel_sigma_m_s2
    w = r_bs @ np.asarray(ctx.state.angular_velocity_body_rad_s, dtype=float) + bg + z[9:12] * sp.gyro_sigma_rad_s
    return np.concatenate([ba, bg]), np.concatenate([f, w])


def test_imu_blocks_are_sample_by_sample(scenes, wall_and_floor):
    s = sensor(IMU, "imu", {"type": "IMUSensor", "orientation_deg": (1.0, -2.0, 30.0),
                            "accel_bias_walk_m_s2_sqrt_s": 0.3, "gyro_bias_walk_rad_s_sqrt_s": 0.01})
    rng = np.random.default_rng(4)
    st = s.init_state(sensor_rng(3, "imu"))
    twin = sensor_rng(3, "imu")
    bias = np.zeros(6)
    n = 3 * IMU.BLOCK + 5
    for i in range(n):
        if i in (7, IMU.BLOCK + 30):  # a bias set from outside, mid-block
            st.extra["bias"] = bias = rng.normal(size=6)
        ctx = scenes.context(wall_and_floor, random_state(rng))
        if i % 3:  # deferred: advance now, the reading later (as the suite does)
            token = s.advance(st)
            reading = s.materialize(ctx, st, token)
        else:
            reading = s.measure(ctx, st)
        bias, values = imu_reference(s, twin, bias, ctx)
        assert same(reading.values, values), i
        assert same(reading.linear_acceleration_m_s2, values[0:3])
        assert same(reading.angular_velocity_rad_s, values[3:6])
        assert same(st.extra["bias"], bias)


def test_imu_draws_like_one_sample_at_a_time():
    """Generator draws: one (k, 12) draw is k draws of 12 (what the blocks rely on)."""
    a, b = sensor_rng(1, "imu"), sensor_rng(1, "imu")
    block = a.standard_normal((IMU.BLOCK, 12))
    assert same(block, np.stack([b.standard_normal(12) for _ in range(IMU.BLOCK)]))


# ------------------------------------------------------------------------------------------- camera


def rgb_reference(spec, origin, dirs, hits, water_type, sun_elevation_deg, rng):
    """The RGB image formula evaluated over every ray (the surface terms zeroed where nothing is hit)."""
    optics = water_optics(water_type)
    hit = hits.hit
    r = np.where(hit, hits.distance_m, np.inf)
    e0 = max(float(np.sin(np.radians(sun_elevation_deg))), 0.0)
    l_w, cos_zw = sun_direction_in_water(sun_elevation_deg, spec.sun_azimuth_deg)
    f_d = float(spec.diffuse_fraction)
    n = hits.normal_ned
    facing = np.einsum("ij,ij->i", n, dirs)
    n = n * np.where(facing > 0.0, -1.0, 1.0)[:, None]
    cos_lamp = np.clip(-np.einsum("ij,ij->i", n, dirs), 0.0, 1.0)
    shade = (1.0 - f_d) * np.maximum(n @ l_w, 0.0) / cos_zw + f_d * (1.0 - n[:, 2]) / 2.0
    r_hit = np.where(hit, r, 1.0)
    depth_hit = origin[2] + r_hit * dirs[:, 2]
    sun = optics.downwelling(depth_hit) * (e0 * shade)[:, None]
    t_d = np.exp(-r_hit[:, None] * optics.beta_d_per_m)
    lamp = (spec.lamp_intensity * cos_lamp / np.maximum(r_hit, MIN_LAMP_RANGE_M) ** 2)[:, None] * t_d
    j = hits.albedo_rgb / np.pi * (sun + lamp)
    b_inf = optics.b_inf_per_irradiance * optics.downwelling(origin[2]) * e0
    t_b = np.exp(-r[:, None] * optics.beta_b_per_m)
    linear = np.where(hit[:, None], j * t_d, 0.0) + b_inf * (1.0 - t_b)
    if rng is not None and spec.noise_sigma > 0:
        linear = linear + rng.standard_normal(linear.shape) * (spec.noise_sigma / spec.exposure)
    display = np.clip(linear * spec.exposure, 0.0, 1.0) ** (1.0 / spec.gamma)
    return np.rint(display * 255.0).astype(np.uint8).ravel(), linear.astype(np.float32).ravel()


def test_rgb_is_its_formula_over_all_rays(scenes, wall_and_floor):
    spec = parse_sensor_spec("rgb", {"type": "RGBCamera", "width_px": 40, "height_px": 30, "max_range_m": 25.0})
    geom = CameraGeometry.from_spec(spec)
    rng = np.random.default_rng(6)
    fractions = []
    for i in range(40):
        state = random_state(rng, depth=(1.0, 29.0))
        origin, dirs = geom.world_rays(state)
        hits = wall_and_floor.cast(origin, dirs, spec.max_range_m)
        if i == 0:
            hits = RayHits(*(np.zeros_like(a) if k else np.full_like(a, np.inf) for k, a in
                             enumerate((hits.distance_m, hits.hit, hits.normal_ned, hits.albedo_rgb))),
                           np.full_like(hits.object_index, -2))  # nothing hit
        fractions.append(float(hits.hit.mean()))
        water, sun = ("II", "III", "9C")[i % 3], float(rng.uniform(-10.0, 90.0))
        seed = None if i % 2 else i
        img = _rgb_from_hits(geom, spec, origin, dirs, hits, water, sun,
                             None if seed is None else np.random.default_rng(seed))
        rgb, linear = rgb_reference(spec, origin, dirs, hits, water, sun,
                                    None if seed is None else np.random.default_rng(seed))
        assert same(img.rgb.ravel(), rgb) and same(img.linear.ravel(), linear), i
    assert min(fractions) == 0.0 and max(fractions) == 1.0 and any(0.0 < f < 1.0 for f in fractions)


def test_render_rgb_caches_geometry_by_exact_spec(scenes, wall_and_floor):
    cam = {"width_px": 24, "height_px": 18, "orientation_deg": (0.0, 10.0, 0.0)}
    state = scenes.state_at((0.0, 0.0, 20.0), (0.0, 0.0, 0.2))
    first = render_rgb(wall_and_floor, state, cam, "II")
    again = render_rgb(wall_and_floor, state, dict(cam), "II")
    assert same(first.rgb, again.rgb) and same(first.linear, again.linear)
    spec = parse_sensor_spec("c", {"type": "RGBCamera", **cam})
    geom = _cached_geometry(spec)
    assert geom is _cached_geometry(parse_sensor_spec("c", {"type": "RGBCamera", **cam}))
    assert not geom.directions_body.flags.writeable
    assert same(geom.directions_body, CameraGeometry.from_spec(spec).directions_body)
    # -0.0 and 0.0 may give different signs of zero: different entries
    minus = parse_sensor_spec("c", {"type": "RGBCamera", **cam, "orientation_deg": (-0.0, 10.0, 0.0)})
    assert _cached_geometry(minus) is not geom
    assert same(_cached_geometry(minus).directions_body, CameraGeometry.from_spec(minus).directions_body)


def test_rgb_sensor_reading_is_render(scenes, wall_and_floor):
    raw = {"type": "RGBCamera", "width_px": 20, "height_px": 16, "hz": 5}
    cam = sensor(RGBCamera, "rgb", raw)
    state = scenes.state_at((0.0, 0.0, 20.0), (0.1, 0.0, 0.3))
    ctx = scenes.context(wall_and_floor, state, water_type="III")
    st = cam.init_state(sensor_rng(2, "rgb"))
    reading = cam.measure(ctx, st)
    img = render_rgb(wall_and_floor, state, {k: v for k, v in raw.items() if k != "type"}, "III",
                     sensor_rng(2, "rgb"))
    assert same(reading.values, img.rgb) and same(reading.linear, img.linear)


# -------------------------------------------------------------------------------------------- suite


def run_suite(cfg, rc, scenes, steps, advance_between=()):
    suite = SensorSuite.from_config(cfg, 50)
    suite.reset(np.random.default_rng(11))
    out = []
    for k in steps:
        state = scenes.state_at((0.2 * k, 0.0, 20.0), (0.0, 0.0, 0.01 * k))
        ctx = SensorContext(k / 50, state, np.zeros(3), rc)
        if k in advance_between:
            suite.advance(k, k / 50, functools.partial(lambda c: c, ctx), k + 5)
            continue
        out.append(suite.observe(k, ctx))
    return suite, out


def test_readings_have_exactly_their_fields(scenes, wall_and_floor):
    cfg = default_sensor_config()
    cfg["rgb"].update(enabled=True, width_px=16, height_px=12, hz=5)
    cfg["loc"] = {"type": "LocationSensor", "hz": 5}
    cfg["gps"].update(max_fix_depth_m=50.0, hz=5)
    cfg["gps_no_fix"] = {"type": "GPSSensor", "hz": 5}
    _, obs = run_suite(cfg, wall_and_floor, scenes, range(30))
    kinds = set()
    for o in obs:
        for r in o.readings.values():
            assert set(vars(r)) == {f.name for f in dataclasses.fields(r)}
            kinds.add(type(r).__name__)
    assert len(kinds) == 7
    assert obs[0]["gps"].fresh and not obs[0]["gps_no_fix"].fresh and obs[0]["gps_no_fix"].fix[0] == 0


def test_stale_readings_and_the_nothing_due_view(scenes, wall_and_floor):
    """At a step with nothing due every reading is the last one marked stale; consecutive such steps
    share one mapping, and one after an advance gets the same readings."""
    cfg = {"range": {"type": "RangeFinderSensor", "hz": 10}, "compass": {"type": "CompassSensor", "hz": 5},
           "imu": {"type": "IMUSensor", "hz": 10}}
    _, obs = run_suite(cfg, wall_and_floor, scenes, range(30))
    _, with_advance = run_suite(cfg, wall_and_floor, scenes, range(30), advance_between=(11, 12))
    by_step = {o.step_index: o for o in with_advance}
    for o in obs:
        k = o.step_index
        for name, r in o.readings.items():
            period = {"range": 5, "compass": 10, "imu": 5}[name]
            last = obs[k - k % period].readings[name]
            assert r.fresh == (k % period == 0)
            assert same(r.values, last.values) and r.time_s == last.time_s
            if not r.fresh:
                assert r is obs[k - 1].readings[name] or obs[k - 1].readings[name].fresh
        if k in by_step:
            assert all(same_reading(r, by_step[k].readings[n]) for n, r in o.readings.items()), k
    nothing_due = [o for o in obs if not o.fresh_names()]
    assert [o.step_index for o in nothing_due][:4] == [1, 2, 3, 4]
    assert obs[1].readings is obs[2].readings is obs[4].readings  # one shared read-only mapping
    # right after an advance: the readings made anew (a dict), then one mapping shared from the next step
    assert isinstance(by_step[13].readings, dict) and by_step[14].readings is not by_step[13].readings
    assert by_step[16].readings is by_step[17].readings
