"""The vehicle's belief, built only from observations: occupancy map, depth from RGB, current estimate."""

from oceanchat.perception.occupancy import CellState, GridSpec, InverseSensorModel, OccupancyGrid

__all__ = ["CellState", "GridSpec", "InverseSensorModel", "OccupancyGrid"]
