"""The vehicle's belief, built only from observations: occupancy map, depth from RGB, current estimate."""

from oceanchat.perception.current import CurrentEstimate, current_from_dvl
from oceanchat.perception.depth_from_rgb import (
    AttenuationDepthEstimator,
    CalibrationFrame,
    DepthEstimator,
    OnnxDepthEstimator,
    depth_metrics,
    to_z_depth,
)
from oceanchat.perception.occupancy import (
    CellState,
    GridSpec,
    InverseSensorModel,
    OccupancyGrid,
    clearance_from_states,
)

__all__ = [
    "AttenuationDepthEstimator",
    "CalibrationFrame",
    "CellState",
    "CurrentEstimate",
    "DepthEstimator",
    "GridSpec",
    "InverseSensorModel",
    "OccupancyGrid",
    "OnnxDepthEstimator",
    "clearance_from_states",
    "current_from_dvl",
    "depth_metrics",
    "to_z_depth",
]
