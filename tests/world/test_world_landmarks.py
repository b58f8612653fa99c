"""Landmarks: exact signed distances, meshes consistent with them, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError
from oceanchat.world.landmarks import KINDS, Landmark, make_landmark
from oceanchat.world.raycast import MeshPart, RayCaster


def test_every_kind_has_defaults_and_a_closed_outward_mesh() -> None:
    for kind in ("coral_reef", "shipwreck", "warship", "glider", "pipeline", "rock"):
        assert kind in KINDS
        lm = make_landmark(kind, kind, [10.0, -20.0, 30.0], 0.6)
        m = lm.to_mesh()
        assert m.is_watertight and m.volume > 0
        # Vertices lie on the surface (sphere/capsule facets are inscribed: within 3 % of the size).
        sd = lm.signed_distance(m.vertices)
        assert np.abs(sd).max() < 1e-6 + 0.03 * lm.size_m.max()
        # Points pushed out along face normals are outside; pushed in, inside.
        c = np.asarray(m.triangles_center)
        n = np.asarray(m.face_normals)
        step = 0.1 * float(lm.size_m[1])
        assert np.all(lm.signed_distance(c + step * n) > 0)
        assert np.all(lm.signed_distance(c - step * n) < 0)


def test_box_distance_values_and_yaw() -> None:
    lm = Landmark(
        "b", "shipwreck", np.array([100.0, 50.0, 20.0]), math.pi / 2, "box", np.array([40.0, 8.0, 6.0])
    )
    # yaw 90 deg: the box's length lies along east.
    assert lm.signed_distance([[100.0, 50.0 + 25.0, 20.0]])[0] == pytest.approx(5.0)
    assert lm.signed_distance([[100.0 + 9.0, 50.0, 20.0]])[0] == pytest.approx(5.0)
    assert lm.signed_distance([[100.0, 50.0, 20.0]])[0] == pytest.approx(-3.0)
    assert lm.signed_distance([[100.0 + 7.0, 50.0 + 24.0, 20.0]])[0] == pytest.approx(5.0)  # 3-4-5 corner


@settings(max_examples=30, deadline=None)
@given(
    shape=st.sampled_from(["sphere", "box", "cylinder", "capsule"]),
    yaw=st.floats(-math.pi, math.pi),
    seed=st.integers(0, 10_000),
)
def test_signed_distance_is_1_lipschitz_and_agrees_with_rays(shape: str, yaw: float, seed: int) -> None:
    size = {"sphere": [6.0, 6.0, 6.0], "box": [10.0, 4.0, 3.0], "cylinder": [12.0, 2.0, 2.0],
            "capsule": [9.0, 3.0, 3.0]}[shape]  # fmt: skip
    lm = Landmark("x", "rock", np.array([1.0, 2.0, 3.0]), yaw, shape, np.array(size))  # type: ignore[arg-type]
    rng = np.random.default_rng(seed)
    a = rng.uniform(-12, 12, (200, 3)) + lm.position_ned_m
    b = a + rng.normal(0, 1.0, a.shape)
    lip = np.abs(lm.signed_distance(a) - lm.signed_distance(b)) / np.linalg.norm(a - b, axis=1)
    assert lip.max() <= 1.0 + 1e-9
    # A ray aimed at the centre from outside hits the mesh at about the signed distance.
    caster = RayCaster([MeshPart(lm.to_mesh(), 0)])
    out = a[lm.signed_distance(a) > 0.5][:20]
    d = lm.position_ned_m - out
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    hits = caster.cast(out, d, 100.0)
    assert hits.hit.all()
    assert np.all(hits.distance_m >= lm.signed_distance(out) - 0.05 * max(size))


def test_bad_landmarks_raise_config_errors() -> None:
    with pytest.raises(ConfigError, match="unknown kind"):
        make_landmark("submarine", "s", [0, 0, 0])
    with pytest.raises(ConfigError, match=r"landmark r.size_m.width"):
        make_landmark("rock", "r", [0, 0, 0], size_m=[1.0, -1.0, 1.0], shape="box")
    with pytest.raises(ConfigError, match="sphere needs equal extents"):
        make_landmark("rock", "r", [0, 0, 0], size_m=[1.0, 2.0, 1.0])
    with pytest.raises(ConfigError, match="position_ned_m"):
        make_landmark("rock", "r", [0, 0])
    with pytest.raises(ConfigError, match=r"albedo_rgb\.g"):
        make_landmark("rock", "r", [0, 0, 0], albedo_rgb=[0.1, 2.0, 0.1])
