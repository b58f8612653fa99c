"""build_world: every registered scenario builds, determinism, hull clearance, ray casting."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from oceanchat.world.bathymetry import Bathymetry
from oceanchat.world.canyon import free_width_m
from oceanchat.world.currents import CurrentField
from oceanchat.world.raycast import TERRAIN_INDEX
from oceanchat.world.scenario import get_scenario, list_scenarios, load_scenario_file
from oceanchat.world.world import World, build_world


@pytest.fixture(scope="module")
def canyon() -> World:
    return build_world(get_scenario("canyon-v0"), 3)


@pytest.mark.parametrize("scenario_id", [s.id for s in list_scenarios()])
def test_every_registered_scenario_builds(scenario_id: str) -> None:
    spec = get_scenario(scenario_id)
    w = build_world(spec, 0)
    assert w.scenario_id == scenario_id and w.seed == 0
    assert bool(w.bathymetry.contains(w.start_position_ned_m[0], w.start_position_ned_m[1]))
    assert w.hull_clearance_m(w.start_position_ned_m)[0] > 2.0  # starts in free water
    assert len(w.landmarks) == len(spec.landmarks)
    assert len(w.current.components) == len(spec.current)
    assert w.water_type == spec.water.jerlov_type
    assert -math.pi <= w.start_yaw_rad < math.pi
    rc = w.raycaster
    assert rc.n_triangles < 1_200_000 and rc.uses_embree
    if w.exit_ned_m is not None:
        assert w.entry_ned_m is not None and w.route_ned_m.shape[0] >= 2
        w_min = free_width_m(w.bathymetry, w.route_ned_m, w.operating_depth_m).min()
        assert w_min >= 60.0
    else:
        assert w.route_ned_m.shape == (0, 3)
    v = w.current.velocity_ned_m_s(
        w.start_position_ned_m, 0.0, w.current.initial_state(np.random.default_rng(0))
    )
    assert v.shape == (3,) and np.linalg.norm(v) < 1.0


def test_same_scenario_and_seed_same_world(canyon: World) -> None:
    again = build_world(get_scenario("canyon-v0"), 3)
    other = build_world(get_scenario("canyon-v0"), 4)
    assert np.array_equal(canyon.bathymetry.seabed_depth_m, again.bathymetry.seabed_depth_m)
    assert np.array_equal(canyon.route_ned_m, again.route_ned_m)
    assert canyon.start_yaw_rad == again.start_yaw_rad
    assert not np.array_equal(canyon.route_ned_m, other.route_ned_m)


def test_start_at_entry_heading_down_the_canyon(canyon: World) -> None:
    assert canyon.entry_ned_m is not None
    np.testing.assert_array_equal(canyon.start_position_ned_m, canyon.entry_ned_m)
    r = canyon.route_ned_m
    ahead = r[10, :2] - r[0, :2]  # 50 m down the route
    assert abs(math.atan2(ahead[1], ahead[0]) - canyon.start_yaw_rad) < math.radians(5)


def test_hull_clearance_sees_steep_walls_and_the_floor(canyon: World) -> None:
    b = canyon.bathymetry
    op = canyon.operating_depth_m
    r = canyon.route_ned_m
    # Walk from the centreline towards a wall at the operating depth: clearance falls to 0 at the wall.
    k = len(r) // 2
    t = r[k + 1, :2] - r[k - 1, :2]
    t /= np.linalg.norm(t)
    normal = np.array([-t[1], t[0]])
    offs = np.arange(0.0, 150.0, 0.25)
    pts = np.column_stack([r[k, :2] + offs[:, None] * normal, np.full(offs.size, op)])
    z = b.seabed_depth_at(pts[:, 0], pts[:, 1])
    wall = int(np.argmax(z <= op))  # first sample in rock
    assert wall > 0
    clear = canyon.hull_clearance_m(pts[: wall + 1])
    vertical = z[: wall + 1] - op
    # Within a metre of the wall the clearance is at most about a metre (slope-corrected or not).
    near = slice(max(0, wall - 4), wall)
    assert np.all(clear[near] <= 1.0 + 1e-9)
    assert clear[wall] <= 0.25
    assert np.all(clear[:wall] <= vertical[:wall] + 1e-9)
    # Far from walls, the clearance is the (slope-corrected) height above the floor.
    mid = canyon.hull_clearance_m(np.array([[r[k, 0], r[k, 1], op]]))[0]
    assert 0.5 * (b.seabed_depth_at(r[k, 0], r[k, 1]) - op) < mid <= b.seabed_depth_at(r[k, 0], r[k, 1]) - op
    # Below the seabed: negative.
    assert canyon.hull_clearance_m(np.array([[r[k, 0], r[k, 1], 200.0]]))[0] < 0
    # Outside the map the terrain is unknown: +inf (the simulator reports leaving the map).
    n0 = b.bounds[0]
    assert canyon.hull_clearance_m(np.array([[n0 - 50.0, 0.0, op]]))[0] == np.inf


def test_hull_clearance_next_to_a_vertical_cliff() -> None:
    north = np.arange(0.0, 40.0 + 1e-9, 2.0)
    east = np.arange(0.0, 100.0 + 1e-9, 2.0)
    depth = np.where(east[None, :] < 51.0, 50.0, 10.0) * np.ones((north.size, 1))  # cliff at e in [50, 52]
    w = World(
        scenario_id="cliff-v0", seed=0, bathymetry=Bathymetry(north, east, depth), landmarks=(),
        current=CurrentField(), water_type="II", entry_ned_m=None, exit_ned_m=None, operating_depth_m=30.0,
        start_position_ned_m=np.array([20.0, 20.0, 30.0]), start_yaw_rad=0.0,
    )  # fmt: skip
    e = np.array([20.0, 40.0, 45.0, 48.0, 49.5])
    pts = np.column_stack([np.full(e.size, 20.0), e, np.full(e.size, 30.0)])
    clear = w.hull_clearance_m(pts)
    # the wall face at depth 30 m is at east = 51 m (bilinear between 50 m and 10 m over 50..52)
    assert clear[0] == pytest.approx(20.0)  # far from the cliff: the floor 20 m below
    np.testing.assert_allclose(clear[2:], 51.0 - e[2:], atol=0.6)  # next to it: the horizontal distance
    assert 11.0 - 0.6 <= clear[1] <= 12.0  # found by the 12 m ring: an upper bound within ring spacing


def test_landmarks_collide_and_are_seen(tmp_path: Path) -> None:
    w = build_world(get_scenario("reef-survey-v0"), 1)
    wreck = w.landmark("wreck")
    # resting on the seabed: its bottom touches the seabed under its centre
    bottom = wreck.position_ned_m[2] + 0.5 * wreck.size_m[2]
    seabed = float(w.bathymetry.seabed_depth_at(wreck.position_ned_m[0], wreck.position_ned_m[1]))
    assert bottom == pytest.approx(seabed, abs=1e-9)
    above = wreck.position_ned_m - np.array([0.0, 0.0, 0.5 * wreck.size_m[2] + 2.0])
    assert w.hull_clearance_m(above)[0] == pytest.approx(2.0, abs=1e-6)
    assert w.hull_clearance_m(wreck.position_ned_m)[0] < 0
    i = [lm.id for lm in w.landmarks].index("wreck")
    hits = w.raycaster.cast(above, np.array([[0.0, 0.0, 1.0]]), 50.0)
    assert hits.object_index[0] == i and hits.distance_m[0] == pytest.approx(2.0, abs=1e-6)
    np.testing.assert_allclose(hits.albedo_rgb[0], wreck.albedo_rgb)
    # and the terrain beside it is terrain, sandy on the flat seabed
    side = above + np.array([0.0, 60.0, 0.0])
    hits = w.raycaster.cast(side, np.array([[0.0, 0.0, 1.0]]), 100.0)
    assert hits.object_index[0] == TERRAIN_INDEX and hits.albedo_rgb[0, 0] > 0.6


def test_terrain_albedo_is_rocky_on_walls(canyon: World) -> None:
    rc = canyon.raycaster
    terrain = rc.face_object_index == TERRAIN_INDEX
    up = np.abs(rc.mesh.face_normals[terrain, 2])
    red = rc.face_albedo_rgb[terrain, 0]
    assert red[up > 0.99].mean() > red[up < 0.5].mean() + 0.2


def test_dem_file_world(tmp_path: Path) -> None:
    n = np.arange(0.0, 200.0 + 1e-9, 4.0)
    e = np.arange(0.0, 120.0 + 1e-9, 4.0)
    _, ee = np.meshgrid(n, e, indexing="ij")
    depth = 20.0 + 20.0 * np.exp(-(((ee - 60.0) / 30.0) ** 2))  # a channel along north
    np.savez(tmp_path / "channel.npz", depth=depth, north_m=n, east_m=e)
    (tmp_path / "dem.toml").write_text(
        'id = "channel-v0"\n[world]\nkind = "dem_file"\npath = "channel.npz"\noperating_depth_m = 25.0\n'
        "entry_ne_m = [10.0, 60.0]\nexit_ne_m = [190.0, 60.0]\n"
    )
    w = build_world(load_scenario_file(tmp_path / "dem.toml"), 0)
    assert w.bathymetry.shape == depth.shape
    np.testing.assert_allclose(w.entry_ned_m, [10.0, 60.0, 25.0])
    assert w.start_yaw_rad == pytest.approx(0.0, abs=1e-9)  # toward the exit, due north
