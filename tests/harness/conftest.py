"""Shared set-up of the harness tests: the reef survey site, and vehicles placed at constructed poses."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from oceanchat.core.requests import PhotoRequest
from oceanchat.harness.photos import PhotoRecord, pointed_spec, simulator_camera_spec, take_photo
from oceanchat.sensors.cameras import CameraGeometry
from oceanchat.sim.simulator import Simulator
from oceanchat.world import get_scenario
from oceanchat.world.landmarks import Landmark


def standoff_position(lm: Landmark, distance_m: float, bearing_rad: float, depth_m: float | None = None) -> np.ndarray:
    """The point at ``distance_m`` from the landmark's surface, on the horizontal ray from its centre
    towards ``bearing_rad`` (clockwise from north), at the centre's depth unless ``depth_m`` is given."""
    c = np.array(lm.position_ned_m, dtype=float)
    if depth_m is not None:
        c[2] = depth_m
    u = np.array([math.cos(bearing_rad), math.sin(bearing_rad), 0.0])
    lo, hi = 0.0, lm.bounding_radius_m + distance_m + 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if lm.signed_distance((c + mid * u)[None, :])[0] < distance_m:
            lo = mid
        else:
            hi = mid
    return np.asarray(c + 0.5 * (lo + hi) * u)


@dataclass
class Site:
    """A simulator and helpers to pose its vehicle and take photos."""

    sim: Simulator

    def place(self, position_ned_m: np.ndarray, yaw_rad: float, pitch_rad: float = 0.0,
              roll_rad: float = 0.0) -> None:
        self.sim.vehicle = self.sim.dynamics.initial_state(
            position_ned_m=np.asarray(position_ned_m, dtype=float), yaw_rad=float(yaw_rad), surge_m_s=0.0,
            pitch_rad=float(pitch_rad), roll_rad=float(roll_rad))

    def face(self, target_id: str, distance_m: float, bearing_rad: float, depth_m: float | None = None) -> np.ndarray:
        """Put the vehicle ``distance_m`` off the target's surface on ``bearing_rad``, facing its centre."""
        lm = self.sim.world.landmark(target_id)
        pos = standoff_position(lm, distance_m, bearing_rad, depth_m)
        self.place(pos, bearing_rad + math.pi)
        return pos

    def photo(self, target_id: str | None, pan_rad: float = 0.0, tilt_rad: float = 0.0, run_dir=None,
              index: int = 0, label: str = "photo") -> tuple[PhotoRecord, np.ndarray]:
        req = PhotoRequest(task_index=0, target_id=target_id, pan_rad=pan_rad, tilt_rad=tilt_rad,
                           time_s=self.sim.time_s, label=label)
        pos = self.sim.vehicle.eta[:3]
        return take_photo(self.sim, req, pos, float(self.sim.vehicle.eta[5]), run_dir, index)

    def object_index_image(self, record: PhotoRecord) -> np.ndarray:
        """(H, W) object index of the first hit of each pixel of the photo (-1 terrain, -2 nothing)."""
        spec = pointed_spec(simulator_camera_spec(self.sim, width_px=record.width_px, height_px=record.height_px),
                            record.pan_rad, record.tilt_rad)
        geom = CameraGeometry.from_spec(spec)
        origin, dirs = geom.world_rays(self.sim.vehicle.rigid_body())
        hits = self.sim.world.raycaster.cast(origin, dirs, spec.max_range_m)
        return np.asarray(hits.object_index).reshape(record.height_px, record.width_px)

    def index_of(self, target_id: str) -> int:
        return [lm.id for lm in self.sim.world.landmarks].index(target_id)


def site_for(water_type: str | None = None) -> Site:
    spec = get_scenario("reef-survey-v0")
    if water_type is not None:
        spec = spec.model_copy(update={"water": spec.water.model_copy(update={"jerlov_type": water_type})})
    return Site(Simulator(spec, seed=0))


@pytest.fixture(scope="module")
def reef() -> Site:
    """reef-survey-v0 as registered (Jerlov 1C, visibility 8.1 m)."""
    return site_for()


@pytest.fixture(scope="module")
def reef_clear() -> Site:
    """reef-survey-v0 in Jerlov IB water (visibility 33 m): the same site in clear oceanic water."""
    return site_for("IB")
