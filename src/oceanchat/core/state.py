"""The kinematic state every sensor reads: a rigid body in the NED world frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from oceanchat.core.frames import FloatArray, rotation_body_to_ned


def _zeros3() -> FloatArray:
    return np.zeros(3)


@dataclass(frozen=True)
class RigidBodyState:
    """Pose and velocities of the vehicle at ``time_s``.

    ``velocity_body_m_s`` is the velocity over ground in the body frame (u, v, w);
    ``angular_velocity_body_rad_s`` is (p, q, r); ``acceleration_body_m_s2`` is the linear
    acceleration over ground in the body frame (what an IMU senses, before gravity).
    """

    time_s: float
    position_ned_m: FloatArray
    euler_rad: FloatArray
    velocity_body_m_s: FloatArray = field(default_factory=_zeros3)
    angular_velocity_body_rad_s: FloatArray = field(default_factory=_zeros3)
    acceleration_body_m_s2: FloatArray = field(default_factory=_zeros3)

    @property
    def depth_m(self) -> float:
        return float(self.position_ned_m[2])

    @property
    def yaw_rad(self) -> float:
        return float(self.euler_rad[2])

    def rotation(self) -> FloatArray:
        """Body-to-NED rotation matrix."""
        phi, theta, psi = self.euler_rad
        return rotation_body_to_ned(float(phi), float(theta), float(psi))

    def velocity_ned_m_s(self) -> FloatArray:
        return self.rotation() @ self.velocity_body_m_s
