"""Small real scenes for the sensor tests: boxes as walls and floors, wrapped in a RayCaster."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from oceanchat.core.state import RigidBodyState
from oceanchat.sensors import SensorContext
from oceanchat.world.raycast import MeshPart, RayCaster


def wall_x(x_m: float, albedo=(0.5, 0.5, 0.5), index: int = 0) -> MeshPart:
    """A 1 m thick wall whose near face is the plane x = x_m (north), 2 km wide and tall."""
    m = trimesh.creation.box(extents=(1.0, 2000.0, 2000.0))
    m.apply_translation((x_m + 0.5, 0.0, 0.0))
    return MeshPart(m, index, albedo)


def floor_z(z_m: float, albedo=(0.6, 0.5, 0.4)) -> MeshPart:
    """A 1 m thick floor whose top face is the plane z = z_m (depth), 2 km square."""
    m = trimesh.creation.box(extents=(2000.0, 2000.0, 1.0))
    m.apply_translation((0.0, 0.0, z_m + 0.5))
    return MeshPart(m, -1, albedo)


def caster(*parts: MeshPart) -> RayCaster:
    rc = RayCaster(list(parts))
    rc.cast(np.zeros(3), np.array([[1.0, 0.0, 0.0]]), 1.0)  # warm: builds the BVH
    return rc


def state_at(position=(0.0, 0.0, 20.0), euler=(0.0, 0.0, 0.0), **kw) -> RigidBodyState:
    return RigidBodyState(0.0, np.asarray(position, float), np.asarray(euler, float), **kw)


def context(rc: RayCaster, state: RigidBodyState, time_s: float = 0.0, current=(0.0, 0.0, 0.0),
            water_type: str = "II") -> SensorContext:
    return SensorContext(time_s, state, np.asarray(current, float), rc, water_type=water_type)


@pytest.fixture(scope="module")
def wall_and_floor() -> RayCaster:
    """Wall at 10 m north of the origin, floor at 30 m depth."""
    return caster(wall_x(10.0), floor_z(30.0))


class Scenes:
    """Scene builders handed to tests as the ``scenes`` fixture."""

    wall_x = staticmethod(wall_x)
    floor_z = staticmethod(floor_z)
    caster = staticmethod(caster)
    state_at = staticmethod(state_at)
    context = staticmethod(context)


@pytest.fixture(scope="session")
def scenes() -> type[Scenes]:
    return Scenes
