"""The ray caster (world/raycast.py) against meshes with known geometry."""

import numpy as np
import pytest
import trimesh

from oceanchat.world.raycast import TERRAIN_INDEX, MeshPart, RayCaster


@pytest.fixture(scope="module")
def scene():
    floor = trimesh.creation.box(extents=[200, 200, 1.0])
    floor.apply_translation([0, 0, 20.5])  # top face at depth 20 m
    rock = trimesh.creation.icosphere(subdivisions=3, radius=2.0)
    rock.apply_translation([10, 0, 5])
    return RayCaster([MeshPart(floor, TERRAIN_INDEX, (0.6, 0.5, 0.3)), MeshPart(rock, 0, (0.9, 0.2, 0.2))])


def test_uses_embree(scene):
    assert scene.uses_embree


def test_distances_normals_and_objects(scene):
    origins = np.zeros((3, 3))
    dirs = np.array([[0, 0, 1.0], [1, 0, 0.5], [0, 1.0, -1.0]])
    hits = scene.cast(origins, dirs, max_range_m=100.0)
    assert hits.distance_m[0] == pytest.approx(20.0, abs=1e-6)
    assert np.allclose(hits.normal_ned[0], [0, 0, -1])  # floor faces up (towards -z)
    assert hits.object_index[0] == TERRAIN_INDEX
    assert np.allclose(hits.albedo_rgb[0], [0.6, 0.5, 0.3])
    # the second ray points at the rock at (10, 0, 5) and hits it before the floor
    assert hits.object_index[1] == 0 and hits.distance_m[1] < np.linalg.norm([10, 0, 5])
    # the third ray goes up and out of the water: no hit
    assert not hits.hit[2] and np.isinf(hits.distance_m[2]) and hits.object_index[2] == -2


def test_max_range_cuts_hits(scene):
    hits = scene.cast(np.zeros(3), np.array([[0, 0, 1.0]]), max_range_m=10.0)
    assert not hits.hit[0]


def test_unnormalised_directions_are_normalised(scene):
    hits = scene.cast(np.zeros(3), np.array([[0, 0, 7.0]]), max_range_m=50.0)
    assert hits.distance_m[0] == pytest.approx(20.0, abs=1e-6)
