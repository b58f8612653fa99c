"""Ray casting against the true scene (terrain + landmarks) with trimesh and Embree.

The :class:`RayCaster` is the only way sensors look at the world. It combines any number of
triangle meshes, each tagged with an object index (``-1`` for terrain, ``i`` for landmark ``i``) and
a per-triangle RGB albedo, and answers batched ray queries.

Embree (embreex, float32) finds the first triangle each ray hits; the distance is then the exact
float64 one to that triangle's plane. :meth:`RayCaster.cast` has two implementations with the same
results bit for bit: the reference one in numpy (:meth:`RayCaster._cast_numpy`), and a fast one for
the usual inputs (float64 C-contiguous (N,3) directions, one origin or (N,3)) that does the work
before and after Embree in two numba kernels instead of some thirty small numpy operations.

The kernels repeat numpy's arithmetic operation by operation. The one thing numpy does not fix is
the order in which ``np.einsum("ij,ij->i", a, b)`` sums the three products of a row (it depends on
the SIMD width numpy was built for: with 128-bit lanes it is ``(p0 + p2) + p1``). So the order is
found once by comparing einsum with the kernel's candidates on a fixed sample (:func:`_dot_order`);
where none matches bit for bit, ``cast`` always takes the numpy path.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
import trimesh

from oceanchat.core.frames import FloatArray

TERRAIN_INDEX = -1

# Orders of summing the products p0, p1, p2 of a 3-vector dot product that the kernels know; the
# trailing ``0.0 +`` is einsum's zero-initialised output (it turns a -0.0 sum into +0.0).
_ORDER_02_1 = 0  # 0 + ((p0 + p2) + p1): einsum with two float64 SIMD lanes (numpy 2.4 on x86-64 here)
_ORDER_SEQ = 1  # 0 + ((p0 + p1) + p2): einsum's scalar loop


@dataclass(frozen=True)
class RayHits:
    """Result of a batch of N rays.

    ``distance_m`` is ``inf`` where a ray hit nothing within its range; ``object_index`` is
    ``TERRAIN_INDEX`` for terrain, the landmark index otherwise, and ``-2`` for no hit.
    """

    distance_m: FloatArray  # (N,)
    hit: np.ndarray  # (N,) bool
    normal_ned: FloatArray  # (N, 3), zeros where no hit
    albedo_rgb: FloatArray  # (N, 3) in [0, 1], zeros where no hit
    object_index: np.ndarray  # (N,) int

    def __len__(self) -> int:
        return int(self.distance_m.shape[0])


@dataclass(frozen=True)
class MeshPart:
    """One mesh of the scene: triangles, its object index and its albedo (one colour or per face)."""

    mesh: trimesh.Trimesh
    object_index: int = TERRAIN_INDEX
    albedo_rgb: FloatArray | Sequence[float] = (0.5, 0.5, 0.5)


@numba.njit(cache=True, inline="always")
def _dot3(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float, order: int) -> float:
    """``np.einsum("ij,ij->i")`` of one row, summed in ``order`` (see ``_ORDER_*``)."""
    p0 = a0 * b0
    p1 = a1 * b1
    p2 = a2 * b2
    if order == _ORDER_02_1:
        return 0.0 + ((p0 + p2) + p1)
    return 0.0 + ((p0 + p1) + p2)


@numba.njit(cache=True)
def _dots(a: FloatArray, b: FloatArray, order: int) -> FloatArray:
    """Row-wise dot products of (N,3) arrays with :func:`_dot3` (for :func:`_dot_order`)."""
    out = np.empty(a.shape[0])
    for i in range(a.shape[0]):
        out[i] = _dot3(a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2], order)
    return out


@numba.njit(cache=True)
def _prepare(
    d: FloatArray, o: FloatArray, o_step: int, shift: FloatArray, order: int
) -> tuple[FloatArray, np.ndarray, np.ndarray]:
    """Unit directions (empty when every norm of ``d`` is within 1e-9 of 1: use ``d``) and Embree's
    float32 rays.

    Row ``i`` of the origins is ``o[i * o_step]`` (``o_step`` 0: one origin for all rays).
    """
    n = d.shape[0]
    norms = np.empty(n)
    # float(np.abs(norms - 1.0).max(initial=0.0)) > 1e-9, where a NaN anywhere makes the max NaN
    worst = 0.0
    nan = False
    for i in range(n):
        norm = math.sqrt(_dot3(d[i, 0], d[i, 1], d[i, 2], d[i, 0], d[i, 1], d[i, 2], order))
        norms[i] = norm
        err = abs(norm - 1.0)
        if math.isnan(err):
            nan = True
        elif err > worst:
            worst = err
    o32 = np.empty((n, 3), dtype=np.float32)
    d32 = np.empty((n, 3), dtype=np.float32)
    if not nan and worst > 1e-9:
        unit = np.empty((n, 3))
        for i in range(n):
            norm = norms[i] if norms[i] > 0 else 1.0
            for j in range(3):
                unit[i, j] = d[i, j] / norm
                d32[i, j] = np.float32(unit[i, j])
    else:
        unit = np.empty((0, 3))  # d is unit already (not returned itself: it may be read-only)
        for i in range(n):
            for j in range(3):
                d32[i, j] = np.float32(d[i, j])
    for i in range(n):
        k = i * o_step
        for j in range(3):
            o32[i, j] = np.float32(o[k, j] - shift[j])
    return unit, o32, d32


@numba.njit(cache=True)
def _resolve(
    tri: np.ndarray,
    d: FloatArray,
    o: FloatArray,
    o_step: int,
    face_geometry: FloatArray,
    face_albedo: FloatArray,
    face_object: np.ndarray,
    max_range_m: float,
    order: int,
) -> tuple[FloatArray, np.ndarray, FloatArray, FloatArray, np.ndarray]:
    """Distance to the plane of each ray's first triangle (``tri``, -1: none), kept within range."""
    n = tri.shape[0]
    dist = np.full(n, np.inf)
    hit = np.zeros(n, dtype=np.bool_)
    normal = np.zeros((n, 3))
    albedo = np.zeros((n, 3))
    obj = np.full(n, -2, dtype=np.int64)
    for i in range(n):
        t = tri[i]
        if t < 0:
            continue
        n0 = face_geometry[t, 0]
        n1 = face_geometry[t, 1]
        n2 = face_geometry[t, 2]
        denom = _dot3(d[i, 0], d[i, 1], d[i, 2], n0, n1, n2, order)
        safe = denom if abs(denom) > 1e-12 else 1e-12
        k = i * o_step
        r = _dot3(face_geometry[t, 3] - o[k, 0], face_geometry[t, 4] - o[k, 1], face_geometry[t, 5] - o[k, 2],
                  n0, n1, n2, order) / safe
        if r >= 0.0 and r <= max_range_m:
            dist[i] = r
            hit[i] = math.isfinite(r)
            obj[i] = face_object[t]
            normal[i, 0] = n0
            normal[i, 1] = n1
            normal[i, 2] = n2
            for j in range(3):
                albedo[i, j] = face_albedo[t, j]
    return dist, hit, normal, albedo, obj


@functools.cache
def _dot_order() -> int | None:
    """The ``_ORDER_*`` that reproduces this numpy's einsum row dot products bit for bit, or None.

    Checked on a fixed sample of rows (magnitudes over 12 decades, signed zeros, squares as in the
    norm check) in several batch sizes; a wrong order would disagree on a good part of them.
    """
    rng = np.random.default_rng(20240531)
    a = rng.normal(size=(600, 3)) * 10.0 ** rng.integers(-6, 7, (600, 3))
    b = rng.normal(size=(600, 3)) * 10.0 ** rng.integers(-6, 7, (600, 3))
    a[rng.random(a.shape) < 0.1] = 0.0
    a[rng.random(a.shape) < 0.1] = -0.0
    b[rng.random(b.shape) < 0.05] = -0.0
    for order in (_ORDER_02_1, _ORDER_SEQ):
        if all(
            np.array_equal(np.einsum("ij,ij->i", x, y).view(np.uint64), _dots(x, y, order).view(np.uint64))
            for k in (1, 2, 3, 5, 8, 17, 600)
            for x, y in ((a[:k], b[:k]), (a[:k], a[:k]), (b[-k:], b[-k:]))
        ):
            return order
    return None  # pragma: no cover - e.g. a numpy built to sum with fused multiply-adds


class RayCaster:
    """Batched ray casting against a fixed set of meshes (static description; build once)."""

    def __init__(self, parts: Sequence[MeshPart]) -> None:
        if not parts:
            raise ValueError("RayCaster needs at least one mesh")
        meshes = []
        albedo = []
        index = []
        for part in parts:
            m = part.mesh
            nf = len(m.faces)
            a = np.asarray(part.albedo_rgb, dtype=float)
            albedo.append(np.broadcast_to(a, (nf, 3)) if a.ndim == 1 else a.reshape(nf, 3))
            index.append(np.full(nf, part.object_index, dtype=np.int64))
            meshes.append(m)
        merged = trimesh.util.concatenate(meshes) if len(meshes) > 1 else meshes[0]
        self.mesh: trimesh.Trimesh = merged  # type: ignore[assignment]
        self.face_albedo_rgb: FloatArray = np.ascontiguousarray(np.concatenate(albedo), dtype=float)
        self.face_object_index: np.ndarray = np.concatenate(index)
        # Per face: unit normal (columns 0-2) and first vertex (3-5), one row per face for the kernel.
        self._face_geometry: FloatArray = np.ascontiguousarray(
            np.hstack([np.asarray(self.mesh.face_normals, dtype=float),
                       np.asarray(self.mesh.triangles[:, 0, :], dtype=float)])
        )
        self._face_normals: FloatArray = self._face_geometry[:, :3]
        self._face_vertex0: FloatArray = self._face_geometry[:, 3:]
        # Our own Embree scene (embreex): vertices relative to the mesh's minimum corner in float32,
        # queried without trimesh's per-call overhead. Falls back to trimesh's intersector.
        self._origin = np.asarray(self.mesh.vertices, dtype=float).min(axis=0)
        self._scene: Any = None
        try:
            from embreex import rtcore_scene
            from embreex.mesh_construction import TriangleMesh

            self._scene = rtcore_scene.EmbreeScene()
            TriangleMesh(
                scene=self._scene,
                vertices=(np.asarray(self.mesh.vertices, dtype=float) - self._origin).astype(np.float32),
                indices=np.asarray(self.mesh.faces, dtype=np.int32),
            )
        except ImportError:  # pragma: no cover - embreex is a dependency
            self._intersector = self.mesh.ray

    @property
    def n_triangles(self) -> int:
        return len(self.mesh.faces)

    @property
    def uses_embree(self) -> bool:
        return self._scene is not None

    def _first_triangle(self, o: FloatArray, d: FloatArray) -> np.ndarray:
        if self._scene is not None:
            return np.asarray(
                self._scene.run((o - self._origin).astype(np.float32), d.astype(np.float32)), dtype=np.int64
            )
        return np.asarray(self._intersector.intersects_first(o, d), dtype=np.int64)

    def cast(self, origins_ned_m: FloatArray, directions_ned: FloatArray, max_range_m: float) -> RayHits:
        """Cast rays from ``origins_ned_m`` (N,3 or 3) along unit ``directions_ned`` (N,3).

        Directions whose norms are not all within 1e-9 of 1 are normalised. Hits farther than
        ``max_range_m`` (by the exact distance to the triangle's plane) are misses.
        """
        d = np.asarray(directions_ned, dtype=float)
        if d.ndim == 1:
            d = d.reshape(1, -1)
        o = np.asarray(origins_ned_m, dtype=float)
        order = _dot_order() if self._scene is not None else None
        if (
            order is None
            or d.ndim != 2
            or d.shape[1] != 3
            or not d.flags.c_contiguous  # einsum may sum a strided row in another order
            or not isinstance(max_range_m, float | int | np.integer | np.float32 | np.float16)
        ):
            return self._cast_numpy(origins_ned_m, directions_ned, max_range_m)
        try:
            range_m = float(max_range_m)
        except OverflowError:  # an int beyond float64: numpy raises only when it compares a hit
            return self._cast_numpy(origins_ned_m, directions_ned, max_range_m)
        n = d.shape[0]
        if o.shape == (3,) or o.shape == (1, 3):
            o, o_step = o.reshape(1, 3), 0
        elif o.shape == (n, 3):
            o, o_step = np.ascontiguousarray(o), 1
        else:
            return self._cast_numpy(origins_ned_m, directions_ned, max_range_m)
        if n == 0:
            return self._cast_numpy(origins_ned_m, directions_ned, max_range_m)
        unit, o32, d32 = _prepare(d, o, o_step, self._origin, order)
        if unit.shape[0] != n:
            unit = d
        tri = self._scene.run(o32, d32)
        dist, hit, normal, albedo, obj = _resolve(
            tri, unit, o, o_step, self._face_geometry, self.face_albedo_rgb, self.face_object_index,
            range_m, order,
        )
        return RayHits(distance_m=dist, hit=hit, normal_ned=normal, albedo_rgb=albedo, object_index=obj)

    def _cast_numpy(self, origins_ned_m: FloatArray, directions_ned: FloatArray, max_range_m: float) -> RayHits:
        """Reference implementation of :meth:`cast` in numpy (any inputs; also without Embree)."""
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
            # First-hit triangle per ray (Embree), then the exact distance from the hit plane.
            tri = self._first_triangle(o, d)
            ray_idx = np.nonzero(tri >= 0)[0]
            if ray_idx.size:
                tri_idx = tri[ray_idx]
                nrm = self._face_normals[tri_idx]
                p0 = self._face_vertex0[tri_idx]
                denom = np.einsum("ij,ij->i", d[ray_idx], nrm)
                safe = np.where(np.abs(denom) > 1e-12, denom, 1e-12)
                r = np.einsum("ij,ij->i", p0 - o[ray_idx], nrm) / safe
                ok = (r >= 0.0) & (r <= max_range_m)
                ray_idx, tri_idx, r = ray_idx[ok], tri_idx[ok], r[ok]
                dist[ray_idx] = r
                obj[ray_idx] = self.face_object_index[tri_idx]
                normal[ray_idx] = self._face_normals[tri_idx]
                albedo[ray_idx] = self.face_albedo_rgb[tri_idx]
        return RayHits(
            distance_m=dist, hit=np.isfinite(dist), normal_ned=normal, albedo_rgb=albedo, object_index=obj
        )
