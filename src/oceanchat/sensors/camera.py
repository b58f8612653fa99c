"""Short names for the camera configurations (``CameraConfig(width=160, height=120)``).

``CameraConfig`` is :class:`~oceanchat.sensors.config.RGBCameraSpec` and ``DepthCameraConfig`` is
:class:`~oceanchat.sensors.config.DepthCameraSpec`; ``width``/``height`` are accepted for
``width_px``/``height_px``.
"""

from oceanchat.sensors.config import DepthCameraSpec as DepthCameraConfig
from oceanchat.sensors.config import RGBCameraSpec as CameraConfig

__all__ = ["CameraConfig", "DepthCameraConfig"]
