"""Sensors: what the vehicle can know about the world.

Sensors see the world only through :class:`oceanchat.world.raycast.RayCaster` and the vehicle's
:class:`oceanchat.core.state.RigidBodyState` (given together in a :class:`SensorContext`).

    suite = SensorSuite.from_config(None, physics_hz=50)   # default suite
    suite.reset(np.random.default_rng(0))
    obs = suite.observe(step_index, ctx)                   # Observation; obs["range"].values ...
"""

from oceanchat.sensors.base import Reading, SensorContext
from oceanchat.sensors.cameras import (
    DepthCameraReading,
    DepthImage,
    RGBImage,
    RGBReading,
    render_depth,
    render_rgb,
)
from oceanchat.sensors.config import (
    PAPER_BEAMS,
    SENSOR_TYPES,
    WATER_TYPES,
    DepthCameraSpec,
    RGBCameraSpec,
    default_sensor_config,
)
from oceanchat.sensors.navigation import IMUReading, PositionReading, ScalarReading
from oceanchat.sensors.optics import WaterOptics, water_optics
from oceanchat.sensors.ranging import NO_HIT, DVLReading, RangeReading
from oceanchat.sensors.suite import Observation, SensorSuite

__all__ = [
    "NO_HIT",
    "PAPER_BEAMS",
    "SENSOR_TYPES",
    "WATER_TYPES",
    "DVLReading",
    "DepthCameraReading",
    "DepthCameraSpec",
    "DepthImage",
    "IMUReading",
    "Observation",
    "PositionReading",
    "RGBCameraSpec",
    "RGBImage",
    "RGBReading",
    "RangeReading",
    "Reading",
    "ScalarReading",
    "SensorContext",
    "SensorSuite",
    "WaterOptics",
    "default_sensor_config",
    "render_depth",
    "render_rgb",
    "water_optics",
]
