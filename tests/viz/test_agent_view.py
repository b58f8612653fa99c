"""The agent-view camera (forward-down, auto-exposed) shows a wall or landmark within its water's
visibility range, shows open water as open water, and its exposure is honest.

"Shows it" is judged as in ``tests/harness/test_photos.py``: the pixels whose ray hits a surface within
``NEAR_M`` against the pixels that see open water or a surface at least ``FAR_FACTOR`` visibility
ranges away (which the water has made indistinguishable from open water). The near pixels' mean must
differ from the far pixels' by at least 10 grey levels in some channel and by more than 5 standard
deviations of the far pixels (the noise, amplified by whatever gain the camera used).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from oceanchat.core.state import RigidBodyState
from oceanchat.sensors.cameras import render_rgb, render_rgb_metered
from oceanchat.sensors.optics import visibility_range_m
from oceanchat.viz.agent_view import agent_view_spec, render_agent_view
from oceanchat.world import build_world, get_scenario

SHOWS_MIN_LEVELS = 10.0
SHOWS_MIN_SIGMAS = 5.0
FAR_FACTOR = 3.0


@pytest.fixture(scope="module")
def worlds():
    return {sid: build_world(get_scenario(sid), 0) for sid in ("canyon-v0", "reef-survey-v0", "juan-de-fuca-v0")}


def _nearest_wall(world, pos):
    """(bearing rad, distance m) of the nearest surface on a horizontal ray from ``pos``."""
    best = (0.0, math.inf)
    for a in np.linspace(-math.pi, math.pi, 144, endpoint=False):
        d = np.array([math.cos(a), math.sin(a), 0.0])
        h = world.raycaster.cast(pos, d[None, :], 400.0)
        if h.hit[0] and float(h.distance_m[0]) < best[1]:
            best = (float(a), float(h.distance_m[0]))
    return best


def _contrast(view, near_m, vis_m):
    near = view.valid & (view.range_m <= near_m)
    far = ~view.valid | (view.range_m > FAR_FACTOR * vis_m)
    rgb = view.rgb.astype(float)
    diff = float(np.abs(rgb[near].mean(axis=0) - rgb[far].mean(axis=0)).max())
    noise = float(rgb[far].std(axis=0).max())
    return diff, noise, float(near.mean()), float(far.mean())


def _beside_the_wall(world, standoff_m, turn_deg):
    """A pose ``standoff_m`` from the nearest canyon wall at the start's depth, heading ``turn_deg``
    away from the wall's bearing (so the wall fills part of the frame and open water the rest)."""
    start = np.asarray(world.start_position_ned_m, dtype=float)
    bearing, dist = _nearest_wall(world, start)
    d = np.array([math.cos(bearing), math.sin(bearing), 0.0])
    pos = start + d * (dist - standoff_m)
    return RigidBodyState(0.0, pos, np.array([0.0, 0.0, bearing + math.radians(turn_deg)]))


@pytest.mark.parametrize(("scenario", "standoff_m"), [("canyon-v0", 3.0), ("canyon-v0", 5.0), ("canyon-v0", 6.5), ("juan-de-fuca-v0", 2.5)])
def test_a_wall_within_the_visibility_range_shows(worlds, scenario, standoff_m):
    world = worlds[scenario]
    vis = visibility_range_m(world.water_type)
    assert standoff_m < vis  # II: 8.6 m, 3C: 3.2 m
    view = render_agent_view(world.raycaster, _beside_the_wall(world, standoff_m, 60.0), world.water_type,
                             rng=np.random.default_rng(1))
    diff, noise, near_share, far_share = _contrast(view, min(8.0, vis), vis)
    assert near_share > 0.03 and far_share > 0.1, (near_share, far_share)  # the pose is what it says
    assert diff >= SHOWS_MIN_LEVELS and diff > SHOWS_MIN_SIGMAS * noise, (diff, noise)
    assert view.nearest_surface_m is not None and view.nearest_surface_m < standoff_m + 0.5


def test_the_old_fixed_exposure_hid_the_same_wall(worlds):
    # the same pose through the old agent view (forward, fixed exposure 20): a few grey levels only
    world = worlds["canyon-v0"]
    state = _beside_the_wall(world, 5.0, 60.0)
    spec = agent_view_spec()
    fixed = render_rgb(world.raycaster, state, spec, world.water_type, np.random.default_rng(1))
    assert fixed.rgb.max() < 80
    view = render_agent_view(world.raycaster, state, world.water_type, spec, np.random.default_rng(1))
    assert view.exposure_factor > 10.0
    assert view.rgb_std > 3.0 * float(np.mean(fixed.rgb.reshape(-1, 3).std(axis=0)))


@pytest.mark.parametrize("bearing_deg", [0.0, 125.0, 305.0])
def test_a_landmark_within_8_m_shows(worlds, bearing_deg):
    # the wreck of the reef site (Jerlov 1C, visibility 8.1 m) from 6 m on three sides, the camera
    # level with it and heading at it
    world = worlds["reef-survey-v0"]
    lm = world.landmark("wreck")
    b = math.radians(bearing_deg)
    target = np.asarray(lm.position_ned_m, dtype=float)
    # back off along the bearing until the hull is 6 m away
    pos = target.copy()
    d = np.array([math.cos(b), math.sin(b), 0.0])
    for r in np.arange(0.0, 60.0, 0.25):
        pos = target + d * r
        pos[2] = target[2] - 4.0
        if float(lm.signed_distance(pos[None, :])[0]) >= 6.0:
            break
    state = RigidBodyState(0.0, pos, np.array([0.0, 0.0, b + math.pi]))
    view = render_agent_view(world.raycaster, state, world.water_type, rng=np.random.default_rng(2))
    vis = visibility_range_m(world.water_type)
    diff, noise, near_share, _ = _contrast(view, 8.0, vis)
    assert near_share > 0.03
    assert diff >= SHOWS_MIN_LEVELS and diff > SHOWS_MIN_SIGMAS * noise, (diff, noise)
    assert view.scene_std > 5.0


def test_open_water_stays_open_water(worlds):
    # the canyon start pose: nearest surface 27 m, three visibility ranges away. The camera turns up its
    # exposure, but nothing is painted on: the noise-free frame is one colour, the noisy one only noise.
    world = worlds["canyon-v0"]
    start = RigidBodyState(0.0, np.asarray(world.start_position_ned_m, float), np.array([0.0, 0.0, world.start_yaw_rad]))
    view = render_agent_view(world.raycaster, start, world.water_type, rng=np.random.default_rng(3))
    assert view.nearest_surface_m is not None and view.nearest_surface_m > FAR_FACTOR * visibility_range_m("II")
    assert view.scene_std < 0.5
    assert view.rgb_std < 6.0


def test_the_exposure_is_applied_to_the_radiance_not_the_picture(worlds):
    # (pixel / 255) ** gamma / exposure recovers the radiance the camera measured (to the 8-bit step)
    world = worlds["reef-survey-v0"]
    state = RigidBodyState(0.0, np.array([108.0, 104.0, 24.0]), np.array([0.0, 0.0, math.radians(45.0)]))
    spec = agent_view_spec()
    m = render_rgb_metered(world.raycaster, state, spec, world.water_type, None)
    radiance = render_rgb(world.raycaster, state, spec, world.water_type, None).linear
    x = m.image.rgb.astype(float) / 255.0
    unclipped = (x > 0.02) & (x < 0.98)
    back = x ** spec.gamma / m.exposure
    step = (np.minimum(x + 1.0 / 255.0, 1.0) ** spec.gamma - x ** spec.gamma) / m.exposure
    assert unclipped.mean() > 0.9
    assert np.all(np.abs(back - radiance)[unclipped] <= step[unclipped])
    assert m.spec.exposure == m.exposure and m.exposure_factor == pytest.approx(m.exposure / 20.0)


def test_high_gain_amplifies_the_noise_as_it_says():
    from oceanchat.sensors.cameras import MAX_INTEGRATION_GAIN, exposed_spec

    spec = agent_view_spec()
    long = exposed_spec(spec, spec.exposure * MAX_INTEGRATION_GAIN)
    gained = exposed_spec(spec, spec.exposure * MAX_INTEGRATION_GAIN * 8.0)
    assert long.noise_sigma == spec.noise_sigma
    assert gained.noise_sigma == pytest.approx(8.0 * spec.noise_sigma)
