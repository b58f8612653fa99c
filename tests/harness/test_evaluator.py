"""The evaluator checks claims against truth: photos that truly show their target verify, photos facing
away, beyond the visibility range or behind terrain do not; orbits, bearings and survey coverage are
measured on the true track."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.core.state import RigidBodyState
from oceanchat.harness.evaluator import (
    SurveyArea,
    Verdict,
    camera_pose_ned,
    distance_to_point_m,
    distinct_bearings,
    landmark_surface_points,
    photo_bearings_deg,
    survey_coverage,
    swept_angle_deg,
    verify_orbits,
    verify_photo,
    verify_survey,
)
from oceanchat.harness.photos import PhotoRecord, photo_camera_spec, pointed_spec
from oceanchat.sensors.cameras import CameraGeometry
from oceanchat.sensors.optics import visibility_range_m
from oceanchat.sensors.swath import SurveySwath
from oceanchat.world.bathymetry import Bathymetry

VFOV_RAD = 2.0 * math.atan(math.tan(math.pi / 4) * 240 / 320)


def record_at(position_ned_m, yaw_rad: float, target_id: str | None, *, pan_rad: float = 0.0,
              tilt_rad: float = 0.0, water_type: str = "1C", rpy_rad=None, file: str = "photos/000-x.png",
              mount_rpy_rad=(0.0, 0.0, 0.0)) -> PhotoRecord:
    """A record of a shot from a constructed pose (nothing rendered)."""
    pos = tuple(float(x) for x in position_ned_m)
    rpy = tuple(rpy_rad) if rpy_rad is not None else (0.0, 0.0, float(yaw_rad))
    return PhotoRecord(file=file, time_s=0.0, task_index=0, target_id=target_id, label="x", pan_rad=pan_rad,
                       tilt_rad=tilt_rad, true_position_ned_m=pos, true_rpy_rad=rpy, nav_position_ned_m=pos,
                       nav_yaw_rad=float(yaw_rad), rgb_std=0.0, hfov_rad=math.pi / 2, vfov_rad=VFOV_RAD,
                       water_type=water_type, mount_rpy_rad=tuple(mount_rpy_rad))


# ----------------------------------------------------------------------------------------------- photos


def test_photo_of_the_wreck_at_6_m_verifies(reef):
    reef.face("wreck", 6.0, math.radians(125.0))
    rec, _ = reef.photo("wreck")
    v = verify_photo(reef.sim.world, rec)
    assert isinstance(v, Verdict) and v.verified, v.reason
    ev = v.evidence
    assert ev["distance_m"] == pytest.approx(6.0, abs=0.05)
    assert ev["off_axis_deg"] < 1.0 and ev["centre_in_fov"] and ev["in_fov"]
    assert ev["visibility_m"] == pytest.approx(visibility_range_m("1C"))
    assert ev["file_exists"] is None  # no run folder given: not checked
    assert set(v.to_json()) == {"verified", "reason", "evidence"}


def test_the_same_photo_pointed_away_does_not_verify(reef):
    reef.face("wreck", 6.0, math.radians(125.0))
    rec, _ = reef.photo("wreck", pan_rad=math.pi)
    v = verify_photo(reef.sim.world, rec)
    assert not v.verified
    assert "field of view" in v.reason and v.evidence["off_axis_deg"] == pytest.approx(180.0, abs=1.0)
    assert not v.evidence["in_fov"] and v.evidence["seen_samples"] == 0


def test_beyond_the_visibility_range_does_not_verify(reef, reef_clear):
    # the same pose 15 m off the wreck: verified in clear IB water (33 m), not in the site's 1C (8.1 m)
    for site in (reef, reef_clear):
        site.face("wreck", 15.0, math.radians(125.0))
    clear = verify_photo(reef_clear.sim.world, reef_clear.photo("wreck")[0])
    assert clear.verified, clear.reason
    murky = verify_photo(reef.sim.world, reef.photo("wreck")[0])
    assert not murky.verified
    assert "beyond the visibility range" in murky.reason and murky.evidence["distance_m"] > 8.09
    # and an explicit visibility range overrides the water's
    assert verify_photo(reef.sim.world, reef.photo("wreck")[0], visibility_m=20.0).verified


def test_a_target_behind_a_ridge_does_not_verify(reef):
    world = reef.sim.world
    glider = world.landmark("glider")  # mid-water at 12 m depth, its 1.8 m length across our view
    cam = glider.position_ned_m - np.array([0.0, 15.0, 0.0])  # 15 m west of it, looking east
    rec = record_at(cam, math.pi / 2, "glider", water_type="I")  # visibility 66 m: range is not the reason
    open_site = verify_photo(world, rec)
    assert open_site.verified, open_site.reason
    # a ridge rising to 2 m depth across the line of sight, 5-11 m west of the glider
    b = world.bathymetry
    depth = b.seabed_depth_m.copy()
    cols = (b.east_m >= glider.position_ned_m[1] - 11.0) & (b.east_m <= glider.position_ned_m[1] - 5.0)
    assert cols.any()
    depth[:, cols] = 2.0
    ridged = dataclasses.replace(world, bathymetry=Bathymetry(b.north_m, b.east_m, depth))
    assert float(ridged.bathymetry.seabed_depth_at(cam[0], cam[1])) > cam[2]  # the camera is in water
    v = verify_photo(ridged, rec)
    assert not v.verified
    assert "blocked by the seabed" in v.reason and v.evidence["blocked_by"] == "the seabed"
    assert v.evidence["centre_in_fov"] and v.evidence["distance_m"] < 15.0


def test_a_sliver_at_the_edge_of_the_frame_does_not_verify(reef):
    world = reef.sim.world
    lm = world.landmark("reef-north")  # a sphere of radius 8 m
    cam = lm.position_ned_m - np.array([10.0, 0.0, 0.0])  # 2 m off its surface, south of it
    assert verify_photo(world, record_at(cam, 0.0, "reef-north")).verified
    # turned 90 deg: only the sphere's rim (it spans +-53 deg from 2 m) is inside the 90 deg frame
    v = verify_photo(world, record_at(cam, math.radians(90.0), "reef-north"))
    assert not v.verified and "too little" in v.reason, v.reason
    assert 0 < v.evidence["seen_samples"] and v.evidence["in_view_fraction"] < 0.25
    v = verify_photo(world, record_at(cam, math.radians(150.0), "reef-north"))
    assert not v.verified and "field of view" in v.reason


def test_a_speck_does_not_verify(reef_clear):
    # the 1.8 m glider in clear water (33 m): 20 m away it spans ~14 px of the 320 px photo, 40 m away
    # it is out of range, and 30 m away (9 px) too small to make out
    world = reef_clear.sim.world
    glider = world.landmark("glider")
    for dist_m, ok in ((20.0, True), (30.0, False)):
        cam = glider.position_ned_m - np.array([0.0, dist_m, 0.0])  # west of it, looking east
        v = verify_photo(world, record_at(cam, math.pi / 2, "glider", water_type="IB"))
        assert v.verified is ok, v.reason
        assert v.evidence["apparent_size_px"] == pytest.approx(160.0 * 1.8 / dist_m, rel=0.15)
    assert "px across" in v.reason


def test_tilt_and_attitude_count(reef):
    world = reef.sim.world
    lm = world.landmark("wreck")
    above = lm.position_ned_m - np.array([0.0, 0.0, 0.5 * lm.size_m[2] + 5.0])
    # a level camera above the deck: only the deck ahead is in view, at the bottom of the frame
    level = verify_photo(world, record_at(above, 0.3 + lm.yaw_rad, "wreck"))
    down = verify_photo(world, record_at(above, 0.3, "wreck", tilt_rad=-math.pi / 2))
    assert down.verified and down.evidence["off_axis_deg"] < 1.0
    assert down.evidence["frame_fraction"] > level.evidence["frame_fraction"]
    # the vehicle pitched nose-down 45 deg with the camera tilted down another 45: the same view
    pitched = verify_photo(world, record_at(above, 0.3, "wreck", tilt_rad=-math.pi / 4,
                                            rpy_rad=(0.0, -math.pi / 4, 0.3)))
    assert pitched.verified and pitched.evidence["off_axis_deg"] < 1.0
    # tilted up instead: the wreck is below, out of the frame
    assert not verify_photo(world, record_at(above, 0.3, "wreck", tilt_rad=math.pi / 2)).verified


def test_camera_pose_agrees_with_the_renderer():
    # a pitched-down mount, pan and tilt on top, a rolled and pitched vehicle
    spec = photo_camera_spec({"rgb": {"orientation_deg": (0.0, -20.0, 10.0), "position_body_m": (0.5, 0.0, 0.1)}},
                             width_px=33, height_px=25)
    pan, tilt = 0.7, -0.3
    rpy = (0.1, -0.2, 2.0)
    state = RigidBodyState(0.0, np.array([1.0, 2.0, 3.0]), np.array(rpy))
    geom = CameraGeometry.from_spec(pointed_spec(spec, pan, tilt))
    origin, dirs = geom.world_rays(state)
    rec = dataclasses.replace(record_at((1.0, 2.0, 3.0), 2.0, None, pan_rad=pan, tilt_rad=tilt, rpy_rad=rpy,
                                        mount_rpy_rad=tuple(np.radians(spec.orientation_deg))),
                              mount_position_body_m=(0.5, 0.0, 0.1))
    centre, r_cam = camera_pose_ned(rec)
    assert np.allclose(centre, origin, atol=1e-12)
    grid = dirs.reshape(25, 33, 3)
    assert np.allclose(grid[12, 16], r_cam[:, 0], atol=1e-9)  # the centre pixel is on the optical axis
    assert grid[12, -1] @ r_cam[:, 1] > 0.5 and grid[-1, 16] @ r_cam[:, 2] > 0.5  # columns right, rows down


def test_photos_without_a_target_verify_when_the_file_is_there(reef, tmp_path):
    world = reef.sim.world
    rec = record_at((0.0, 0.0, 12.0), 0.0, None, file="photos/000-ahead.png")
    assert not verify_photo(world, rec, run_dir=tmp_path).verified  # no file yet
    assert not verify_photo(world, rec).verified  # nowhere to look for it
    (tmp_path / "photos").mkdir()
    (tmp_path / rec.file).write_bytes(b"png")
    v = verify_photo(world, rec, run_dir=tmp_path)
    assert v.verified and v.evidence["file_exists"] is True and "nothing else to check" in v.reason


def test_a_missing_file_or_an_unknown_target_does_not_verify(reef, tmp_path):
    world = reef.sim.world
    reef.face("wreck", 5.0, 0.0)
    rec, _ = reef.photo("wreck", run_dir=tmp_path, index=4)
    assert verify_photo(world, rec, run_dir=tmp_path).verified
    (tmp_path / rec.file).unlink()
    v = verify_photo(world, rec, run_dir=tmp_path)
    assert not v.verified and "not in the run folder" in v.reason
    v = verify_photo(world, dataclasses.replace(rec, target_id="kraken"))
    assert not v.verified and "no landmark 'kraken'" in v.reason


def test_landmark_surface_points_lie_on_the_surface(reef):
    for lm in reef.sim.world.landmarks:
        pts = landmark_surface_points(lm, 200)
        assert pts.shape == (200, 3)
        assert np.abs(lm.signed_distance(pts)).max() < 1e-6 * lm.bounding_radius_m + 1e-9
        # spread along the whole length, not only near the middle
        along = lm.to_local(pts)[:, 0]
        assert along.max() - along.min() > 0.8 * lm.size_m[0]


# ---------------------------------------------------------------------------------------------- bearings


def test_photo_bearings_of_verified_photos(reef):
    world = reef.sim.world
    lm = world.landmark("reef-north")
    recs = []
    for bearing_deg in (0.0, 90.0, 180.0, 270.0, 20.0):
        b = math.radians(bearing_deg)
        cam = lm.position_ned_m + 11.0 * np.array([math.cos(b), math.sin(b), 0.0])  # 3 m off the surface
        recs.append(record_at(cam, b + math.pi, "reef-north"))
    recs.append(record_at(recs[0].true_position_ned_m, 0.0, "reef-north"))  # facing away: not verified
    recs.append(record_at(recs[1].true_position_ned_m, math.radians(270.0), "wreck"))  # another target
    bearings = photo_bearings_deg(world, recs, "reef-north")
    assert np.allclose(bearings, [0.0, 90.0, 180.0, 270.0, 20.0], atol=1e-6)
    assert distinct_bearings(bearings) == 4
    assert distinct_bearings(bearings, min_separation_deg=100.0) == 2


def test_photos_passing_over_an_object_count_the_side_the_camera_looks_at(reef):
    """Shots taken passing over the wreck, the camera pitched down at it: the side seen is the way each
    pass came from, whatever the small offset of the camera from the centre; four passes a quarter turn
    apart are four sides, and four passes the same way are one."""
    world = reef.sim.world
    lm = world.landmark("wreck")
    top = float(lm.position_ned_m[2]) - 0.5 * float(lm.size_m[2])
    rng = np.random.default_rng(3)

    def overhead(heading_deg: float) -> PhotoRecord:
        h = math.radians(heading_deg)
        back = 2.5  # metres short of the centre along the pass, plus a sideways jitter
        side = float(rng.uniform(-1.0, 1.0))
        off = -back * np.array([math.cos(h), math.sin(h)]) + side * np.array([-math.sin(h), math.cos(h)])
        cam = np.array([lm.position_ned_m[0] + off[0], lm.position_ned_m[1] + off[1], top - 3.0])
        tilt = -math.atan2(float(lm.position_ned_m[2] - cam[2]), back)  # pitched down at the centre
        return record_at(cam, h, "wreck", tilt_rad=tilt)

    four = [overhead(h) for h in (10.0, 100.0, 190.0, 280.0)]
    assert all(verify_photo(world, r).verified for r in four)
    bearings = photo_bearings_deg(world, four, "wreck")
    # the side seen faces the way the pass came from
    assert np.allclose(np.sort(bearings), np.sort([190.0, 280.0, 10.0, 100.0]), atol=1e-6)
    assert distinct_bearings(bearings) == 4
    same = [overhead(100.0) for _ in range(4)]
    assert distinct_bearings(photo_bearings_deg(world, same, "wreck")) == 1


def test_distinct_bearings():
    assert distinct_bearings([]) == 0
    assert distinct_bearings([10.0]) == 1
    assert distinct_bearings([0.0, 350.0, 10.0]) == 1  # within 45 deg across north
    assert distinct_bearings([0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]) == 8
    assert distinct_bearings([0.0, 30.0, 60.0, 90.0]) == 2  # 0 and 60, or 30 and 90 ...
    assert distinct_bearings([0.0, 30.0, 60.0, 90.0], 30.0) == 4
    assert distinct_bearings([-90.0, 90.0, 450.0]) == 1 + 1  # 270 and 90 (450 = 90)
    with pytest.raises(ConfigError):
        distinct_bearings([0.0], 0.0)


# ------------------------------------------------------------------------------------------ swept angle


def _circle(n_turns: float, radius_m: float = 20.0, centre=(5.0, -3.0), n: int = 400, clockwise: bool = True):
    t = np.linspace(0.0, 2 * math.pi * n_turns, int(n * n_turns) + 1) * (1 if clockwise else -1)
    return np.column_stack([centre[0] + radius_m * np.cos(t), centre[1] + radius_m * np.sin(t)])


def test_swept_angle_of_circles():
    assert swept_angle_deg(_circle(1.0), (5.0, -3.0)) == pytest.approx(360.0)
    assert swept_angle_deg(_circle(2.0), (5.0, -3.0)) == pytest.approx(720.0)
    assert swept_angle_deg(_circle(2.0, clockwise=False), (5.0, -3.0)) == pytest.approx(720.0)
    assert swept_angle_deg(_circle(0.25), (5.0, -3.0)) == pytest.approx(90.0)
    # there and back again sweeps nothing net
    half = _circle(0.5)
    assert swept_angle_deg(np.vstack([half, half[::-1]]), (5.0, -3.0)) == pytest.approx(0.0, abs=1e-9)
    # a circle not around the centre sweeps nothing net either
    assert swept_angle_deg(_circle(1.0, 5.0, centre=(100.0, 0.0)), (0.0, 0.0)) == pytest.approx(0.0, abs=1e-9)
    # 3-D positions: the first two columns
    c3 = np.column_stack([_circle(1.0), np.full(401, 10.0)])
    assert swept_angle_deg(c3, (5.0, -3.0, 99.0)) == pytest.approx(360.0)
    assert swept_angle_deg(np.zeros((1, 2)), (1.0, 1.0)) == 0.0
    with pytest.raises(ConfigError):
        swept_angle_deg(np.zeros(4), (0.0, 0.0))


@settings(max_examples=60, deadline=None)
@given(
    gaps=st.lists(st.floats(0.05, 1.0), min_size=3, max_size=30),
    radii=st.lists(st.floats(0.5, 200.0), min_size=30, max_size=30),
    centre=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
    start=st.floats(-math.pi, math.pi),
    clockwise=st.booleans(),
)
def test_a_closed_polygon_around_the_centre_sweeps_360(gaps, radii, centre, start, clockwise):
    g = np.asarray(gaps) / np.sum(gaps) * 2 * math.pi  # exterior angles at the centre, summing to 2 pi
    assume(g.max() < 0.95 * math.pi)  # consecutive vertices less than 180 deg apart, as sampled tracks are
    theta = start + np.concatenate([[0.0], np.cumsum(g)]) * (1.0 if clockwise else -1.0)
    r = np.asarray(radii[: len(theta) - 1] + radii[:1])  # closed: the last vertex is the first
    pts = np.column_stack([centre[0] + r * np.cos(theta), centre[1] + r * np.sin(theta)])
    assert swept_angle_deg(pts, centre) == pytest.approx(360.0, abs=1e-6)


def test_verify_orbits():
    assert verify_orbits(_circle(2.0), (5.0, -3.0), 2).verified
    v = verify_orbits(_circle(1.5), (5.0, -3.0), 2)
    assert not v.verified and v.evidence["swept_deg"] == pytest.approx(540.0)


# ----------------------------------------------------------------------------------------------- surveys


def lawnmower(lane_offsets_m, length_m: float, depth_m: float, yaw_rad: float = 0.0, centre=(0.0, 0.0),
              step_m: float = 1.0) -> np.ndarray:
    """Boustrophedon lanes along ``yaw_rad`` at the given across-track offsets (m), as (N, 3) NED."""
    pts = []
    a = np.arange(-0.5 * length_m, 0.5 * length_m + 1e-9, step_m)
    for k, c in enumerate(lane_offsets_m):
        aa = a if k % 2 == 0 else a[::-1]
        pts.append(np.column_stack([aa, np.full(aa.size, c)]))
    local = np.vstack(pts)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    n = centre[0] + local[:, 0] * cy - local[:, 1] * sy
    e = centre[1] + local[:, 0] * sy + local[:, 1] * cy
    return np.column_stack([n, e, np.full(n.size, depth_m)])


SWATH = SurveySwath()  # 30 deg half angle: 11.55 m at 10 m altitude


def test_swath_model():
    assert float(SWATH.width_m(10.0)) == pytest.approx(2 * 10.0 * math.tan(math.radians(30.0)))
    assert float(SWATH.width_m(0.5)) == 2.0 and float(SWATH.width_m(100.0)) == 40.0  # the clips
    assert np.array_equal(SWATH.width_m([-1.0, 0.0, np.nan]), [0.0, 0.0, 0.0])  # no bottom below or unknown
    blind = SurveySwath(max_altitude_m=8.0)
    assert float(blind.width_m(7.9)) > 0.0 and float(blind.width_m(8.1)) == 0.0
    assert SWATH.track_spacing_m(10.0, overlap=0.2) == pytest.approx(0.8 * float(SWATH.width_m(10.0)))
    for bad in ({"half_angle_deg": 90.0}, {"max_swath_m": 0.0}, {"min_swath_m": 50.0}, {"max_altitude_m": -1.0}):
        with pytest.raises(ConfigError):
            SurveySwath(**bad)


def test_coverage_of_a_lawnmower_and_of_half_its_lanes():
    area = SurveyArea((0.0, 0.0), width_m=40.0, length_m=60.0)
    lanes = [-15.0, -5.0, 5.0, 15.0]  # 10 m apart, under the 11.55 m swath
    alt = lambda track: np.full(len(track), 10.0)  # noqa: E731
    full = lawnmower(lanes, 60.0, 25.0)
    assert survey_coverage(full, area, SWATH, true_altitudes_m=alt(full)) == pytest.approx(1.0)
    half = lawnmower(lanes[:2], 60.0, 25.0)
    assert survey_coverage(half, area, SWATH, true_altitudes_m=alt(half)) == pytest.approx(0.5, abs=0.03)
    # the same at a low true altitude: a 2.3 m swath covers only strips
    low = survey_coverage(full, area, SWATH, true_altitudes_m=np.full(len(full), 2.0))
    assert 4 * 2.3 / 40.0 - 0.06 < low < 4 * 2.3 / 40.0 + 0.06
    # rotating track and area together changes nothing
    yaw = math.radians(35.0)
    area_r = SurveyArea((100.0, -50.0), width_m=40.0, length_m=60.0, yaw_rad=yaw)
    full_r = lawnmower(lanes, 60.0, 25.0, yaw, (100.0, -50.0))
    half_r = lawnmower(lanes[:2], 60.0, 25.0, yaw, (100.0, -50.0))
    assert survey_coverage(full_r, area_r, SWATH, true_altitudes_m=alt(full_r)) == pytest.approx(1.0)
    assert survey_coverage(half_r, area_r, SWATH, true_altitudes_m=alt(half_r)) == pytest.approx(0.5, abs=0.03)
    # a track elsewhere covers nothing; an empty track nothing
    away = lawnmower(lanes, 60.0, 25.0, 0.0, (500.0, 500.0))
    assert survey_coverage(away, area, SWATH, true_altitudes_m=alt(away)) == 0.0
    assert survey_coverage(np.zeros((0, 3)), area, SWATH, true_altitudes_m=np.zeros(0)) == 0.0


def test_coverage_from_the_true_altitude_over_the_real_seabed(reef):
    world = reef.sim.world  # seabed about 35 m deep
    area = SurveyArea((50.0, 0.0), width_m=40.0, length_m=60.0)
    lanes = [-15.0, -5.0, 5.0, 15.0]
    assert survey_coverage(lawnmower(lanes, 60.0, 25.0, centre=(50.0, 0.0)), area, world=world) > 0.99
    # flown at 31 m depth (4 m altitude, 4.6 m swath) the same lanes leave gaps (fine cells: the
    # estimate is within a cell per strip edge)
    low = survey_coverage(lawnmower(lanes, 60.0, 31.0, centre=(50.0, 0.0)), area, world=world, cell_m=0.5)
    assert low == pytest.approx(4 * float(SWATH.width_m(4.0)) / 40.0, abs=0.06)
    with pytest.raises(ConfigError):
        survey_coverage(lawnmower(lanes, 60.0, 25.0), area)  # no altitudes, no world
    with pytest.raises(ConfigError):
        survey_coverage(np.zeros((5, 2)), area, world=world)


def test_verify_survey():
    assert verify_survey(0.95).verified
    v = verify_survey(0.5)
    assert not v.verified and v.evidence["coverage"] == 0.5 and "50%" in v.reason


def test_distance_to_point():
    assert distance_to_point_m((3.0, 4.0, 10.0), (0.0, 0.0, 10.0)) == pytest.approx(5.0)
    assert distance_to_point_m((3.0, 4.0, 10.0), (0.0, 0.0, 0.0), horizontal=True) == pytest.approx(5.0)
    assert distance_to_point_m((3.0, 4.0, 12.0), (0.0, 0.0, 0.0)) == pytest.approx(13.0)
