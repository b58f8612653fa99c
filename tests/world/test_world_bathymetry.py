"""Bathymetry: bilinear queries, validation, mesh orientation (checked with real rays)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import DEMError, OutOfMapError
from oceanchat.world.bathymetry import Bathymetry
from oceanchat.world.raycast import MeshPart, RayCaster


def plane(a: float, b: float, c: float, dn: float = 2.0, de: float = 3.0) -> Bathymetry:
    north = np.arange(-10.0, 30.0 + 1e-9, dn)
    east = np.arange(5.0, 50.0 + 1e-9, de)
    nn, ee = np.meshgrid(north, east, indexing="ij")
    return Bathymetry(north, east, a + b * nn + c * ee)


@settings(max_examples=40, deadline=None)
@given(
    a=st.floats(-50, 100),
    b=st.floats(-2, 2),
    c=st.floats(-2, 2),
    n=st.floats(-10, 30),
    e=st.floats(5, 50),
)
def test_bilinear_is_exact_on_planes(a: float, b: float, c: float, n: float, e: float) -> None:
    bathy = plane(a, b, c)
    assert bathy.seabed_depth_at(n, e) == pytest.approx(a + b * n + c * e, abs=1e-9)
    gn, ge = bathy.gradient_at(n, e)
    assert float(gn) == pytest.approx(b, abs=1e-9)
    assert float(ge) == pytest.approx(c, abs=1e-9)


def test_vectorised_shapes_and_bounds() -> None:
    bathy = plane(10.0, 0.1, -0.2)
    n = np.linspace(-10, 30, 12).reshape(3, 4)
    e = np.full((3, 4), 20.0)
    z = bathy.seabed_depth_at(n, e)
    assert z.shape == (3, 4)
    np.testing.assert_allclose(z, 10.0 + 0.1 * n - 0.2 * 20.0)
    assert bathy.bounds == (-10.0, 30.0, 5.0, 50.0)
    assert bathy.spacing_m == (2.0, 3.0)
    assert bathy.resolution_m == 3.0
    assert bool(bathy.contains(30.0, 50.0)) and not bool(bathy.contains(30.01, 50.0))


def test_outside_raises_or_nan() -> None:
    bathy = plane(10.0, 0.0, 0.0)
    with pytest.raises(OutOfMapError, match="outside the bathymetry"):
        bathy.seabed_depth_at([0.0, 100.0], [10.0, 10.0])
    z = bathy.seabed_depth_at([0.0, 100.0], [10.0, 10.0], outside="nan")
    assert z[0] == pytest.approx(10.0) and np.isnan(z[1])


@pytest.mark.parametrize(
    ("north", "east", "depth", "match"),
    [
        (np.arange(5.0), np.arange(4.0), np.zeros((4, 5)), "shape"),
        (np.array([0.0, 2.0, 1.0]), np.arange(3.0), np.zeros((3, 3)), "strictly increasing"),
        (np.array([0.0, 1.0, 3.0]), np.arange(3.0), np.zeros((3, 3)), "regularly spaced"),
        (np.arange(3.0), np.arange(3.0), np.array([[0, 1, np.nan], [0, 0, 0], [0, 0, 0]]), "non-finite"),
        (np.arange(1.0), np.arange(3.0), np.zeros((1, 3)), "at least 2"),
    ],
)
def test_bad_arrays_raise_dem_error(north, east, depth, match) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(DEMError, match=match):
        Bathymetry(north, east, depth)


def test_arrays_are_read_only_copies() -> None:
    depth = np.full((3, 3), 5.0)
    bathy = Bathymetry(np.arange(3.0), np.arange(3.0), depth)
    depth[0, 0] = 99.0
    assert bathy.seabed_depth_m[0, 0] == 5.0
    with pytest.raises(ValueError):
        bathy.seabed_depth_m[0, 0] = 1.0


def test_mesh_normals_point_up_and_vertical_rays_hit_the_bilinear_depth() -> None:
    rng = np.random.default_rng(4)
    north = np.arange(0.0, 40.0 + 1e-9, 4.0)
    east = np.arange(0.0, 32.0 + 1e-9, 4.0)
    depth = 30.0 + rng.normal(0.0, 3.0, (north.size, east.size))
    bathy = Bathymetry(north, east, depth)
    mesh = bathy.to_mesh()
    assert len(mesh.faces) == 2 * (north.size - 1) * (east.size - 1)
    assert np.all(np.asarray(mesh.face_normals)[:, 2] < 0)  # up = towards -z (NED)
    caster = RayCaster([MeshPart(mesh)])
    # Downward rays at cell corners and midpoints of cell edges: there the triangulation equals
    # the bilinear surface exactly.
    pts = np.array([[8.0, 12.0], [10.0, 12.0], [8.0, 14.0], [20.0, 4.0], [36.0, 30.0], [0.0, 2.0]])
    origins = np.column_stack([pts, np.zeros(len(pts))])
    hits = caster.cast(origins, np.tile([0.0, 0.0, 1.0], (len(pts), 1)), 100.0)
    assert hits.hit.all()
    np.testing.assert_allclose(hits.distance_m, bathy.seabed_depth_at(pts[:, 0], pts[:, 1]), atol=1e-6)
    assert np.all(hits.normal_ned[:, 2] < 0)
    # Upward rays from below the seabed hit the back faces: their normals point along the ray.
    up = caster.cast(origins + np.array([0.0, 0.0, 90.0]), np.tile([0.0, 0.0, -1.0], (len(pts), 1)), 100.0)
    assert up.hit.all() and np.all(up.normal_ned[:, 2] < 0)
