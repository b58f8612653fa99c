"""Ray casting against the true scene (terrain + landmarks) with trimesh and Embree.

The :class:`RayCaster` is the only way sensors look at the world. It combines any number of
triangle meshes, each tagged with an object index (``-1`` for terrain, ``i`` for landmark ``i``) and
a per-triangle RGB albedo, and answers batched ray queries.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import trimesh

from oceanchat.core.frames import FloatArray

TERRAIN_INDEX = -1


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
        self._face_normals: FloatArray = np.asarray(self.mesh.face_normals, dtype=float)
        self._face_vertex0: FloatArray = np.asarray(self.mesh.triangles[:, 0, :], dtype=float)
        # Our own Embree scene (embreex): vertices relative to the mesh's minimum corner in float32,
        # queried without trimesh's per-call overhead. Falls back to trimesh's intersector.
        self._origin = np.asarray(self.mesh.vertices, dtype=float).min(axis=0)
        self._scene = None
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
        """Cast rays from ``origins_ned_m`` (N,3 or 3) along unit ``directions_ned`` (N,3)."""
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
