"""RayCaster.cast (numba kernels around Embree) against a copy of the reference numpy algorithm.

Every output array must be equal bit for bit (dtype, shape and bytes: signed zeros included) to what
the pure-numpy implementation gives for the same rays, on a procedural canyon, on a scenario with
landmarks, on every landmark kind, and on the awkward inputs (no rays, one ray, unnormalised, zero or
non-finite directions, strided, float32, read-only and misaligned arrays, odd range types).
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.world.landmarks import KINDS, make_landmark
from oceanchat.world.raycast import TERRAIN_INDEX, MeshPart, RayCaster, RayHits, _dot_order, _dots
from oceanchat.world.scenario import get_scenario
from oceanchat.world.world import World, build_world

FIELDS = ("distance_m", "hit", "normal_ned", "albedo_rgb", "object_index")


class Reference:
    """The algorithm of ``RayCaster.cast`` before the kernels, in numpy, on the caster's own Embree
    scene (so both see the same first triangles) and face tables taken afresh from its mesh."""

    def __init__(self, rc: RayCaster) -> None:
        self.rc = rc
        self.face_normals = np.asarray(rc.mesh.face_normals, dtype=float)
        self.face_vertex0 = np.asarray(rc.mesh.triangles[:, 0, :], dtype=float)

    def cast(self, origins_ned_m, directions_ned, max_range_m) -> RayHits:
        rc = self.rc
        d = np.atleast_2d(np.asarray(directions_ned, dtype=float))
        o = np.broadcast_to(np.asarray(origins_ned_m, dtype=float), d.shape)
        n = d.shape[0]
        norms = np.sqrt(np.einsum("ij,ij->i", d, d))[:, None]
        if float(np.abs(norms - 1.0).max(initial=0.0)) > 1e-9:
            d = d / np.where(norms > 0, norms, 1.0)
        d = np.ascontiguousarray(d)
        o = np.ascontiguousarray(o)
        dist = np.full(n, np.inf)
        obj = np.full(n, -2, dtype=np.int64)
        normal = np.zeros((n, 3))
        albedo = np.zeros((n, 3))
        if n:
            tri = np.asarray(
                rc._scene.run((o - rc._origin).astype(np.float32), d.astype(np.float32)), dtype=np.int64
            )
            ray_idx = np.nonzero(tri >= 0)[0]
            if ray_idx.size:
                tri_idx = tri[ray_idx]
                nrm = self.face_normals[tri_idx]
                p0 = self.face_vertex0[tri_idx]
                denom = np.einsum("ij,ij->i", d[ray_idx], nrm)
                safe = np.where(np.abs(denom) > 1e-12, denom, 1e-12)
                r = np.einsum("ij,ij->i", p0 - o[ray_idx], nrm) / safe
                ok = (r >= 0.0) & (r <= max_range_m)
                ray_idx, tri_idx, r = ray_idx[ok], tri_idx[ok], r[ok]
                dist[ray_idx] = r
                obj[ray_idx] = rc.face_object_index[tri_idx]
                normal[ray_idx] = self.face_normals[tri_idx]
                albedo[ray_idx] = rc.face_albedo_rgb[tri_idx]
        return RayHits(
            distance_m=dist, hit=np.isfinite(dist), normal_ned=normal, albedo_rgb=albedo, object_index=obj
        )


def assert_identical(ref: Reference, origins, directions, max_range_m) -> RayHits:
    """Cast with both; every array identical in dtype, shape and bytes. Returns the hits."""
    want = ref.cast(origins, directions, max_range_m)
    got = ref.rc.cast(origins, directions, max_range_m)
    for f in FIELDS:
        a, b = getattr(want, f), getattr(got, f)
        assert a.dtype == b.dtype and a.shape == b.shape, f
        assert np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes(), f
    return got


@pytest.fixture(scope="module")
def canyon() -> World:
    return build_world(get_scenario("canyon-v0"), 3)


@pytest.fixture(scope="module")
def canyon_ref(canyon: World) -> Reference:
    return Reference(canyon.raycaster)


@pytest.fixture(scope="module")
def reef_ref() -> Reference:
    w = build_world(get_scenario("reef-survey-v0"), 1)
    assert len(w.landmarks) > 0
    return Reference(w.raycaster)


@pytest.fixture(scope="module")
def landmarks_ref() -> tuple[Reference, np.ndarray]:
    """Every landmark kind in a row above a flat floor; returns the reference and their centres."""
    floor = trimesh.creation.box(extents=[600.0, 200.0, 1.0])
    floor.apply_translation([0.0, 0.0, 60.5])
    centres = np.array([[-250.0 + 100.0 * i, 10.0 * i, 40.0] for i in range(len(KINDS))])
    parts = [MeshPart(floor, TERRAIN_INDEX, (0.6, 0.5, 0.3))]
    for i, kind in enumerate(KINDS):
        lm = make_landmark(kind, f"{kind}-{i}", centres[i], 0.3 * i)
        parts.append(MeshPart(lm.to_mesh(), i, lm.albedo_rgb))
    return Reference(RayCaster(parts)), centres


def random_rays(rng: np.random.Generator, centre: np.ndarray, spread_m: float, n: int, kind: str):
    origins = centre + rng.normal(0.0, 1.0, (n, 3)) * np.array([spread_m, spread_m, spread_m / 4])
    d = rng.normal(size=(n, 3))
    if kind in ("unit", "mixed"):
        d /= np.linalg.norm(d, axis=1, keepdims=True)
    if kind == "scaled":
        d *= 10.0 ** rng.uniform(-3, 3, (n, 1))
    if kind == "mixed" and n:
        d[rng.random(n) < 0.2] = 0.0  # zero directions among unit ones: they get normalised (to 0)
        d[rng.random(n) < 0.2] *= 1.0 + 1e-6
    return origins, d


RANGES = st.sampled_from([0.0, 3.0, 20.0, 50.0, 100.0, 1e5, float("inf")])


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(0, 400),
    one_origin=st.booleans(),
    kind=st.sampled_from(["unit", "scaled", "raw", "mixed"]),
    max_range_m=RANGES,
)
def test_canyon_batches_identical(canyon: World, canyon_ref: Reference, seed: int, n: int, one_origin: bool,
                                  kind: str, max_range_m: float) -> None:
    rng = np.random.default_rng(seed)
    route = canyon.route_ned_m
    centre = route[rng.integers(len(route))].copy()
    centre[2] = rng.uniform(1.0, 1.5 * canyon.operating_depth_m)
    origins, d = random_rays(rng, centre, 40.0, n, kind)
    hits = assert_identical(canyon_ref, centre if one_origin else origins, d, max_range_m)
    assert len(hits) == n


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 300), one_origin=st.booleans(),
       kind=st.sampled_from(["unit", "scaled", "mixed"]), max_range_m=RANGES)
def test_reef_scenario_with_landmarks_identical(reef_ref: Reference, seed: int, n: int, one_origin: bool,
                                                kind: str, max_range_m: float) -> None:
    rng = np.random.default_rng(seed)
    mesh = reef_ref.rc.mesh
    # around the landmarks (object index >= 0)
    lm_faces = np.nonzero(reef_ref.rc.face_object_index >= 0)[0]
    centre = np.asarray(mesh.triangles_center)[rng.choice(lm_faces)] + rng.normal(0.0, 10.0, 3)
    origins, d = random_rays(rng, centre, 15.0, n, kind)
    assert_identical(reef_ref, centre if one_origin else origins, d, max_range_m)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 200), scale=st.floats(1e-3, 1e3))
def test_rays_aimed_at_every_landmark_kind_identical(landmarks_ref, seed: int, n: int, scale: float) -> None:
    ref, centres = landmarks_ref
    rng = np.random.default_rng(seed)
    target = centres[rng.integers(len(centres), size=n)]
    origins = target + rng.normal(0.0, 25.0, (n, 3))
    d = (target + rng.normal(0.0, 1.0, (n, 3)) - origins) * scale
    hits = assert_identical(ref, origins, d, 200.0)
    assert (hits.object_index >= 0).any() or n < 5


def test_zero_rays(canyon_ref: Reference) -> None:
    o = canyon_ref.rc.mesh.bounds.mean(axis=0)
    for origins in (o, np.zeros((0, 3)), o[None, :]):
        hits = assert_identical(canyon_ref, origins, np.zeros((0, 3)), 50.0)
        assert len(hits) == 0 and hits.normal_ned.shape == (0, 3)


def test_single_rays_and_list_inputs(canyon: World, canyon_ref: Reference) -> None:
    p = canyon.start_position_ned_m
    down = [0.0, 0.0, 1.0]
    for origins, directions in ((p, down), (p, [down]), (p[None, :], np.array([down])), (list(p), [0, 0, 7])):
        hits = assert_identical(canyon_ref, origins, directions, 500.0)
        assert hits.hit.shape == (1,) and bool(hits.hit[0])


def test_unnormalised_zero_and_non_finite_directions(canyon: World, canyon_ref: Reference) -> None:
    p = canyon.start_position_ned_m
    rng = np.random.default_rng(0)
    d = rng.normal(size=(50, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    assert_identical(canyon_ref, p, d, 100.0)  # unit: used as given
    assert_identical(canyon_ref, p, d * (1.0 + 2e-9), 100.0)  # just beyond the 1e-9 tolerance
    assert_identical(canyon_ref, p, d * (1.0 + 5e-10), 100.0)  # within it: not renormalised
    assert_identical(canyon_ref, p, d * 3.0, 100.0)
    z = d.copy()
    z[::7] = 0.0
    assert_identical(canyon_ref, p, z, 100.0)
    for bad in (np.nan, np.inf, -np.inf):
        for scale in (1.0, 3.0):  # a NaN norm anywhere: numpy's max is NaN, nothing is normalised
            b = d * scale
            b[3, 1] = bad
            with np.errstate(invalid="ignore"):  # inf / inf in the reference's normalisation
                assert_identical(canyon_ref, p, b, 100.0)
    b = d.copy()
    b[5] = -0.0
    assert_identical(canyon_ref, p, b, 100.0)


def test_misses_are_identical_and_empty(canyon: World, canyon_ref: Reference) -> None:
    p = canyon.start_position_ned_m.copy()
    p[2] = 2.0
    up = np.tile([0.0, 0.0, -1.0], (20, 1)) + np.random.default_rng(1).normal(0.0, 0.05, (20, 3))
    hits = assert_identical(canyon_ref, p, up, 100.0)  # out of the water: nothing to hit
    assert not hits.hit.any() and np.all(hits.object_index == -2) and not hits.normal_ned.any()
    down = np.tile([0.0, 0.0, 1.0], (5, 1))
    hits = assert_identical(canyon_ref, p, down, 0.5)  # within 0.5 m: nothing
    assert not hits.hit.any() and np.all(np.isinf(hits.distance_m))
    outside = canyon_ref.rc.mesh.bounds[1] + 1000.0
    assert not assert_identical(canyon_ref, outside, down, 1e6).hit.any()


def test_layouts_dtypes_and_range_types(canyon: World, canyon_ref: Reference) -> None:
    rng = np.random.default_rng(2)
    p = canyon.start_position_ned_m
    origins = p + rng.normal(0.0, 20.0, (64, 3))
    d = rng.normal(size=(64, 3))
    wide = np.hstack([d, d])
    assert_identical(canyon_ref, origins, wide[:, :3], 80.0)  # strided
    assert_identical(canyon_ref, origins, np.asfortranarray(d), 80.0)
    assert_identical(canyon_ref, np.asfortranarray(origins), d, 80.0)
    assert_identical(canyon_ref, origins[::-1], d[::-1], 80.0)  # negative strides
    assert_identical(canyon_ref, origins.astype(np.float32), d.astype(np.float32), 80.0)
    assert_identical(canyon_ref, origins, (d * 100).astype(np.int64), 80.0)
    ro = d.copy()
    ro.flags.writeable = False
    ro_o = origins.copy()
    ro_o.flags.writeable = False
    assert_identical(canyon_ref, ro_o, ro, 80.0)
    buf = np.zeros(d.nbytes + 1, dtype=np.uint8)
    misaligned = np.frombuffer(buf[1:].data, dtype=np.float64).reshape(64, 3)
    misaligned[:] = d
    assert not misaligned.flags.aligned
    assert_identical(canyon_ref, origins, misaligned, 80.0)
    for r in (80, np.float32(80.5), np.float64(80.5), np.int32(80), np.longdouble(80.5), True):
        assert_identical(canyon_ref, origins, d, r)
    assert_identical(canyon_ref, origins, d, np.array(80.0))
    assert_identical(canyon_ref, np.broadcast_to(p, (64, 3)), d, 80.0)
    assert_identical(canyon_ref, p.reshape(1, 3), d, 80.0)


def test_int_range_beyond_float_fails_alike(canyon: World, canyon_ref: Reference) -> None:
    p = canyon.start_position_ned_m
    down = np.array([[0.0, 0.0, 1.0]])
    for impl in (canyon_ref.cast, canyon_ref.rc.cast):
        with pytest.raises(OverflowError):
            impl(p, down, 10**400)  # a hit to compare: numpy cannot convert the bound
    up = np.array([[0.0, 0.0, -1.0]])
    assert_identical(canyon_ref, p, up, 10**400)  # no hit: nothing compared, no error


def test_bad_shapes_fail_alike(canyon_ref: Reference) -> None:
    d = np.ones((4, 3))
    for origins in (np.zeros((5, 3)), np.zeros(2)):
        for impl in (canyon_ref.cast, canyon_ref.rc.cast):
            with pytest.raises(ValueError):
                impl(origins, d, 10.0)


def test_grazing_rays_along_a_face(canyon_ref: Reference) -> None:
    """Rays in the plane of a flat floor's top face: denominators of 0, the 1e-12 guard."""
    floor = trimesh.creation.box(extents=[200.0, 200.0, 1.0])
    floor.apply_translation([0.0, 0.0, 20.5])  # top face at depth 20 m
    rock = trimesh.creation.icosphere(subdivisions=3, radius=2.0)
    rock.apply_translation([10.0, 0.0, 5.0])
    ref = Reference(RayCaster([MeshPart(floor, TERRAIN_INDEX, (0.6, 0.5, 0.3)), MeshPart(rock, 0, (0.9, 0.2, 0.2))]))
    rng = np.random.default_rng(3)
    a = rng.uniform(0, 2 * np.pi, 200)
    d = np.stack([np.cos(a), np.sin(a), rng.choice([0.0, 1e-13, -1e-13, 1e-7], 200)], axis=1)
    for z in (20.0, np.nextafter(20.0, 0.0), np.nextafter(20.0, 40.0)):
        origins = np.column_stack([rng.uniform(-150, 150, (200, 2)), np.full(200, z)])
        for r in (50.0, 500.0, float("inf")):
            assert_identical(ref, origins, d, r)
    # the well-posed cases as in tests/core: floor at 20 m, rock hit first, nothing upwards
    hits = assert_identical(ref, np.zeros(3), np.array([[0, 0, 1.0], [1, 0, 0.5], [0, 1.0, -1.0]]), 100.0)
    assert hits.distance_m[0] == pytest.approx(20.0) and hits.object_index[1] == 0 and not hits.hit[2]


def test_kernel_dot_order_matches_einsum() -> None:
    """The fast path is taken here, and its dot products equal einsum's on fresh data."""
    order = _dot_order()
    assert order is not None  # else cast is always the (identical, slower) numpy path
    rng = np.random.default_rng(4)
    for k in (1, 3, 4, 9, 1000):
        a = rng.normal(size=(k, 3)) * 10.0 ** rng.integers(-8, 9, (k, 3))
        b = rng.normal(size=(k, 3))
        a[rng.random(a.shape) < 0.1] = -0.0
        for x, y in ((a, b), (a, a), (b, b)):
            want = np.einsum("ij,ij->i", x, y)
            assert want.tobytes() == _dots(x, y, order).tobytes()
